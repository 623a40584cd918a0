// libFuzzer target: case-file text -> toml::parse -> wt::CaseFromToml.
//
// Expected outcomes are a Case, a toml::parse_error (not TOML) or a wt::InputError (a bad
// case). Anything else is a bug and reaches libFuzzer: another exception (uncaught, so it
// aborts), a crash, a sanitizer report, a WT_CHECK failure (see fuzz_support.h), a hang
// (-timeout) or a runaway allocation (-rss_limit_mb / -malloc_limit_mb).
#include <toml++/toml.h>

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <utility>

#include "base/errors.h"
#include "fuzz_support.h"
#include "model/case_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wt::fuzz::InTarget in_target;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  toml::table doc;
  try {
    doc = toml::parse(text, std::string_view("fuzz"));
  } catch (const toml::parse_error&) {
    return 0;
  }
  try {
    const wt::Case c = wt::CaseFromToml(std::move(doc), "fuzz");
    (void)c;
  } catch (const wt::InputError& e) {
    WT_FUZZ_EXPECT(!std::string_view(e.what()).empty());
  }
  return 0;
}
