#include "post/events.h"

#include <algorithm>
#include <functional>
#include <limits>

#include "base/errors.h"

namespace wt {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// Contact means force above this, N.
constexpr double kContactThresholdN = 0.0;

void CheckRecord(std::span<const double> time, std::span<const double> contact_force) {
  WT_CHECK(time.size() == contact_force.size(), "events: time and force lengths differ");
  WT_CHECK(std::adjacent_find(time.begin(), time.end(), std::greater_equal<double>()) == time.end(),
           "events: time must be strictly increasing");
}

bool InContact(double force_N) { return force_N > kContactThresholdN; }

// Index of the first maximum of force over [begin, end); end if the range is empty.
std::size_t ArgMax(std::span<const double> force, std::size_t begin, std::size_t end) {
  std::size_t best = end;
  for (std::size_t i = begin; i < end; ++i) {
    if (best == end || force[i] > force[best]) best = i;
  }
  return best;
}

}  // namespace

std::vector<ContactLossInterval> FindContactLoss(std::span<const double> time,
                                                 std::span<const double> contact_force,
                                                 double min_duration_s, double threshold_N) {
  CheckRecord(time, contact_force);
  WT_CHECK(min_duration_s >= 0.0, "FindContactLoss: negative minimum duration");
  std::vector<ContactLossInterval> intervals;
  const std::size_t n = time.size();
  std::size_t i = 0;
  while (i < n) {
    if (contact_force[i] > threshold_N) {
      ++i;
      continue;
    }
    const std::size_t run_begin = i;
    while (i < n && !(contact_force[i] > threshold_N)) ++i;
    const ContactLossInterval interval{time[run_begin], time[i - 1]};
    if (!(interval.end_s - interval.start_s < min_duration_s)) intervals.push_back(interval);
  }
  return intervals;
}

std::vector<ImpactEvent> FindFlatImpacts(std::span<const double> time,
                                         std::span<const double> contact_force,
                                         std::span<const double> passage_times,
                                         double window_half_s) {
  CheckRecord(time, contact_force);
  WT_CHECK(window_half_s >= 0.0, "FindFlatImpacts: negative window half-width");
  std::vector<ImpactEvent> events;
  events.reserve(passage_times.size());
  if (passage_times.empty()) return events;
  WT_CHECK(!time.empty(), "FindFlatImpacts: passages given for an empty record");
  const std::size_t n = time.size();

  for (const double passage_s : passage_times) {
    WT_CHECK(passage_s >= time.front() && passage_s <= time.back(),
             "FindFlatImpacts: passage time outside the record");
    // Samples in the window: [begin, end).
    const std::size_t begin = static_cast<std::size_t>(
        std::lower_bound(time.begin(), time.end(), passage_s - window_half_s) - time.begin());
    const std::size_t end = static_cast<std::size_t>(
        std::upper_bound(time.begin(), time.end(), passage_s + window_half_s) - time.begin());

    ImpactEvent event{kNaN, kNaN, kNaN};
    const std::size_t peak = ArgMax(contact_force, begin, end);
    if (peak != end) {
      event.time_s = time[peak];
      event.peak_force_N = contact_force[peak];
    }
    // First run of no contact starting in the window: a sample out of contact whose
    // predecessor (if any) is in contact.
    for (std::size_t i = begin; i < end; ++i) {
      if (InContact(contact_force[i]) || (i > 0 && !InContact(contact_force[i - 1]))) continue;
      std::size_t landing = i;
      while (landing < n && !InContact(contact_force[landing])) ++landing;
      if (landing < n) event.landing_s = time[landing];
      break;
    }
    events.push_back(event);
  }
  return events;
}

std::vector<ImpactEvent> FindLandingImpacts(std::span<const double> time,
                                            std::span<const double> contact_force) {
  CheckRecord(time, contact_force);
  std::vector<ImpactEvent> events;
  const std::size_t n = time.size();
  for (std::size_t landing = 1; landing < n; ++landing) {
    if (!InContact(contact_force[landing]) || InContact(contact_force[landing - 1])) continue;
    // Contact phase: [landing, next_loss).
    std::size_t next_loss = landing;
    while (next_loss < n && InContact(contact_force[next_loss])) ++next_loss;
    const std::size_t peak = ArgMax(contact_force, landing, next_loss);
    events.push_back({time[peak], contact_force[peak], time[landing]});
    landing = next_loss;  // the loop's ++ moves past the first sample out of contact
  }
  return events;
}

}  // namespace wt
