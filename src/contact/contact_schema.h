// Case section [contact]: every key of ContactParams (eqs. 7-11).
#pragma once

#include "base/schema.h"
#include "contact/contact_params.h"

namespace wt {

// Mounted under "contact."; its rules against the rail, the wheel and the time step are the
// case's (model/).
const Schema<ContactParams>& ContactSchema();

}  // namespace wt
