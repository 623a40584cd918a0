// `wheeltrack sweep`: a study over a design (study/design.h), its points on threads or MPI
// ranks (study/executor.h), each finished point journaled (study/journal.h) so that --resume
// continues a killed study, and one result table in input order (study/study_table.h).
#include <charconv>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "base/json.h"
#include "cli/commands.h"
#include "io/run_folder.h"
#include "io/toml_file.h"
#include "model/case.h"
#include "model/run_output.h"
#include "study/executor.h"
#include "study/given_data.h"
#include "study/journal.h"
#include "study/sensitivity.h"
#include "study/study_point.h"
#include "study/study_table.h"

namespace wt {
namespace fs = std::filesystem;

namespace {

using Lines = std::vector<std::optional<nlohmann::json>>;

// The points whose cases a study reads before it starts, looking for one that is valid.
constexpr size_t kPointsCheckedUpFront = 1000;

// --shard i/N as (i - 1, N); (0, 1) without it.
std::pair<size_t, size_t> ParseShard(const std::string& text) {
  if (text.empty()) return {0, 1};
  const size_t slash = text.find('/');
  // Digits only: no sign, no blank (std::stoul would take "-1" as 2^64 - 1).
  auto whole = [](std::string_view digits, size_t* value) {
    auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), *value);
    return !digits.empty() && ec == std::errc() && end == digits.data() + digits.size();
  };
  size_t index = 0, count = 0;
  if (slash == std::string::npos || !whole(std::string_view(text).substr(0, slash), &index) ||
      !whole(std::string_view(text).substr(slash + 1), &count))
    throw InputError("--shard", text, "expected i/N, e.g. 2/8");
  if (count < 1 || index < 1 || index > count)
    throw InputError("--shard", text, "expected i/N with 1 <= i <= N");
  return {index - 1, count};
}

// What the progress folder must match on --resume, and what sweep.json records: the case file
// as read, the overrides, the design and the shard.
nlohmann::json Identity(const StudyInputs& inputs, const std::string& shard) {
  std::ostringstream base;
  base << inputs.base;
  std::string values;
  for (const std::string& v : inputs.design.values) values += v + '\n';
  return {{"case_file", inputs.case_file},
          {"case_fingerprint", Fingerprint(base.str())},
          {"overrides", inputs.overrides},
          {"design", inputs.design.source},
          {"keys", inputs.design.keys},
          {"points", inputs.design.points()},
          {"design_fingerprint", Fingerprint(values)},
          {"shard", shard}};
}

// The default outputs of a sensitivity analysis, those the first ok row has.
std::vector<std::string> SensitivityOutputs(const SweepOptions& options, const StudyTable& table) {
  if (!options.sensitivity.empty()) return options.sensitivity;
  std::vector<std::string> outputs;
  for (const std::string& o : table.outputs)
    if (o == "peak.contact_force_N" || o == "peak.impact_force_ratio" || o == "impacts.1.time_s" ||
        o == "contact_loss.total_s" || o.rfind("accel_g.", 0) == 0)
      outputs.push_back(o);
  return outputs;
}

// sensitivity.csv: the Sobol indices of each output against each key, with their intervals.
// The design's keys as numbers (row-major, points x keys), for the given-data estimator; false
// if a key has a value that is not a number.
bool NumericInputs(const StudyDesign& design, const StudyTable& table, std::vector<double>* x) {
  x->clear();
  for (const StudyTable::Row& r : table.rows)
    for (const std::string& v : r.values) {
      double number = NAN;
      if (!ParseFiniteNumber(v, &number)) return false;
      x->push_back(number);
    }
  return x->size() == table.rows.size() * design.keys.size();
}

// sensitivity.csv: per output and key the first-order and total Sobol indices with their
// intervals: a saltelli design by its own estimators (study/sensitivity.h), any other sampled
// design or table of points by the given-data estimator (first order only, study/given_data.h).
std::string SensitivityCsv(const SweepOptions& options, const StudyDesign& design,
                           const StudyTable& table, nlohmann::json* json) {
  std::string csv =
      "output,parameter,first_order,first_low,first_high,total,total_low,total_high,"
      "rows_used,rows_dropped,method\n";
  const int d = static_cast<int>(design.keys.size());
  const bool saltelli = design.kind == "saltelli";
  const char* method = saltelli ? "saltelli" : "given data";
  std::vector<double> x;
  if (!saltelli && !NumericInputs(design, table, &x)) return "";
  auto number = [](double v) { return std::isfinite(v) ? FormatSignificant(v, 6) : std::string(); };
  for (const std::string& output : SensitivityOutputs(options, table)) {
    const std::vector<double> column = table.Column(output);
    if (column.empty()) {  // after a long study: said, and the folder is written all the same
      std::cerr << "wheeltrack: warning: --sensitivity: " << output
                << ": no point of the study has this output (see the columns of sweep.csv)\n";
      (*json)[output] = {{"error", "no point of the study has this output"}, {"method", method}};
      continue;
    }
    SobolIndices s;
    try {
      if (saltelli) {
        s = EstimateSobolIndices(column, d, SobolIndexOptions{});
      } else {
        const GivenDataIndices g =
            EstimateFirstOrderFromGivenData(x, d, column, 0, SobolIndexOptions{});
        s.rows_used = g.rows_used;
        s.rows_dropped = g.rows_dropped;
        s.first = g.first;
        s.first_low = g.first_low;
        s.first_high = g.first_high;
        s.total = s.total_low = s.total_high = std::vector<double>(d, NAN);
      }
    } catch (const std::invalid_argument& e) {
      (*json)[output] = {{"error", e.what()}, {"method", method}};
      continue;
    }
    nlohmann::json entry = {
        {"rows_used", s.rows_used}, {"rows_dropped", s.rows_dropped}, {"method", method}};
    for (int i = 0; i < d; ++i) {
      csv.append(CsvSafeField(output)).append(",").append(CsvSafeField(design.keys[i]));
      for (double v : {s.first[i], s.first_low[i], s.first_high[i], s.total[i], s.total_low[i],
                       s.total_high[i]})
        csv.append(",").append(number(v));  // (not "," + ...: GCC 12's false -Wrestrict)
      csv.append(",").append(std::to_string(s.rows_used)).append(",");
      csv.append(std::to_string(s.rows_dropped)).append(",").append(method).append("\n");
      entry["parameters"][design.keys[i]] = {{"first_order", s.first[i]},
                                             {"first_interval", {s.first_low[i], s.first_high[i]}},
                                             {"total", s.total[i]},
                                             {"total_interval", {s.total_low[i], s.total_high[i]}}};
    }
    (*json)[output] = std::move(entry);
  }
  return csv;
}

// The case's name (after a --set name=...), for the default folder runs/<name>-sweep.
std::string CaseNameOf(const StudyInputs& inputs) {
  std::string name = inputs.base["name"].value<std::string>().value_or("case");
  for (const std::string& o : inputs.overrides)
    if (o.rfind("name=", 0) == 0) name = o.substr(5);
  return name;
}

// sweep.json: the study, then per point its values, status and summary (or error).
nlohmann::json StudyJson(const StudyInputs& inputs, const nlohmann::json& identity,
                         const std::vector<size_t>& points, const Lines& lines, bool interrupted) {
  nlohmann::json rows = nlohmann::json::array();
  const StudyDesign& design = inputs.design;
  for (size_t p : points) {
    nlohmann::json row = {{"point", p}};
    for (size_t k = 0; k < design.keys.size(); ++k)
      row["values"][design.keys[k]] = design.Value(p, k);
    // The first key's value as a number, as the one-key sweeps had it (the report's x axis).
    try {
      row["value"] = std::stod(design.Value(p, 0));
    } catch (const std::exception&) {
      row["value"] = design.Value(p, 0);
    }
    if (!lines[p]) {
      row["status"] = "not run";
      row["error"] = "not run: the study was interrupted";
    } else {
      for (const char* member : {"status", "summary", "error", "wall_s"})
        if (lines[p]->contains(member)) row[member] = lines[p]->at(member);
      // The summary as summary.json has it (the journal keeps the wall time apart).
      if (row.contains("summary") && row.contains("wall_s"))
        row["summary"]["wall_time_s"] = row["wall_s"];
    }
    rows.push_back(std::move(row));
  }
  nlohmann::json json = identity;
  json["key"] = design.keys[0];
  json["case"] = inputs.case_file;
  json["kind"] = design.kind;
  json["interrupted"] = interrupted;
  json["rows"] = std::move(rows);
  return json;
}

struct Progress {
  size_t total = 0, done = 0, failed = 0, computed = 0;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last = start;
  void Print(bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!force && now - last < std::chrono::seconds(10)) return;
    last = now;
    const double elapsed = std::chrono::duration<double>(now - start).count();
    std::cerr << "sweep: " << done << " of " << total << " points, " << failed << " failed, "
              << FormatSignificant(elapsed, 3) << " s";
    if (computed > 0 && done < total)
      std::cerr << " (about " << FormatSignificant(elapsed / computed * (total - done), 2)
                << " s left)";
    std::cerr << "\n";
  }
};

// Writes the study's folder (sweep.csv, sweep.json and, for a complete saltelli design,
// sensitivity.csv) from the journal lines of `points`.
// Returns whether it wrote sensitivity.csv.
bool WriteStudyFolder(const SweepOptions& options, const StudyInputs& inputs,
                      const nlohmann::json& identity, const std::vector<size_t>& points,
                      const Lines& lines, bool interrupted, const nlohmann::json& run,
                      const fs::path& out) {
  const StudyTable table = BuildStudyTable(inputs.design, points, lines);
  nlohmann::json json = StudyJson(inputs, identity, points, lines, interrupted);
  json.update(run);  // this run's counts: computed, resumed, workers, processes
  // --resume replaces the folder an interrupted run of the study wrote.
  StagedDirectory staged(out, {options.overwrite || options.resume, options.force_delete, "sweep"});
  WriteText(staged.path() / "sweep.csv", StudyTableCsv(table));
  const std::vector<Hdf5TableColumn> columns = StudyTableColumns(table);
  WriteTableHdf5(staged.path() / "sweep.h5", {WHEELTRACK_VERSION, CaseNameOf(inputs), 1}, "sweep",
                 columns);
  const bool complete_design =
      !interrupted && ParseShard(identity.value("shard", std::string())).second == 1;
  bool sensitivity_written = false;
  if (inputs.design.kind != "grid" && complete_design) {
    nlohmann::json sensitivity = nlohmann::json::object();
    const std::string csv = SensitivityCsv(options, inputs.design, table, &sensitivity);
    if (!csv.empty()) {
      WriteText(staged.path() / "sensitivity.csv", csv);
      json["sensitivity"] = std::move(sensitivity);
      sensitivity_written = true;
    }
  }
  WriteText(staged.path() / "sweep.json", ToJson(json));
  staged.Commit();
  return sensitivity_written;
}

// The sweep.json of a shard folder.
nlohmann::json ReadShard(const fs::path& folder) {
  std::ifstream in(folder / "sweep.json");
  if (!in) throw InputError(folder.string(), "--merge", "has no sweep.json (not a sweep folder)");
  const std::string file = (folder / "sweep.json").string();
  nlohmann::json shard;
  try {
    shard = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(file, "--merge", std::string("unreadable: ") + e.what());
  }
  // The shape a study's sweep.json has (a one-key sweep of an earlier version has no keys).
  auto fail = [&](const std::string& why) {
    throw InputError(file, "--merge", why + " (not the sweep.json of a study)");
  };
  if (!shard.is_object() || !shard.contains("keys") || !shard["keys"].is_array() ||
      shard["keys"].empty() || !shard.contains("points") || !shard["points"].is_number_unsigned() ||
      !shard.contains("rows") || !shard["rows"].is_array())
    fail("no keys, points or rows");
  for (const nlohmann::json& key : shard["keys"])
    if (!key.is_string()) fail("a key that is not text");
  for (const nlohmann::json& row : shard["rows"]) {
    const bool shaped = row.is_object() && row.contains("point") &&
                        row["point"].is_number_unsigned() && row.contains("status") &&
                        row["status"].is_string() && row.contains("values") &&
                        row["values"].is_object();
    if (!shaped) fail("a row without its point, status or values");
    for (const nlohmann::json& key : shard["keys"])
      if (!row["values"].contains(key.get<std::string>()) ||
          !row["values"][key.get<std::string>()].is_string())
        fail("row of point " + std::to_string(row["point"].get<size_t>()) + " lacks the value of " +
             key.get<std::string>());
    if (row["status"] == "ok" && !(row.contains("summary") && row["summary"].is_object()))
      fail("an ok row without its summary");
  }
  return shard;
}

// The design of merged shards, from their rows' values (every point is in one of them).
StudyDesign DesignOfRows(const nlohmann::json& first, const Lines& rows_by_point,
                         const std::vector<nlohmann::json>& values) {
  StudyDesign design;
  design.kind = first.value("kind", "grid");
  design.source = first.value("design", "");
  design.keys = first.at("keys").get<std::vector<std::string>>();
  design.key_options.assign(design.keys.size(), "--merge");
  for (size_t p = 0; p < rows_by_point.size(); ++p)
    for (const std::string& k : design.keys)
      design.values.push_back(values[p].at(k).get<std::string>());
  if (design.kind == "saltelli")
    design.saltelli_rows = static_cast<int>(rows_by_point.size() / (design.keys.size() + 2));
  return design;
}

// sweep --merge A B ...: the shards of one study joined into the folder the study would have
// written in one run.
int MergeSweeps(const SweepOptions& options) {
  if (options.out.empty())
    throw InputError("--merge", "--out", "give the merged folder with --out");
  std::vector<nlohmann::json> shards;
  for (const std::string& folder : options.merge) shards.push_back(ReadShard(folder));
  const nlohmann::json& first = shards[0];
  auto same_study = [&](const nlohmann::json& a) {
    for (const char* k :
         {"case_fingerprint", "overrides", "design", "design_fingerprint", "points"})
      if (a.value(k, nlohmann::json()) != first.value(k, nlohmann::json())) return false;
    return true;
  };
  const size_t points = first.value("points", size_t{0});
  Lines lines(points);
  std::vector<nlohmann::json> values(points);
  for (size_t s = 0; s < shards.size(); ++s) {
    const std::string& folder = options.merge[s];
    if (!same_study(shards[s]))
      throw InputError(folder, "--merge", "is a shard of another study than " + options.merge[0]);
    if (shards[s].value("interrupted", false))
      throw InputError(folder, "--merge", "is an interrupted shard; finish it with --resume first");
    for (const nlohmann::json& row : shards[s].at("rows")) {
      const size_t p = row.at("point").get<size_t>();
      if (p >= points) throw InputError(folder, "--merge", "a point outside the study");
      if (lines[p])
        throw InputError(folder, "--merge", "point " + std::to_string(p) + " is in two shards");
      nlohmann::json line = {{"point", p}};
      for (const char* member : {"status", "summary", "error", "wall_s"})
        if (row.contains(member)) line[member] = row.at(member);
      lines[p] = std::move(line);
      values[p] = row.at("values");
    }
  }
  for (size_t p = 0; p < points; ++p)
    if (!lines[p])
      throw InputError("--merge", options.merge[0],
                       "point " + std::to_string(p) + " is in no shard given (" +
                           std::to_string(shards.size()) + " shards given)");
  StudyInputs inputs;
  inputs.case_file = first.value("case_file", "");
  inputs.overrides = first.value("overrides", std::vector<std::string>{});
  inputs.design = DesignOfRows(first, lines, values);
  nlohmann::json identity = first;
  // Not this folder's: the shard's own run (its counts and times).
  for (const char* k : {"rows", "sensitivity", "interrupted", "key", "case", "kind", "computed",
                        "resumed", "workers", "processes", "wall_s", "coordinator_s"})
    identity.erase(k);
  identity["shard"] = "";
  std::vector<size_t> all(points);
  for (size_t p = 0; p < points; ++p) all[p] = p;
  CheckStagingTarget(options.out, {options.overwrite, options.force_delete, "sweep"}, options.out);
  const bool sensitivity = WriteStudyFolder(
      options, inputs, identity, all, lines, false,
      {{"computed", 0}, {"resumed", 0}, {"merged_shards", shards.size()}}, options.out);
  std::cout << "merged " << shards.size() << " shards, " << points
            << " points\nresults: " << options.out << "/ (sweep.csv, sweep.h5, sweep.json"
            << (sensitivity ? ", sensitivity.csv" : "") << ")\n";
  return 0;
}

StudyInputs ReadInputs(const SweepOptions& options) {
  StudyInputs inputs;
  inputs.case_file = options.case_file;
  inputs.base = ReadTomlFile(options.case_file);
  inputs.overrides = options.overrides;
  inputs.design = MakeDesign(options.design);
  // The points' cases, read up front until one is valid (each takes about a millisecond): a
  // --set or a case file that no point can take fails the study at once, a point the case
  // refuses is that point's failure.
  std::optional<InputError> first_error;
  for (size_t p = 0; p < std::min(inputs.design.points(), kPointsCheckedUpFront); ++p) {
    try {
      StudyPointCase(inputs, p);
      return inputs;
    } catch (const InputError& e) {
      if (!first_error) first_error = e;
    }
  }
  if (inputs.design.points() <= kPointsCheckedUpFront) throw *first_error;
  return inputs;
}

// The study's folder, checked as StagedDirectory will check it, before any point runs
// (--resume may replace the folder an interrupted run of the study wrote).
fs::path CheckedOutFolder(const SweepOptions& options, const StudyInputs& inputs) {
  fs::path out = options.out.empty() ? fs::path("runs") / (CaseNameOf(inputs) + "-sweep")
                                     : fs::path(options.out).lexically_normal();
  // "runs/s1/" names the folder runs/s1 (its progress runs/s1.progress, not runs/s1/.progress).
  if (out.has_parent_path() && out.filename().empty()) out = out.parent_path();
  CheckStagingTarget(out, {options.overwrite || options.resume, options.force_delete, "sweep"},
                     out.string());
  return out;
}

// One run of a study on the coordinator: the journal, the finished points and the progress.
class StudyRun {
 public:
  StudyRun(const SweepOptions& options, const StudyInputs& inputs)
      : options_(options),
        inputs_(inputs),
        out_(CheckedOutFolder(options, inputs)),
        identity_(Identity(inputs, options.shard)),
        shard_(ParseShard(options.shard)),
        journal_(fs::path(out_.string() + ".progress"), identity_.dump(), options.resume,
                 options.overwrite || options.force_delete),
        lines_(inputs.design.points()) {
    for (size_t p = shard_.first; p < inputs.design.points(); p += shard_.second)
      points_.push_back(p);
    progress_.total = points_.size();
    for (size_t i = 0; i < journal_.finished().size(); ++i) {
      nlohmann::json line = ParseStudyPointLine(
          journal_.finished()[i],
          (journal_.folder() / "points.jsonl").string() + ":" + std::to_string(i + 1));
      const size_t p = line.at("point").get<size_t>();
      if (p >= lines_.size() || p % shard_.second != shard_.first || lines_[p]) continue;
      progress_.failed += line.value("status", "") != "ok";
      lines_[p] = std::move(line);
      ++progress_.done;
    }
    resumed_ = progress_.done;
    for (size_t p : points_)
      if (!lines_[p]) {
        requests_.push_back(std::to_string(p));
        request_point_.push_back(p);
      }
  }

  const std::vector<std::string>& requests() const { return requests_; }

  // A result of the executor: journaled (fsynced) unless the point was not run.
  void Take(size_t task, const std::string& text) {
    const auto start = std::chrono::steady_clock::now();
    nlohmann::json line = nlohmann::json::parse(text);
    if (line.value("status", "") != "not run") {
      journal_.Append(text);
      const bool ok = line.value("status", "") == "ok";
      if (!ok)
        std::cerr << "sweep: point " << request_point_[task]
                  << ": failed: " << OneLine(line.value("error", "")) << "\n";
      lines_[request_point_[task]] = std::move(line);
      ++progress_.done;
      ++progress_.computed;
      progress_.failed += !ok;
      progress_.Print(false);
    }
    sink_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }

  // Writes the folder; returns the exit status.
  int Finish(const Executor& executor) {
    const bool interrupted = progress_.done < points_.size();
    if (interrupted) journal_.Sync();  // the progress on disk before the folder is written
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - progress_.start).count();
    const bool sensitivity =
        WriteStudyFolder(options_, inputs_, identity_, points_, lines_, interrupted,
                         {{"computed", progress_.computed},
                          {"resumed", resumed_},
                          {"workers", executor.workers()},
                          {"processes", executor.processes()},
                          {"wall_s", wall},
                          {"coordinator_s", sink_s_}},
                         out_);
    if (!interrupted) journal_.Remove();
    const StudyDesign& design = inputs_.design;
    std::cout << "sweep of " << design.points() << " points (" << design.kind << ")"
              << (shard_.second > 1
                      ? ", shard " + options_.shard + ": " + std::to_string(points_.size())
                      : std::string())
              << ": " << progress_.failed << " failed, " << progress_.computed << " computed now, "
              << resumed_ << " resumed; " << executor.workers() << " workers on "
              << executor.processes() << " processes\nresults: " << out_.string()
              << "/ (sweep.csv, sweep.h5, sweep.json" << (sensitivity ? ", sensitivity.csv" : "")
              << ")\n";
    if (interrupted) {
      std::cerr << "wheeltrack: interrupted; " << progress_.done << " of " << points_.size()
                << " points finished, kept in " << out_.string() << "/ (the others are marked "
                << "'not run') and in " << journal_.folder().string()
                << "/; rerun with --resume to finish\n";
      return 130;
    }
    // 4: every point failed (an empty shard has none to fail).
    return !points_.empty() && progress_.failed == points_.size() ? 4 : 0;
  }

 private:
  const SweepOptions& options_;
  const StudyInputs& inputs_;
  const fs::path out_;
  const nlohmann::json identity_;
  const std::pair<size_t, size_t> shard_;  // (i - 1, N)
  StudyJournal journal_;
  Lines lines_;
  std::vector<size_t> points_;  // this shard's, in input order
  std::vector<std::string> requests_;
  std::vector<size_t> request_point_;
  Progress progress_;
  size_t resumed_ = 0;
  double sink_s_ = 0.0;  // the coordinator's time on the results: parse, journal, fsync
};

}  // namespace

int RunSweep(const SweepOptions& options) {
  if (!options.merge.empty()) return MergeSweeps(options);
  const StudyInputs inputs = ReadInputs(options);
  ParseShard(options.shard);  // checked on every process
  if (options.threads < 0)
    throw InputError("--threads", std::to_string(options.threads), "must be 0 or more");
  const int threads = options.threads > 0 ? options.threads : ExecutorIsDistributed() ? 1 : 0;
  std::unique_ptr<Executor> executor = MakeExecutor(
      [&inputs](const std::string& request) { return RunStudyPoint(inputs, std::stoul(request)); },
      threads);
  if (!executor->coordinator()) {
    executor->Serve();
    return 0;
  }
  StudyRun run(options, inputs);
  executor->Map(run.requests(), [&run](size_t task, std::string&& text) { run.Take(task, text); });
  return run.Finish(*executor);
}

}  // namespace wt
