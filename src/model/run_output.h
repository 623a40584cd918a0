// A simulation's run folder: summary.json, case.resolved.toml, the channel CSVs and/or
// channels.h5, staged and written by io/run_folder.h.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "io/run_folder.h"
#include "model/case.h"
#include "model/simulation.h"

namespace wt {

// summary.json: the case, the static state, the peaks, the events and the solver's figures.
// A nlohmann::json with sorted keys (std::map), as the run folders have always held them;
// base/json.h's Json keeps insertion order instead, and converts from it.
nlohmann::json SummaryJson(const Case& c, const RunSummary& summary);
// JSON text as the run folders hold it: indented by 4, keys sorted, a final newline.
std::string ToJson(const nlohmann::json& value);

// Everything of one simulation: summary.json, case.resolved.toml, the channel CSVs and
// load_distribution.csv (distributed contact), or channels.h5 instead of or besides them
// (output.format), and wheel_profile.csv.
void WriteRunFolder(const std::filesystem::path& folder, const Case& c, const Simulation& sim,
                    const SimulationResult& result);

// A short human-readable summary for the terminal.
std::string BriefReport(const Case& c, const RunSummary& summary);

}  // namespace wt
