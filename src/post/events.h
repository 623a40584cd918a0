// Contact-loss intervals and impact events from a recorded wheel-rail contact force.
//
// All functions take the record as `time` (s, strictly increasing) and `contact_force`
// (N, same length). Mismatched lengths or unsorted time are internal misuse (WT_CHECK).
#pragma once

#include <span>
#include <vector>

namespace wt {

// Contact force == 0 (<= threshold) over [start_s, end_s], s.
struct ContactLossInterval {
  double start_s, end_s;
};

// time_s: time of the peak force, s; peak_force_N: the peak, N; landing_s: time the wheel
// lands again after the loss of contact (first sample with force > 0), s, or NaN.
struct ImpactEvent {
  double time_s;
  double peak_force_N;
  double landing_s;
};

// Contact loss: maximal runs of samples with force <= threshold_N. start_s = time of the first
// sample of the run, end_s = time of its last sample (the last time of the record if the run
// reaches the end). Runs with end_s - start_s < min_duration_s are dropped, so with the
// default 0 a single-sample run is kept (as [t, t]).
std::vector<ContactLossInterval> FindContactLoss(std::span<const double> time,
                                                 std::span<const double> contact_force,
                                                 double min_duration_s = 0.0,
                                                 double threshold_N = 0.0);

// Impacts of a wheel flat. `passage_times` (s): times at which the flat's centre passes the
// nominal contact point, each inside [time.front(), time.back()] (WT_CHECK). One event per
// passage, in the given order. The window [t_p - window_half_s, t_p + window_half_s] is
// clipped to the record. In the window: peak_force_N = max force, time_s = time of the
// (first) maximum; landing_s = time of the first sample with force > 0 after the first
// contact-loss run (force <= 0) that starts inside the window; the landing itself may lie
// after the window. landing_s is NaN if no run starts in the window, or if that run lasts to
// the end of the record (no landing recorded). If the window holds no sample (half-width
// below the sample spacing), time_s and peak_force_N are NaN too.
std::vector<ImpactEvent> FindFlatImpacts(std::span<const double> time,
                                         std::span<const double> contact_force,
                                         std::span<const double> passage_times,
                                         double window_half_s);

// Impacts without a flat (e.g. a rail irregularity): one event per landing, i.e. per first
// sample with force > 0 after a run with force <= 0 (a run at the very start of the record
// counts). landing_s = time of that sample; peak_force_N = max force from the landing up to
// the next loss of contact (or the end of the record); time_s = time of that (first) maximum.
std::vector<ImpactEvent> FindLandingImpacts(std::span<const double> time,
                                            std::span<const double> contact_force);

}  // namespace wt
