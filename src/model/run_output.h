// A simulation's run folder: summary.json, case.resolved.toml and the channel CSVs, staged
// and written by io/run_folder.h.
#pragma once

#include <toml++/toml.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "io/run_folder.h"
#include "model/case.h"
#include "model/simulation.h"

namespace wt {

// summary.json: the case, the static state, the peaks, the events and the solver's figures.
nlohmann::json SummaryJson(const Case& c, const RunSummary& summary);
// JSON text as the run folders hold it: indented by 4, keys sorted, a final newline.
std::string ToJson(const nlohmann::json& value);

// The same for a TOML table (calibrate's calibration.json) and SummaryJson as a TOML table, to
// nest in one: both through nlohmann::json, the only JSON writer.
std::string ToJson(const toml::table& table);
toml::table SummaryTable(const Case& c, const RunSummary& summary);

// Everything of one simulation: summary.json, case.resolved.toml, the channel CSVs,
// load_distribution.csv (distributed contact) and wheel_profile.csv.
void WriteRunFolder(const std::filesystem::path& folder, const Case& c, const Simulation& sim,
                    const SimulationResult& result);

// A short human-readable summary for the terminal.
std::string BriefReport(const Case& c, const RunSummary& summary);

}  // namespace wt
