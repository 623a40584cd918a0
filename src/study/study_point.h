// One point of a study: its case (the base case file, the --set overrides, then the design's
// values), simulated, and the outcome as one line of JSON, the unit the journal stores and the
// ranks send. The line depends only on the point, never on where or when it ran, except for
// its wall time.
#pragma once

#include <toml++/toml.h>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "study/design.h"

namespace wt {

// What every process of a study shares: the base case and the design.
struct StudyInputs {
  std::string case_file;
  toml::table base;                    // the case file as read
  std::vector<std::string> overrides;  // --set, before the design's values
  StudyDesign design;
};

// The case file and the overrides the point applies, read into a case. Throws InputError; one
// about a design key names the design's option ("--grid" ...) rather than "--set".
struct Case;
Case StudyPointCase(const StudyInputs& inputs, size_t point);

// {"point": i, "status": "ok", "summary": {...}, "wall_s": t} or, when the case is invalid or
// the simulation fails, {"point": i, "status": "failed", "error": "..."}; when a signal
// stopped it, "status": "not run". Never throws (the executor's contract).
std::string RunStudyPoint(const StudyInputs& inputs, size_t point);

// A line of RunStudyPoint read back (the journal's, on --resume): an object with "point" (a
// whole number), "status" "ok" or "failed", "error" text if any, "wall_s" a number if any, a
// "summary" object (required when "ok"), nested at most 16 levels. Throws InputError naming
// `where` (FILE:LINE) and "--resume" for anything else; the point's range is the caller's.
nlohmann::json ParseStudyPointLine(const std::string& text, const std::string& where);

// The scalar outputs of a summary.json, flattened to dotted names in the summary's order:
// numbers and booleans (0/1) of nested objects ("peak.contact_force_N"), and for each list of
// objects its length ("impacts.count") and its items' numbers, counted from 1
// ("impacts.1.time_s"); the summed durations of the contact losses ("contact_loss.total_s").
// Leaves out wall_time_s (not reproducible) and text.
std::vector<std::pair<std::string, double>> ScalarOutputs(const nlohmann::json& summary);

}  // namespace wt
