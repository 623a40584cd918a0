// Case section [vehicle]: every key of VehicleParams and the rules of its lists.
#pragma once

#include "base/schema.h"
#include "vehicle/vehicle_params.h"

namespace wt {

// Mounted under "vehicle."; errors name the full keys ("vehicle.names").
const Schema<VehicleParams>& VehicleSchema();

}  // namespace wt
