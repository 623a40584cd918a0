// The case's cross-section rules (model/ only): each reads keys of several sections. Declared
// with their keys in case_schema.cc; each throws InputError naming the key to change.
#pragma once

#include <string>

#include "model/case.h"

namespace wt::case_rules {

void CheckName(const Case& c, const std::string& source);
// A run that could not fit in memory is refused before anything is allocated.
void CheckMemory(const Case& c, const std::string& source);
// The contact zone stays on the modelled rail, covers the flat and fits the local solve.
void CheckContactZone(const Case& c, const std::string& source);
// Recorded nodes, positions and sleepers exist on the track.
void CheckOutputs(const Case& c, const std::string& source);
// The time step resolves the contact (eq. 8) and the low-pass lies below the output Nyquist.
void CheckTimeStep(const Case& c, const std::string& source);

}  // namespace wt::case_rules
