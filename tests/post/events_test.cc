#include "post/events.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace wt {
namespace {

constexpr double kDt = 1e-4;  // s, sample spacing of the synthetic records
// Times are i * kDt, read back exactly; the tolerance only absorbs the product's round-off.
constexpr double kTimeTolerance = 1e-12;  // s
// Peaks are sampled exactly at a half-sine's crest (sin(pi/2) = 1): round-off only.
constexpr double kForceTolerance = 1e-6;  // N

// A synthetic contact-force record built from segments; remembers the segment boundaries
// (indices) so that the tests' expectations come from the construction, not from a scan.
class Record {
 public:
  // `count` samples of a constant force (N). Returns the index of the first one.
  std::size_t Constant(double force_N, std::size_t count) {
    const std::size_t first = force_.size();
    force_.insert(force_.end(), count, force_N);
    return first;
  }
  // `count` (odd) samples base + amplitude sin(pi (j + 1) / (count + 1)), all above base; the
  // crest sample j = (count - 1) / 2 is exactly base + amplitude. Returns the crest index.
  std::size_t HalfSine(double base_N, double amplitude_N, std::size_t count) {
    const std::size_t first = force_.size();
    for (std::size_t j = 0; j < count; ++j) {
      force_.push_back(base_N +
                       amplitude_N * std::sin(std::numbers::pi * static_cast<double>(j + 1) /
                                              static_cast<double>(count + 1)));
    }
    return first + (count - 1) / 2;
  }
  double Time(std::size_t index) const { return kDt * static_cast<double>(index); }
  std::vector<double> Times() const {
    std::vector<double> time(force_.size());
    for (std::size_t i = 0; i < time.size(); ++i) time[i] = Time(i);
    return time;
  }
  const std::vector<double>& Force() const { return force_; }
  std::size_t Size() const { return force_.size(); }

 private:
  std::vector<double> force_;
};

TEST(EventContactLoss, HalfSinePulsesSeparatedByGapsGiveTheGaps) {
  Record record;
  record.HalfSine(0.0, 50e3, 101);
  const std::size_t gap1 = record.Constant(0.0, 30);
  record.HalfSine(0.0, 80e3, 51);
  const std::size_t gap2 = record.Constant(0.0, 1);  // a single-sample loss
  record.HalfSine(0.0, 20e3, 11);
  const std::size_t gap3 = record.Constant(0.0, 12);  // reaches the end of the record

  const auto intervals = FindContactLoss(record.Times(), record.Force());
  ASSERT_EQ(intervals.size(), 3u);
  EXPECT_NEAR(intervals[0].start_s, record.Time(gap1), kTimeTolerance);
  EXPECT_NEAR(intervals[0].end_s, record.Time(gap1 + 29), kTimeTolerance);
  EXPECT_NEAR(intervals[1].start_s, record.Time(gap2), kTimeTolerance);
  EXPECT_NEAR(intervals[1].end_s, record.Time(gap2), kTimeTolerance);
  EXPECT_NEAR(intervals[2].start_s, record.Time(gap3), kTimeTolerance);
  EXPECT_NEAR(intervals[2].end_s, record.Time(record.Size() - 1), kTimeTolerance);
}

TEST(EventContactLoss, MinimumDurationDropsShortRuns) {
  Record record;
  record.HalfSine(0.0, 50e3, 21);
  record.Constant(0.0, 3);  // lasts 2 kDt
  record.HalfSine(0.0, 50e3, 21);
  const std::size_t long_gap = record.Constant(0.0, 11);  // lasts 10 kDt
  record.HalfSine(0.0, 50e3, 21);

  const auto intervals = FindContactLoss(record.Times(), record.Force(), 5 * kDt);
  ASSERT_EQ(intervals.size(), 1u);
  EXPECT_NEAR(intervals[0].start_s, record.Time(long_gap), kTimeTolerance);
  EXPECT_NEAR(intervals[0].end_s, record.Time(long_gap + 10), kTimeTolerance);
}

TEST(EventContactLoss, ThresholdCountsSmallForcesAsLoss) {
  Record record;
  record.Constant(100e3, 10);
  const std::size_t low = record.Constant(0.5, 4);  // N, below a 1 N threshold
  record.Constant(100e3, 10);
  EXPECT_TRUE(FindContactLoss(record.Times(), record.Force()).empty());
  const auto intervals = FindContactLoss(record.Times(), record.Force(), 0.0, 1.0);
  ASSERT_EQ(intervals.size(), 1u);
  EXPECT_NEAR(intervals[0].start_s, record.Time(low), kTimeTolerance);
  EXPECT_NEAR(intervals[0].end_s, record.Time(low + 3), kTimeTolerance);
}

TEST(EventContactLoss, RecordWithoutZerosHasNoLoss) {
  Record record;
  record.Constant(100e3, 50);
  record.HalfSine(100e3, 200e3, 31);
  record.Constant(100e3, 50);
  EXPECT_TRUE(FindContactLoss(record.Times(), record.Force()).empty());
  EXPECT_TRUE(FindLandingImpacts(record.Times(), record.Force()).empty());
}

// A flat passage as the paper describes it: static load, loss of contact, landing impact,
// back to the static load.
struct FlatPassage {
  std::size_t loss_first;  // first sample out of contact
  std::size_t landing;     // first sample back in contact
  std::size_t crest;       // impact peak
};

FlatPassage AppendFlatPassage(Record& record, double peak_N) {
  constexpr double kStaticN = 100e3;
  FlatPassage passage{};
  passage.loss_first = record.Constant(0.0, 20);
  passage.landing = record.Size();
  passage.crest = record.HalfSine(kStaticN, peak_N - kStaticN, 15);
  record.Constant(kStaticN, 200);
  return passage;
}

TEST(EventFlatImpacts, PeakAndLandingOfEachPassage) {
  Record record;
  record.Constant(100e3, 300);
  const FlatPassage first = AppendFlatPassage(record, 320e3);
  record.Constant(100e3, 500);
  const FlatPassage second = AppendFlatPassage(record, 280e3);
  const std::vector<double> time = record.Times();
  // The flat's centre passes a little before the loss begins (as the wheel drops off).
  const std::vector<double> passages{record.Time(first.loss_first - 5),
                                     record.Time(second.loss_first - 5)};
  const auto events = FindFlatImpacts(time, record.Force(), passages, 60.5 * kDt);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_NEAR(events[0].peak_force_N, 320e3, kForceTolerance);
  EXPECT_NEAR(events[0].time_s, record.Time(first.crest), kTimeTolerance);
  EXPECT_NEAR(events[0].landing_s, record.Time(first.landing), kTimeTolerance);
  EXPECT_NEAR(events[1].peak_force_N, 280e3, kForceTolerance);
  EXPECT_NEAR(events[1].time_s, record.Time(second.crest), kTimeTolerance);
  EXPECT_NEAR(events[1].landing_s, record.Time(second.landing), kTimeTolerance);
}

TEST(EventFlatImpacts, WindowWithoutLossHasNaNLanding) {
  Record record;
  record.Constant(100e3, 100);
  const std::size_t crest = record.HalfSine(100e3, 50e3, 21);  // impact without loss
  record.Constant(100e3, 100);
  const std::vector<double> passages{record.Time(crest)};
  const auto events = FindFlatImpacts(record.Times(), record.Force(), passages, 30.5 * kDt);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].peak_force_N, 150e3, kForceTolerance);
  EXPECT_NEAR(events[0].time_s, record.Time(crest), kTimeTolerance);
  EXPECT_TRUE(std::isnan(events[0].landing_s));
}

TEST(EventFlatImpacts, WindowIsClippedAtTheRecordEnds) {
  Record record;
  // A larger peak lies just outside the windows; each window must only see its own part.
  const std::size_t early_crest = record.HalfSine(100e3, 150e3, 11);  // crest at index 5
  record.Constant(100e3, 40);
  record.HalfSine(100e3, 400e3, 11);  // indices 51..61: outside both windows
  record.Constant(100e3, 40);
  AppendFlatPassage(record, 300e3);                        // ends with 200 samples of static load
  const std::size_t tail_loss = record.Constant(0.0, 10);  // lasts to the end of the record
  const std::vector<double> time = record.Times();

  // Half-widths fall between samples so the window bounds do not hinge on round-off.
  constexpr double kHalfWindow = 30.5 * kDt;
  // First passage at the first sample: the window [-30.5, 30.5] kDt is clipped to [0, 30.5].
  // Second: the window reaches past the last sample; its loss never lands.
  const std::vector<double> passages{time.front(), record.Time(tail_loss + 2)};
  const auto events = FindFlatImpacts(time, record.Force(), passages, kHalfWindow);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_NEAR(events[0].peak_force_N, 250e3, kForceTolerance);
  EXPECT_NEAR(events[0].time_s, record.Time(early_crest), kTimeTolerance);
  EXPECT_TRUE(std::isnan(events[0].landing_s));
  // Only static load and zeros in the last window: the first static sample is the maximum.
  EXPECT_NEAR(events[1].peak_force_N, 100e3, kForceTolerance);
  EXPECT_NEAR(events[1].time_s, record.Time(tail_loss - 28), kTimeTolerance);
  EXPECT_TRUE(std::isnan(events[1].landing_s));
}

TEST(EventFlatImpacts, LossAtTheRecordStartCountsInAClippedWindow) {
  Record record;
  record.Constant(0.0, 8);  // the record starts out of contact
  const std::size_t landing = record.Size();
  const std::size_t crest = record.HalfSine(100e3, 180e3, 9);
  record.Constant(100e3, 100);
  const std::vector<double> passages{record.Time(2)};
  const auto events = FindFlatImpacts(record.Times(), record.Force(), passages, 40.5 * kDt);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].peak_force_N, 280e3, kForceTolerance);
  EXPECT_NEAR(events[0].time_s, record.Time(crest), kTimeTolerance);
  EXPECT_NEAR(events[0].landing_s, record.Time(landing), kTimeTolerance);
}

TEST(EventFlatImpacts, LossThatStartedBeforeTheWindowIsIgnored) {
  Record record;
  record.Constant(100e3, 50);
  const std::size_t loss = record.Constant(0.0, 40);
  const std::size_t crest = record.HalfSine(100e3, 100e3, 9);
  record.Constant(100e3, 50);
  // The window [loss + 10, loss + 50] starts inside the loss run: that run did not start in
  // the window, so there is no landing to report, but the peak after it is in the window.
  const std::vector<double> passages{record.Time(loss + 30)};
  const auto events = FindFlatImpacts(record.Times(), record.Force(), passages, 20.5 * kDt);
  ASSERT_EQ(events.size(), 1u);
  EXPECT_NEAR(events[0].peak_force_N, 200e3, kForceTolerance);
  EXPECT_NEAR(events[0].time_s, record.Time(crest), kTimeTolerance);
  EXPECT_TRUE(std::isnan(events[0].landing_s));
}

TEST(EventLandingImpacts, TwoLandingsGiveTwoImpacts) {
  Record record;
  record.Constant(100e3, 100);  // in contact from the start: not a landing
  const FlatPassage first = AppendFlatPassage(record, 350e3);
  const FlatPassage second = AppendFlatPassage(record, 260e3);
  const auto events = FindLandingImpacts(record.Times(), record.Force());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_NEAR(events[0].landing_s, record.Time(first.landing), kTimeTolerance);
  EXPECT_NEAR(events[0].peak_force_N, 350e3, kForceTolerance);
  EXPECT_NEAR(events[0].time_s, record.Time(first.crest), kTimeTolerance);
  EXPECT_NEAR(events[1].landing_s, record.Time(second.landing), kTimeTolerance);
  EXPECT_NEAR(events[1].peak_force_N, 260e3, kForceTolerance);
  EXPECT_NEAR(events[1].time_s, record.Time(second.crest), kTimeTolerance);
}

TEST(EventLandingImpacts, PeakIsSearchedOnlyUntilTheNextLoss) {
  Record record;
  const std::size_t first_gap = record.Constant(0.0, 5);  // record starts out of contact
  const std::size_t crest1 = record.HalfSine(0.0, 90e3, 21);
  record.Constant(0.0, 5);
  const std::size_t crest2 = record.HalfSine(0.0, 120e3, 21);
  record.Constant(0.0, 5);  // ends out of contact: no third landing
  const auto events = FindLandingImpacts(record.Times(), record.Force());
  ASSERT_EQ(events.size(), 2u);
  EXPECT_NEAR(events[0].landing_s, record.Time(first_gap + 5), kTimeTolerance);
  EXPECT_NEAR(events[0].peak_force_N, 90e3, kForceTolerance);
  EXPECT_NEAR(events[0].time_s, record.Time(crest1), kTimeTolerance);
  EXPECT_NEAR(events[1].peak_force_N, 120e3, kForceTolerance);
  EXPECT_NEAR(events[1].time_s, record.Time(crest2), kTimeTolerance);
}

TEST(EventDeathTest, MismatchedLengthsAreAnInternalError) {
  const std::vector<double> time{0.0, 1.0, 2.0};
  const std::vector<double> force{1.0, 0.0};
  EXPECT_DEATH(FindContactLoss(time, force), "internal error");
  EXPECT_DEATH(FindLandingImpacts(time, force), "internal error");
  const std::vector<double> passages{1.0};
  EXPECT_DEATH(FindFlatImpacts(time, force, passages, 0.5), "internal error");
}

}  // namespace
}  // namespace wt
