#include "study/study_point.h"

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
  try {
    nlohmann::json line = nlohmann::json::parse(text);
    const bool ok = line.is_object() && line.contains("status") && line["status"] == "ok";
    if (!line.is_object() || !line.contains("point") || !line.at("point").is_number_unsigned() ||
        !line.contains("status") || !line.at("status").is_string() ||
        (ok && !(line.contains("summary") && line.at("summary").is_object())))
      throw InputError(where, "--resume", "a line without its point and status");
    return line;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(where, "--resume", std::string("not a line wheeltrack wrote: ") + e.what());
  }
}

std::vector<std::pair<std::string, double>> ScalarOutputs(const nlohmann::json& summary) {
  std::vector<std::pair<std::string, double>> out;
  for (auto it = summary.begin(); it != summary.end(); ++it) {
    if (it.key() == "wall_time_s") continue;
    Flatten(it.value(), it.key(), &out);
    if (it.key() == "contact_loss" && it.value().is_array()) {
      double total = 0.0;
      for (const auto& loss : it.value())
        total += loss.value("end_s", 0.0) - loss.value("start_s", 0.0);
      out.emplace_back("contact_loss.total_s", total);
    }
  }
  return out;
}

}  // namespace wt
