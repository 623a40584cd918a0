// The report: min/max decimation, the JSON writer, and the reports of a simulate, a sweep and a
// calibrate folder (self-contained, every channel, every peak kept). The browser test is in
// report_browser_test.cc.
#include "report/report.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

#include "base/json.h"
#include "report/csv_table.h"
#include "report/decimate.h"
#include "report/folder_data.h"
#include "report/report_support.h"

namespace wt::report_test {
namespace {

using ::wt::Json;

// ---- decimation -----------------------------------------------------------------------------

std::vector<double> Abscissa(size_t n) {
  std::vector<double> x(n);
  for (size_t i = 0; i < n; ++i) x[i] = i * 5e-6;
  return x;
}

// A random walk with single-sample spikes up and down at random places.
std::vector<double> SpikyTrace(size_t n, unsigned seed) {
  std::mt19937 random(seed);
  std::normal_distribution<double> step(0.0, 1.0);
  std::uniform_int_distribution<size_t> where(0, n - 1);
  std::vector<double> y(n);
  double v = 0;
  for (size_t i = 0; i < n; ++i) y[i] = v += step(random);
  for (int k = 0; k < 5; ++k) y[where(random)] += (k % 2 ? -1 : 1) * 1e3 * (k + 1);
  return y;
}

TEST(ReportDecimate, KeepsTheGlobalMinimumAndMaximumOfEveryTrace) {
  for (const auto& [n, buckets] : std::vector<std::pair<size_t, size_t>>{
           {80001, 2000}, {4001, 2000}, {12345, 7}, {100000, 1}, {5000, 2499}}) {
    const std::vector<double> x = Abscissa(n);
    std::vector<std::vector<double>> traces;
    for (unsigned seed = 1; seed <= 4; ++seed) traces.push_back(SpikyTrace(n, seed * 7 + n));
    // A trace that is flat but for one sample at the very end, and one at the very start.
    traces.emplace_back(n, 1.0);
    traces.back().back() = 99.0;
    traces.emplace_back(n, -1.0);
    traces.back().front() = -99.0;
    std::vector<std::span<const double>> spans(traces.begin(), traces.end());
    const report::Decimated d = report::DecimateMinMax(x, spans, buckets);
    ASSERT_TRUE(d.decimated) << n;
    ASSERT_EQ(d.x.size(), 2 * buckets);
    ASSERT_EQ(d.y.size(), traces.size());
    EXPECT_EQ(d.x.front(), x.front());
    EXPECT_EQ(d.x.back(), x.back());
    EXPECT_TRUE(std::is_sorted(d.x.begin(), d.x.end()));
    for (size_t k = 0; k < traces.size(); ++k) {
      ASSERT_EQ(d.y[k].size(), d.x.size());
      EXPECT_EQ(*std::max_element(d.y[k].begin(), d.y[k].end()),
                *std::max_element(traces[k].begin(), traces[k].end()))
          << "n " << n << ", trace " << k;
      EXPECT_EQ(*std::min_element(d.y[k].begin(), d.y[k].end()),
                *std::min_element(traces[k].begin(), traces[k].end()))
          << "n " << n << ", trace " << k;
    }
  }
}

TEST(ReportDecimate, EachBucketGivesItsMinimumAndMaximumInTheOrderTheyOccur) {
  const size_t n = 10007, buckets = 97;
  const std::vector<double> x = Abscissa(n), y = SpikyTrace(n, 3);
  const report::Decimated d = report::DecimateMinMax(x, {std::span<const double>(y)}, buckets);
  ASSERT_EQ(d.x.size(), 2 * buckets);
  for (size_t b = 0; b < buckets; ++b) {
    const size_t first = b * n / buckets, last = (b + 1) * n / buckets;
    const auto lo = std::min_element(y.begin() + first, y.begin() + last);
    const auto hi = std::max_element(y.begin() + first, y.begin() + last);
    EXPECT_EQ(d.x[2 * b], x[first]);
    EXPECT_EQ(d.x[2 * b + 1], x[last - 1]);
    EXPECT_EQ(d.y[0][2 * b], lo <= hi ? *lo : *hi) << b;
    EXPECT_EQ(d.y[0][2 * b + 1], lo <= hi ? *hi : *lo) << b;
  }
}

TEST(ReportDecimate, LeavesShortTracesUnchanged) {
  const std::vector<double> x = Abscissa(4000), y = SpikyTrace(4000, 5);
  const report::Decimated d = report::DecimateMinMax(x, {std::span<const double>(y)}, 2000);
  EXPECT_FALSE(d.decimated);
  EXPECT_EQ(d.x, x);
  EXPECT_EQ(d.y[0], y);
}

TEST(ReportDecimate, IgnoresNanAndRejectsMismatchedLengths) {
  const std::vector<double> x = Abscissa(1000);
  std::vector<double> y(1000, NAN);
  y[500] = 3.0;
  y[501] = -2.0;
  const report::Decimated d = report::DecimateMinMax(x, {std::span<const double>(y)}, 10);
  double hi = -1e300, lo = 1e300;
  int finite = 0;
  for (double v : d.y[0])
    if (!std::isnan(v)) hi = std::max(hi, v), lo = std::min(lo, v), ++finite;
  EXPECT_EQ(finite, 2);
  EXPECT_EQ(hi, 3.0);
  EXPECT_EQ(lo, -2.0);
  const std::vector<double> shorter(999, 0.0);
  EXPECT_THROW(report::DecimateMinMax(x, {std::span<const double>(shorter)}, 10),
               std::invalid_argument);
}

// ---- JSON -----------------------------------------------------------------------------------

TEST(ReportJson, ParsesTheRunFolderFormat) {
  const Json j =
      Json::parse(R"({ "a" : [1, -2.5e-3, 1E+2], "b" : { "c" : "x\"y\\z\n\u00e9\ud83d\ude00" },
                                 "t" : true, "f" : false, "n" : null })");
  ASSERT_TRUE(j.is_object());
  ASSERT_EQ(j["a"].size(), 3u);
  EXPECT_EQ(j["a"][1].get<double>(), -2.5e-3);
  EXPECT_EQ(j["a"][2].get<double>(), 100.0);
  EXPECT_EQ(j["b"]["c"].get<std::string>(), "x\"y\\z\n\xC3\xA9\xF0\x9F\x98\x80");
  EXPECT_TRUE(j["t"].get<bool>());
  EXPECT_FALSE(j["f"].get<bool>());
  EXPECT_TRUE(j["n"].is_null());
  EXPECT_TRUE(JsonMember(j, "missing").is_null());
  for (const char* bad : {"", "{", "[1,]", "{\"a\" 1}", "01x", "\"open", "[1] 2", "+1"})
    EXPECT_THROW(Json::parse(bad), Json::parse_error) << bad;
}

TEST(ReportJson, WritesTextThatIsSafeInsideAScriptElement) {
  Json j = Json::object();
  j["text"] = "</script><!-- & http://example.invalid/x \u2028";
  j["numbers"] = report::NumberArray({1.23456789, NAN, -0.0, 1e-300, 12345678}, 6);
  const std::string text = DumpScriptSafe(j);
  EXPECT_EQ(text.find("</"), std::string::npos) << text;
  EXPECT_EQ(text.find("<!--"), std::string::npos) << text;
  EXPECT_EQ(text.find("://"), std::string::npos) << text;
  // nlohmann's number text of the same values (was "[1.23457,null,0,1e-300,1.23457e+07]").
  EXPECT_NE(text.find("[1.23457,null,0.0,1e-300,12345700.0]"), std::string::npos) << text;
  const Json back = Json::parse(text);
  EXPECT_EQ(back["text"].get<std::string>(), j["text"].get<std::string>());
  EXPECT_EQ(back["numbers"].size(), 5u);
}

// ---- a simulation folder --------------------------------------------------------------------

// One short paper-case run with --report, shared by the tests of this suite.
class ReportSimulation : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = new ScratchDir("report-simulation");
    folder_ = scratch_->path() / "run";
    const RunResult result = SimulateShortPaper(scratch_->path(), folder_);
    ASSERT_EQ(result.exit_code, 0) << result.err;
    ASSERT_NE(result.out.find("report: " + (folder_ / "report.html").string()), std::string::npos)
        << result.out;
    html_ = ReadFile(folder_ / "report.html");
    data_ = report::ExtractReportData(html_);
  }
  static void TearDownTestSuite() {
    delete scratch_;
    scratch_ = nullptr;
  }
  static inline ScratchDir* scratch_ = nullptr;
  static inline fs::path folder_;
  static inline std::string html_;
  static inline Json data_;
};

// Max and min of a decimated series (nulls skipped).
std::pair<double, double> Extremes(const Json& values) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const Json& v : values)
    if (v.is_number()) lo = std::min(lo, v.get<double>()), hi = std::max(hi, v.get<double>());
  return {lo, hi};
}

// Element i of a number array as parsed back (null: NaN); NaN past the end.
double At(const Json& array, size_t i) {
  if (i < array.size()) return JsonNumberOr(array[i], NAN);
  ADD_FAILURE() << "index " << i << " past the end of an array of " << array.size();
  return NAN;
}

// Equal to the 6 significant digits the report writes.
void ExpectSixDigits(double shown, double exact, const std::string& what) {
  EXPECT_NEAR(shown, exact, 5.1e-6 * std::abs(exact) + 1e-300) << what;
}

TEST_F(ReportSimulation, IsOneSelfContainedPage) {
  ASSERT_FALSE(html_.empty());
  EXPECT_EQ(html_.find("http://"), std::string::npos);
  EXPECT_EQ(html_.find("https://"), std::string::npos);
  for (const char* external : {"<script src", "<link", "@import", "<iframe", "<img", "url("})
    EXPECT_EQ(html_.find(external), std::string::npos) << external;
  EXPECT_NE(html_.find("Content-Security-Policy"), std::string::npos);
  EXPECT_NE(html_.find("default-src 'none'"), std::string::npos);
  EXPECT_NE(html_.find("var uPlot="), std::string::npos);   // uPlot, inlined
  EXPECT_NE(html_.find("MIT License"), std::string::npos);  // with its licence
  EXPECT_EQ(data_["header"]["kind"].get<std::string>(), "simulation");
  EXPECT_EQ(data_["summary"]["case"].get<std::string>(), "paper-60kmh");
  EXPECT_LT(html_.size(), 5u << 20);
}

TEST_F(ReportSimulation, HasEveryChannelOfEveryCsvWithItsUnit) {
  int files = 0;
  for (const char* name : {"rail", "track", "vehicle", "contact"}) {
    const report::CsvTable table = report::ReadCsvTable(folder_ / (std::string(name) + ".csv"));
    const Json& group = data_["files"][name];
    ASSERT_TRUE(group.is_object()) << name;
    ++files;
    EXPECT_EQ(group["rows"].get<double>(), static_cast<double>(table.rows));
    ASSERT_EQ(group["channels"].size(), table.columns.size() - 1) << name;
    for (size_t k = 1; k < table.columns.size(); ++k) {
      const Json& ch = group["channels"][k - 1];
      EXPECT_EQ(ch["name"].get<std::string>(), table.columns[k].name);
      EXPECT_EQ(ch["unit"].get<std::string>(), table.columns[k].unit);
      EXPECT_EQ(ch["values"].size(), group["x"]["values"].size()) << ch["name"].get<std::string>();
    }
  }
  EXPECT_EQ(files, 4);
  // q(x): one offset per q column; the static snapshot and one per impact.
  const report::CsvTable load = report::ReadCsvTable(folder_ / "load_distribution.csv");
  const Json& ld = data_["load_distribution"];
  EXPECT_EQ(ld["offsets"].size(), load.columns.size() - 2);  // time, wheel_position, q...
  ASSERT_EQ(ld["snapshots"].size(), 1 + data_["summary"]["impacts"].size());
  for (const Json& s : ld["snapshots"]) EXPECT_EQ(s["q"].size(), ld["offsets"].size());
  // R_W(theta): both profiles, every sample.
  const report::CsvTable profile = report::ReadCsvTable(folder_ / "wheel_profile.csv");
  const Json& wp = data_["wheel_profile"];
  ASSERT_EQ(wp["channels"].size(), 2u);
  EXPECT_EQ(wp["theta"].size(), profile.rows);
  EXPECT_TRUE(wp["defect"].is_object());
  // Every case key of the schema, with its unit.
  bool found = false;
  for (const Json& f : data_["parameters"]["fields"])
    if (f["key"].get<std::string>() == "track.support.pad_stiffness") {
      found = true;
      EXPECT_EQ(f["unit"].get<std::string>(), "N/m");
      EXPECT_EQ(f["value"].get<double>(), 140e6);
    }
  EXPECT_TRUE(found);
}

TEST_F(ReportSimulation, DecimatedTracesKeepTheGlobalMaximumAndMinimum) {
  int decimated = 0;
  for (const char* name : {"rail", "track", "vehicle", "contact"}) {
    const report::CsvTable table = report::ReadCsvTable(folder_ / (std::string(name) + ".csv"));
    const Json& group = data_["files"][name];
    decimated += group["decimated"].get<bool>();
    EXPECT_LT(group["x"]["values"].size(), table.rows);  // 8001 rows -> 4000 points
    for (size_t k = 1; k < table.columns.size(); ++k) {
      const std::vector<double>& v = table.columns[k].values;
      const double hi = *std::max_element(v.begin(), v.end());
      const double lo = *std::min_element(v.begin(), v.end());
      const Json& ch = group["channels"][k - 1];
      const auto [shown_lo, shown_hi] = Extremes(ch["values"]);
      const std::string what = std::string(name) + "." + table.columns[k].name;
      ExpectSixDigits(shown_hi, hi, what + " max");
      ExpectSixDigits(shown_lo, lo, what + " min");
      EXPECT_EQ(ch["max"].get<double>(), hi) << what;
      EXPECT_EQ(ch["min"].get<double>(), lo) << what;
    }
  }
  EXPECT_EQ(decimated, 4);
  // The impact windows keep the peak contact force.
  ASSERT_FALSE(data_["windows"].empty());
  const Json& window = data_["windows"][0];
  const Json* force = nullptr;
  for (const Json& ch : window["files"]["contact"]["channels"])
    if (ch["name"].get<std::string>() == "contact_force") force = &ch;
  ASSERT_NE(force, nullptr);
  ExpectSixDigits(Extremes((*force)["values"]).second,
                  data_["summary"]["impacts"][0]["peak_force_N"].get<double>(), "window peak");
}

TEST_F(ReportSimulation, LoadDistributionSnapshotsAreTheNearestToEachImpact) {
  const report::CsvTable load = report::ReadCsvTable(folder_ / "load_distribution.csv");
  const std::vector<double>& time = load.columns[0].values;
  const Json& snapshots = data_["load_distribution"]["snapshots"];
  size_t k = 1;
  for (const Json& impact : data_["summary"]["impacts"]) {
    const double t = impact["time_s"].get<double>();
    double nearest = time[0];
    for (double s : time)
      if (std::abs(s - t) < std::abs(nearest - t)) nearest = s;
    EXPECT_EQ(snapshots[k]["time"].get<double>(), nearest);
    EXPECT_EQ(snapshots[k]["kind"].get<std::string>(), "impact");
    ++k;
  }
}

TEST_F(ReportSimulation, ReportCommandWritesTheSamePageWhereAsked) {
  const fs::path other = scratch_->path() / "elsewhere.html";
  const RunResult result =
      RunWheeltrack({"report", folder_.string(), "-o", other.string()}, scratch_->path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_NE(result.out.find("report: " + other.string()), std::string::npos) << result.out;
  Json again = report::ExtractReportData(ReadFile(other));
  Json first = data_;
  Json header = first["header"], header_again = again["header"];
  header["generated_at"] = "";
  header_again["generated_at"] = "";
  first["header"] = header;
  again["header"] = header_again;
  EXPECT_EQ(first.dump(), again.dump());
}

TEST(ReportCommand, RefusesAFolderThatIsNotARun) {
  ScratchDir scratch("report-bad");
  fs::create_directories(scratch.path() / "empty");
  for (const std::string& target : {std::string("empty"), std::string("missing")}) {
    const RunResult result = RunWheeltrack({"report", target}, scratch.path());
    EXPECT_EQ(result.exit_code, 2) << target;
    EXPECT_EQ(cli_test::LineCount(result.err), 1) << result.err;
    EXPECT_NE(result.err.find("wheeltrack: error: " + target), std::string::npos) << result.err;
  }
  EXPECT_FALSE(fs::exists(scratch.path() / "empty" / "report.html"));
  // A broken summary.json is bad input too, and no page is left behind.
  fs::create_directories(scratch.path() / "broken");
  WriteFile(scratch.path() / "broken" / "summary.json", "{ \"case\" : ");
  const RunResult broken = RunWheeltrack({"report", "broken"}, scratch.path());
  EXPECT_EQ(broken.exit_code, 2) << broken.err;
  EXPECT_NE(broken.err.find("not valid JSON"), std::string::npos) << broken.err;
  EXPECT_EQ(scratch.Entries().count("report.html"), 0u);
  for (const auto& entry : fs::directory_iterator(scratch.path() / "broken"))
    EXPECT_EQ(entry.path().filename(), "summary.json");
}

// ---- a sweep folder -------------------------------------------------------------------------

TEST(ReportSweep, HasEveryRowAndFigureAndTheFailure) {
  ScratchDir scratch("report-sweep");
  const fs::path folder = scratch.path() / "sweep";
  const RunResult result = SweepWithAFailure(scratch.path(), folder);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string html = ReadFile(folder / "report.html");
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  const Json data = report::ExtractReportData(html);
  EXPECT_EQ(data["header"]["kind"].get<std::string>(), "sweep");
  EXPECT_EQ(data["key"].get<std::string>(), "vehicle.speed_kmh");
  EXPECT_EQ(data["key_unit"].get<std::string>(), "km/h");
  ASSERT_EQ(data["values"].size(), 2u);
  EXPECT_EQ(data["status"][0].get<std::string>(), "ok");
  EXPECT_EQ(data["status"][1].get<std::string>(), "failed");
  EXPECT_FALSE(data["errors"][1].get<std::string>().empty());
  // Every figure of sweep.csv: the metrics and one per mass.
  std::set<std::string> ids;
  for (const Json& m : data["metrics"]) {
    ids.insert(m["id"].get<std::string>());
    ASSERT_EQ(m["values"].size(), 2u);
    // 0.01 s: no impact yet, so no first impact.
    const bool defined = m["id"].get<std::string>().rfind("first_impact", 0) != 0;
    EXPECT_EQ(std::isfinite(At(m["values"], 0)), defined) << m["id"].get<std::string>();
    EXPECT_FALSE(std::isfinite(At(m["values"], 1))) << m["id"].get<std::string>();
  }
  for (const char* id :
       {"peak_contact_force", "impact_force_ratio", "peak_time", "first_impact_time",
        "first_impact_peak", "impacts", "contact_loss_intervals", "contact_loss_total",
        "static_wheel_load", "accel_contact_mass", "accel_wheelset", "accel_bogie",
        "accel_car_body", "wall_time"})
    EXPECT_EQ(ids.count(id), 1u) << id;
  // The peak force is the one of sweep.json.
  const Json sweep = Json::parse(ReadFile(folder / "sweep.json"));
  EXPECT_EQ(At(data["metrics"][0]["values"], 0),
            sweep["rows"][0]["summary"]["peak"]["contact_force_N"].get<double>());
}

// ---- a calibration folder -------------------------------------------------------------------

TEST(ReportCalibration, HasParametersWarningsFailuresAndTraces) {
  ScratchDir scratch("report-calibration");
  const fs::path folder = scratch.path() / "fit";
  WriteCalibrationFolder(folder);
  const RunResult result = RunWheeltrack({"report", folder.string()}, scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  const std::string html = ReadFile(folder / "report.html");
  // Even the warning that names a web address leaves none in the page's text.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  const Json data = report::ExtractReportData(html);
  EXPECT_EQ(data["header"]["kind"].get<std::string>(), "calibration");
  const Json& r = data["result"];
  ASSERT_EQ(r["warnings"].size(), 3u);
  EXPECT_EQ(r["warnings"][2].get<std::string>(),
            "a <b>tag</b> & an address http://example.invalid");
  ASSERT_EQ(r["parameters"].size(), 2u);
  EXPECT_EQ(r["parameters"][0]["unit"].get<std::string>(), "N/m");
  EXPECT_EQ(r["parameters"][0]["prior"]["mean"].get<double>(), 140e6);
  EXPECT_EQ(r["parameters"][1]["unit"].get<std::string>(), "s");
  EXPECT_EQ(r["correlation"].size(), 2u);
  EXPECT_EQ(r["cost_history"].size(), 4u);
  // The failed evaluation, whole; the costs of the others.
  const Json& ev = data["evaluations"];
  ASSERT_EQ(ev["failed"].size(), 1u);
  EXPECT_EQ(ev["failed"][0][5].get<std::string>(), "diverged at step 812 (t = 0.00406 s)");
  EXPECT_EQ(ev["cost"].size(), 5u);
  EXPECT_FALSE(std::isfinite(At(ev["cost"], 2)));
  EXPECT_EQ(At(ev["cost"], 4), 12.5);
  // The trace: measured, simulated, residual, decimated with both spikes kept.
  ASSERT_EQ(data["fitted"].size(), 1u);
  const Json& trace = data["fitted"][0];
  EXPECT_EQ(trace["column"].get<std::string>(), "s1");
  EXPECT_TRUE(trace["decimated"].get<bool>());
  ASSERT_EQ(trace["channels"].size(), 3u);
  const Json& measured = trace["channels"][0];
  EXPECT_EQ(measured["name"].get<std::string>(), "measured");
  EXPECT_EQ(measured["unit"].get<std::string>(), "m/s^2");
  EXPECT_EQ(Extremes(measured["values"]).second, 987.5);
  EXPECT_EQ(Extremes(measured["values"]).first, -654.25);
  EXPECT_EQ(trace["channels"][2]["unit"].get<std::string>(), "sd");
  EXPECT_TRUE(data["parameters"].is_object());  // case.fitted.toml
}

// ---- size -----------------------------------------------------------------------------------

TEST(ReportSize, FullPaperCaseStaysUnderFiveMegabytes) {
  ScratchDir scratch("report-size");
  const fs::path folder = scratch.path() / "paper";
  const RunResult result = RunWheeltrack(
      {"simulate", kPaperCase.string(), "--report", "--quiet", "--out", folder.string()},
      scratch.path());
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_TRUE(result.out.empty()) << result.out;  // --quiet
  const auto bytes = fs::file_size(folder / "report.html");
  EXPECT_LT(bytes, 5u * 1000 * 1000) << bytes;
  std::cout << "report of the full paper case: " << bytes << " bytes\n";
  const Json data = report::ExtractReportData(ReadFile(folder / "report.html"));
  EXPECT_EQ(data["files"]["rail"]["rows"].get<double>(), 80001);
  EXPECT_EQ(data["files"]["rail"]["x"]["values"].size(), 4000u);
  EXPECT_EQ(data["windows"].size(), 2u);
}

}  // namespace
}  // namespace wt::report_test
