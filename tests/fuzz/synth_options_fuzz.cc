// libFuzzer target: `synth`'s option values -> wt::calib::CheckSynthOptions, on the default
// case, with its promises checked.
//
// Input: lines of text, "--rate\n--noise\n--noise-fraction\n--offset\nCHANNEL..." (at most 8
// channels); the numbers read as CLI11 reads them (strtod: "nan", "inf", "1e-300", hex).
// Expected outcomes: the sample count, or a wt::InputError naming the option. A crash, another
// exception, a hang (-timeout: once `--offset -1e6` busy-looped), a runaway allocation, or a
// broken property below is a bug.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "base/errors.h"
#include "cli/calibrate.h"
#include "fuzz_support.h"
#include "io/trace_csv.h"
#include "model/case.h"

namespace {

constexpr size_t kMaxChannels = 8;

double Number(const std::string& text) {
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  return end == text.c_str() ? 1.0 : value;  // not a number: CLI11 refuses it before synth
}

// The error: one line that names the option first.
void CheckError(const wt::InputError& e) {
  const std::string_view what = e.what();
  static const std::vector<std::string> options = {"--rate",   "--noise",   "--noise-fraction",
                                                   "--offset", "--channel", "--out"};
  WT_FUZZ_EXPECT(std::find(options.begin(), options.end(), e.source()) != options.end());
  WT_FUZZ_EXPECT(!e.reason().empty());
  WT_FUZZ_EXPECT(std::none_of(e.reason().begin(), e.reason().end(),
                              [](char c) { return c == '\n' || c == '\0'; }));
  WT_FUZZ_EXPECT(what.find(e.reason()) != std::string_view::npos);
  WT_FUZZ_EXPECT(std::none_of(what.begin(), what.end(),  // the key quotes the argument
                              [](char c) { return c == '\n' || c == '\r' || c == '\0'; }));
}

// An accepted channel NAME reads back from the CSV header synth writes, as that name.
void CheckNameReadsBack(const std::string& channel) {
  const std::string name = channel.substr(0, channel.find('='));
  const std::string csv = "time [s]," + name + " [m/s^2]\n0,1\n1,2\n";
  const wt::Trace trace = wt::ParseTraceCsv(csv, "fuzz");  // throws: a broken promise
  WT_FUZZ_EXPECT(trace.channels.size() == 1);
  WT_FUZZ_EXPECT(trace.channels[0].name == name);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wt::fuzz::InTarget in_target;
  static const wt::Case c;  // the default case: 0.4 s at 5 us, 31 sleepers, 3 masses
  std::vector<std::string> lines;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  for (size_t start = 0; start <= text.size() && lines.size() < 4 + kMaxChannels;) {
    const size_t end = std::min(text.find('\n', start), text.size());
    lines.emplace_back(text.substr(start, end - start));
    start = end + 1;
  }
  lines.resize(std::max<size_t>(lines.size(), 5));
  wt::calib::SynthOptions options;
  options.rate_hz = Number(lines[0]);
  options.noise = Number(lines[1]);
  options.noise_fraction = Number(lines[2]);
  options.offset_s = Number(lines[3]);
  options.channels.assign(lines.begin() + 4, lines.end());
  options.out = "fuzz.csv";
  long samples = 0;
  try {
    samples = wt::calib::CheckSynthOptions(options, c);
  } catch (const wt::InputError& e) {
    CheckError(e);
    return 0;
  }
  // Accepted: finite values in range, and a trace calibrate can read (2 to max_rows rows).
  WT_FUZZ_EXPECT(std::isfinite(options.rate_hz) && options.rate_hz > 0);
  WT_FUZZ_EXPECT(options.rate_hz < 0.5 / c.simulation.time_step);
  WT_FUZZ_EXPECT(std::isfinite(options.offset_s) && options.offset_s < c.simulation.duration);
  WT_FUZZ_EXPECT(std::isfinite(options.noise) && options.noise >= 0);
  WT_FUZZ_EXPECT(std::isfinite(options.noise_fraction) && options.noise_fraction >= 0);
  WT_FUZZ_EXPECT(samples >= 2);
  WT_FUZZ_EXPECT(static_cast<size_t>(samples) <= wt::TraceCsvOptions{}.max_rows);
  for (const std::string& channel : options.channels) CheckNameReadsBack(channel);
  return 0;
}
