#include "study/study_point.h"

#include <algorithm>
#include <chrono>

#include "base/errors.h"
#include "base/interrupt.h"
#include "model/case.h"
#include "model/case_io.h"
#include "model/run_output.h"
#include "model/simulation.h"

namespace wt {
namespace {

void Flatten(const nlohmann::json& value, const std::string& name,
             std::vector<std::pair<std::string, double>>* out) {
  if (value.is_number()) {
    out->emplace_back(name, value.get<double>());
  } else if (value.is_boolean()) {
    out->emplace_back(name, value.get<bool>() ? 1.0 : 0.0);
  } else if (value.is_object()) {
    for (auto it = value.begin(); it != value.end(); ++it)
      Flatten(it.value(), name.empty() ? it.key() : name + "." + it.key(), out);
  } else if (value.is_array()) {
    out->emplace_back(name + ".count", static_cast<double>(value.size()));
    for (size_t i = 0; i < value.size(); ++i)
      if (value[i].is_object() || value[i].is_number())
        Flatten(value[i], name + "." + std::to_string(i + 1), out);
  }
}

// Levels of objects and arrays in `value`, counted up to kMaxLineDepth + 1: a line's summary
// may have 16 (a summary.json has 3); ScalarOutputs and writing sweep.json recurse per level.
constexpr int kMaxSummaryDepth = 16, kMaxLineDepth = kMaxSummaryDepth + 1;
int Depth(const nlohmann::json& value, int level = 0) {
  if (!value.is_structured() || level > kMaxLineDepth) return level;
  int deepest = level + 1;
  for (const nlohmann::json& item : value) deepest = std::max(deepest, Depth(item, level + 1));
  return deepest;
}

}  // namespace

Case StudyPointCase(const StudyInputs& inputs, size_t point) {
  const StudyDesign& design = inputs.design;
  std::vector<std::string> overrides = inputs.overrides;
  for (size_t k = 0; k < design.keys.size(); ++k)
    overrides.push_back(design.keys[k] + "=" + design.Value(point, k));
  try {
    return CaseFromToml(inputs.base, inputs.case_file, overrides);
  } catch (const InputError& e) {
    // A problem with a design value is the design's, not a --set's.
    for (size_t k = 0; k < design.keys.size(); ++k) {
      const std::string& key = design.keys[k];
      const bool designed = e.where() == key || e.where().rfind(key + "[", 0) == 0 ||
                            e.where().rfind(key + ".", 0) == 0;
      if (e.source() == "--set" && designed)
        throw InputError(design.key_options[k], e.where(), e.reason());
    }
    throw;
  }
}

std::string RunStudyPoint(const StudyInputs& inputs, size_t point) {
  nlohmann::json line = {{"point", point}};
  const auto start = std::chrono::steady_clock::now();
  try {
    const Case c = StudyPointCase(inputs, point);
    if (InterruptRequested()) throw Interrupted();
    Simulation simulation(c);
    const SimulationResult result = simulation.Run(OutputRequest{});
    line["status"] = "ok";
    line["summary"] = SummaryJson(c, result.summary);
    line["summary"].erase("wall_time_s");
  } catch (const Interrupted&) {
    line["status"] = "not run";
    line["error"] = "not run: the study was interrupted";
  } catch (const std::exception& e) {
    line["status"] = "failed";
    line["error"] = e.what();
  }
  line["wall_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return line.dump();
}

nlohmann::json ParseStudyPointLine(const std::string& text, const std::string& where) {
  nlohmann::json line;
  try {
    line = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where, "--resume", std::string("not a line wheeltrack wrote: ") + e.what());
  }
  const auto fail = [&](const std::string& why) {
    throw InputError(where, "--resume", "not a line wheeltrack wrote: " + why);
  };
  if (!line.is_object() || !line.contains("point") || !line["point"].is_number_unsigned() ||
      !line.contains("status") || !line["status"].is_string())
    fail("no point and status");
  const std::string status = line["status"].get<std::string>();
  if (status != "ok" && status != "failed") fail("the status is neither ok nor failed");
  if (line.contains("error") && !line["error"].is_string()) fail("an error that is not text");
  if (line.contains("wall_s") && !line["wall_s"].is_number()) fail("a wall_s that is no number");
  if (status == "ok" && !line.contains("summary")) fail("an ok point without its summary");
  if (line.contains("summary") && !line["summary"].is_object()) fail("a summary that is no object");
  // (the whole line: sweep.json copies its summary, and writing nests once per level)
  if (Depth(line) > kMaxLineDepth)
    fail("nested deeper than " + std::to_string(kMaxSummaryDepth) + " levels");
  return line;
}

std::vector<std::pair<std::string, double>> ScalarOutputs(const nlohmann::json& summary) {
  std::vector<std::pair<std::string, double>> out;
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    if (it.key() == "wall_time_s") continue;
    Flatten(it.value(), it.key(), &out);
    if (it.key() == "contact_loss" && it.value().is_array()) {
      double total = 0.0;
      for (const auto& loss : it.value())
        if (loss.is_object() && loss.contains("end_s") && loss["end_s"].is_number() &&
            loss.contains("start_s") && loss["start_s"].is_number())
          total += loss["end_s"].get<double>() - loss["start_s"].get<double>();
      out.emplace_back("contact_loss.total_s", total);
    }
  }
  return out;
}

}  // namespace wt
