// Case section [integration]: every key of IntegrationParams and its rule.
#pragma once

#include "base/schema.h"
#include "integration/integration_params.h"

namespace wt {

// Mounted under "integration."; errors name the full keys.
const Schema<IntegrationParams>& IntegrationSchema();

}  // namespace wt
