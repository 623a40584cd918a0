// libFuzzer target: bytes -> wt::ParseTraceCsv, with the reader's promises checked.
//
// Expected outcomes are a Trace or a wt::InputError. A crash, a sanitizer report, another
// exception, a hang, or a broken property below (WT_FUZZ_EXPECT aborts) is a bug.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <string_view>

#include "base/errors.h"
#include "fuzz_support.h"
#include "io/trace_csv.h"

namespace {

// An error message is one printable line that starts with "fuzz:<line>: ".
void CheckError(const wt::InputError& e) {
  const std::string_view what = e.what();
  WT_FUZZ_EXPECT(what.starts_with("fuzz:"));
  WT_FUZZ_EXPECT(e.source().size() > 5 && e.source()[5] >= '1' && e.source()[5] <= '9');
  WT_FUZZ_EXPECT(!e.where().empty());
  WT_FUZZ_EXPECT(!e.reason().empty());
  WT_FUZZ_EXPECT(std::none_of(what.begin(), what.end(), [](char c) { return c == '\n'; }));
  // The reason quotes text with escapes, so it stays printable ASCII; `where` (a column name
  // from the file) may hold UTF-8.
  WT_FUZZ_EXPECT(std::all_of(e.reason().begin(), e.reason().end(),
                             [](char c) { return c >= 0x20 && c < 0x7f; }));
}

void CheckTrace(const wt::Trace& trace) {
  static const std::set<std::string> kUnits = {"s", "m",   "m/s", "m/s^2", "g",
                                               "N", "N/m", "rad", "-"};
  WT_FUZZ_EXPECT(trace.file == "fuzz");
  WT_FUZZ_EXPECT(trace.time.size() >= 2);
  WT_FUZZ_EXPECT(!trace.channels.empty());
  for (size_t i = 0; i < trace.time.size(); ++i) {
    WT_FUZZ_EXPECT(std::isfinite(trace.time[i]));
    if (i > 0) WT_FUZZ_EXPECT(trace.time[i] > trace.time[i - 1]);
  }
  std::set<std::string> names = {"time"};
  for (const wt::TraceChannel& channel : trace.channels) {
    WT_FUZZ_EXPECT(!channel.name.empty());
    WT_FUZZ_EXPECT(names.insert(channel.name).second);
    WT_FUZZ_EXPECT(kUnits.count(channel.unit) == 1);
    WT_FUZZ_EXPECT(channel.values.size() == trace.time.size());
    WT_FUZZ_EXPECT(std::all_of(channel.values.begin(), channel.values.end(),
                               [](double v) { return std::isfinite(v); }));
    WT_FUZZ_EXPECT(trace.Find(channel.name) == &channel);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wt::fuzz::InTarget in_target;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  size_t rows = 0;
  try {
    const wt::Trace trace = wt::ParseTraceCsv(text, "fuzz");
    CheckTrace(trace);
    rows = trace.time.size();
  } catch (const wt::InputError& e) {
    CheckError(e);
    return 0;
  }
  // The row limit: one row fewer allowed than the file has is refused, as many is accepted.
  wt::TraceCsvOptions options;
  options.max_rows = rows;
  WT_FUZZ_EXPECT(wt::ParseTraceCsv(text, "fuzz", options).time.size() == rows);
  options.max_rows = rows - 1;
  try {
    wt::ParseTraceCsv(text, "fuzz", options);
    WT_FUZZ_EXPECT(!"accepted more rows than max_rows");
  } catch (const wt::InputError& e) {
    CheckError(e);
    WT_FUZZ_EXPECT(e.reason().find("more than") != std::string::npos);
  }
  return 0;
}
