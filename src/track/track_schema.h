// Case sections [rail] and [track]: every key of RailParams and TrackParams and their rules.
#pragma once

#include <string>

#include "base/schema.h"
#include "integration/second_order_system.h"
#include "track/track_params.h"

namespace wt {

// Mounted under "rail." and "track."; errors name the full keys ("track.support.ballast_mass").
const Schema<RailParams>& RailSchema();
const Schema<TrackParams>& TrackSchema();

// The local unknowns the contact may use (LocalNonlinearity::kMaxDofs holds them and the
// nonlinear supports', track/nonlinear_supports.h).
inline constexpr int kContactDofBudget = 32;
// Beam elements the contact zone may touch: each node has 2 unknowns, and they and the wheel's
// must fit in the contact's budget.
int MaxContactElements();

// The rule across [rail] and [track]: a rail without discrete supports needs a foundation
// (k_S > 0 of eq. 3) or supported ends. Throws InputError.
// A compressive rail.axial_force below the rail's buckling load (throws InputError naming it).
void CheckRailBuckling(const RailParams& rail, const TrackParams& track, const std::string& source);
void CheckRailFoundation(const RailParams& rail, const TrackParams& track,
                         const std::string& source);

}  // namespace wt
