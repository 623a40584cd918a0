// Case sections [wheel] and [irregularity]: every key of WheelParams and IrregularityParams
// and their rules (a flat the wheel can have, a valid table).
#pragma once

#include "base/schema.h"
#include "wheel/rail_irregularity.h"
#include "wheel/wheel_params.h"

namespace wt {

// Mounted under "wheel." and "irregularity."; errors name the full keys.
const Schema<WheelParams>& WheelSchema();
const Schema<IrregularityParams>& IrregularitySchema();

}  // namespace wt
