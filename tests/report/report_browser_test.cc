// The report in a real browser: headless Chromium opens the report of a short paper case, a
// sweep and a calibration folder, and the test reads the page back (--dump-dom): every chart
// drew (as many <canvas> as charts), no error reached window.onerror, console.error or the
// content security policy, and a screenshot is a non-empty PNG. Skipped when Chromium is not
// installed (scripts/install-deps.sh installs it). With WHEELTRACK_REPORT_SCREENSHOTS=DIR the
// top of each page is also saved to DIR/report-<kind>.png (docs/images/ is made this way).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <regex>
#include <string>
#include <vector>

#include "report/report_support.h"

namespace wt::report_test {
namespace {

using cli_test::ShellQuote;

std::string ChromiumPath() {
  const char* env = std::getenv("WHEELTRACK_CHROMIUM");
  const std::string path = env && *env ? env : "/usr/bin/chromium";
  return access(path.c_str(), X_OK) == 0 ? path : "";
}

#define REQUIRE_CHROMIUM()                                                                 \
  const std::string chromium = ChromiumPath();                                             \
  if (chromium.empty())                                                                    \
  GTEST_SKIP() << "Chromium is not installed (/usr/bin/chromium; scripts/install-deps.sh " \
                  "installs it, or set WHEELTRACK_CHROMIUM)"

struct BrowserResult {
  int exit_code = -1;
  std::string out, err;
};

// Runs headless Chromium on `page` with a fresh profile and no network: `mode` is
// "--dump-dom" or "--screenshot=FILE".
BrowserResult RunChromium(const std::string& chromium, const fs::path& page,
                          const std::string& mode, int height = 5000) {
  ScratchDir profile("chromium-profile");
  const fs::path out = profile.path() / "stdout.txt", err = profile.path() / "stderr.txt";
  std::string command = "timeout 180 " + ShellQuote(chromium);
  for (const std::string& flag :
       {std::string("--headless"), std::string("--no-sandbox"), std::string("--disable-gpu"),
        std::string("--disable-quic"), std::string("--no-first-run"),
        std::string("--disable-background-networking"), std::string("--disable-component-update"),
        std::string("--disable-sync"), std::string("--hide-scrollbars"),
        "--user-data-dir=" + (profile.path() / "data").string(),
        "--window-size=1400," + std::to_string(height), std::string("--virtual-time-budget=15000"),
        std::string("--host-resolver-rules=MAP * ~NOTFOUND"), mode}) {
    command += ' ';
    command += ShellQuote(flag);
  }
  command += ' ';
  command += ShellQuote("file://" + fs::absolute(page).string());
  command += " >";
  command += ShellQuote(out.string());
  command += " 2>";
  command += ShellQuote(err.string());
  command += " </dev/null";
  const int status = std::system(command.c_str());
  BrowserResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadFile(out);
  result.err = ReadFile(err);
  return result;
}

std::string Attribute(const std::string& tag, const std::string& name) {
  const std::regex pattern(name + "=\"([^\"]*)\"");
  std::smatch match;
  return std::regex_search(tag, match, pattern) ? match[1].str() : std::string("(absent)");
}

size_t Count(const std::string& text, const std::string& what) {
  size_t count = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

// Opens `page`, checks that it drew at least `min_charts` charts without an error, takes a
// screenshot (unless `screenshot` is false: a page whose screenshot another test checks, which
// saves the seconds of a browser start); returns the page's DOM.
std::string CheckPage(const std::string& chromium, const fs::path& page, size_t min_charts,
                      const std::string& kind, int doc_height, const std::string& shot_name = "",
                      bool screenshot = true) {
  const BrowserResult dom = RunChromium(chromium, page, "--dump-dom");
  EXPECT_EQ(dom.exit_code, 0) << dom.err;
  const size_t html_start = dom.out.find("<html");
  EXPECT_NE(html_start, std::string::npos) << dom.out.substr(0, 500);
  if (html_start == std::string::npos) return "";
  const std::string html_tag =
      dom.out.substr(html_start, dom.out.find('>', html_start) - html_start);
  // The page says when every chart has drawn.
  EXPECT_EQ(Attribute(html_tag, "data-report-status"), "ready") << html_tag;
  EXPECT_EQ(Attribute(html_tag, "data-report-kind"), kind) << html_tag;
  const std::string charts = Attribute(html_tag, "data-charts");
  EXPECT_EQ(Attribute(html_tag, "data-charts-drawn"), charts) << html_tag;
  EXPECT_EQ(Attribute(html_tag, "data-report-errors"), "(absent)") << html_tag;
  const size_t canvases = Count(dom.out, "<canvas");
  EXPECT_EQ(std::to_string(canvases), charts) << html_tag;
  EXPECT_GE(canvases, min_charts);
  // No error: the error box stays hidden and empty.
  const std::regex box("<pre id=\"report-errors\"([^>]*)>([^<]*)</pre>");
  std::smatch match;
  EXPECT_TRUE(std::regex_search(dom.out, match, box)) << "no error box";
  if (!match.empty()) {
    EXPECT_NE(match[1].str().find("hidden"), std::string::npos) << match[2].str();
    EXPECT_EQ(match[2].str(), "");
  }
  // A screenshot with something in it.
  if (screenshot) {
    ScratchDir shots("report-screenshot");
    const fs::path png = shots.path() / "page.png";
    const BrowserResult shot = RunChromium(chromium, page, "--screenshot=" + png.string());
    EXPECT_EQ(shot.exit_code, 0) << shot.err;
    EXPECT_TRUE(fs::exists(png)) << shot.err;
    if (fs::exists(png)) {
      EXPECT_TRUE(IsPng(png));
      EXPECT_GT(fs::file_size(png), 50'000u);  // a blank 1400 x 5000 page is a few kB
    }
  }
  if (const char* dir = std::getenv("WHEELTRACK_REPORT_SCREENSHOTS"); dir && *dir) {
    fs::create_directories(dir);
    const fs::path doc =
        fs::path(dir) / ("report-" + (shot_name.empty() ? kind : shot_name) + ".png");
    RunChromium(chromium, page, "--screenshot=" + doc.string(), doc_height);
    std::cout << "screenshot: " << doc.string() << " (" << fs::file_size(doc) << " bytes)\n";
  }
  return dom.out;
}

TEST(ReportBrowser, SimulationReportDrawsEveryChartWithoutError) {
  REQUIRE_CHROMIUM();
  ScratchDir scratch("report-browser-sim");
  const fs::path folder = scratch.path() / "run";
  const RunResult run = SimulateShortPaper(scratch.path(), folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string dom = CheckPage(chromium, folder / "report.html", 20, "simulation", 2300);
  for (const char* text :
       {"Key results", "Rail displacement", "Rail acceleration, node 71", "Penetration \xCE\xB4(t)",
        "Load distribution across the contact zone", "Acceleration of the contact mass",
        "Maximum |acceleration| of each mass", "Wheel radius deviation", "Impact 1 at"})
    EXPECT_NE(dom.find(text), std::string::npos) << text;
}

// Sleeper 8 over a 1 mm void (a nonlinear support): the section of the supports draws its
// table, the force and the sleeper against the void.
TEST(ReportBrowser, SimulationReportDrawsTheNonlinearSupports) {
  REQUIRE_CHROMIUM();
  ScratchDir scratch("report-browser-supports");
  const fs::path case_file = scratch.path() / "hanging.toml";
  WriteFile(case_file, ReadFile(kPaperCase) +
                           "\n[[track.sleeper_override]]\nsleepers = [8]\n"
                           "ballast_gap = [1e-3, 0.0, 0.0, 0.0]\n");
  const fs::path folder = scratch.path() / "run";
  std::vector<std::string> args = {"simulate", case_file.string(), "--set",
                                   "integration.solver=modal"};
  args.insert(args.end(), kShortPaper.begin(), kShortPaper.end());
  for (const std::string& extra : {std::string("--report"), std::string("--out"), folder.string()})
    args.push_back(extra);
  const RunResult run = RunWheeltrack(args, scratch.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("sleeper 8 ballast1 (gap 1 mm): open at t = 0; closes "),
            std::string::npos)
      << run.out;
  const std::string dom =
      CheckPage(chromium, folder / "report.html", 22, "simulation", 2300, "simulation-supports",
                /*screenshot=*/false);
  for (const char* text : {"Nonlinear supports", "Support force, sleeper 8, ballast1 (gap 1 mm)",
                           "Sleeper 8 against the void", "ballast layer 1 + gap"})
    EXPECT_NE(dom.find(text), std::string::npos) << text;
}

TEST(ReportBrowser, SweepReportDrawsEveryChartWithoutError) {
  REQUIRE_CHROMIUM();
  ScratchDir scratch("report-browser-sweep");
  const fs::path folder = scratch.path() / "sweep";
  const RunResult run = SweepWithAFailure(scratch.path(), folder);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string dom = CheckPage(chromium, folder / "report.html", 14, "sweep", 1800);
  EXPECT_NE(dom.find("Failed points"), std::string::npos);
}

// A saltelli study of two keys: the Sobol-index table and one bar chart per output besides the
// figures (as dots against the first key).
TEST(ReportBrowser, StudyReportDrawsTheSobolIndices) {
  REQUIRE_CHROMIUM();
  ScratchDir scratch("report-browser-study");
  const fs::path folder = scratch.path() / "study";
  const RunResult run =
      RunWheeltrack({"sweep", kPaperCase.string(), "--set", "simulation.duration=0.002", "--sample",
                     "saltelli", "--samples", "8", "--vary", "wheel.defect.depth=0.0005:0.002",
                     "--vary", "vehicle.speed_kmh=40:120", "--sensitivity",
                     "peak.contact_force_N,accel_g.wheelset", "--report", "--out", folder.string()},
                    scratch.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string dom = CheckPage(chromium, folder / "report.html", 14 + 2, "sweep", 1800);
  for (const char* text : {"Study of wheel.defect.depth, vehicle.speed_kmh",
                           "Global sensitivity (Sobol indices)", "x axis:"})
    EXPECT_NE(dom.find(text), std::string::npos) << text;
}

TEST(ReportBrowser, ReceptanceReportDrawsEveryChartWithoutError) {
  REQUIRE_CHROMIUM();
  ScratchDir scratch("report-browser-receptance");
  const fs::path folder = scratch.path() / "rec";
  const RunResult run = RunWheeltrack(
      {"receptance", kPaperCase.string(), "--excite", "rail:node=156", "--respond", "rail:node=156",
       "--respond", "sleeper:16", "--decay-rate", "--out", folder.string(), "--report"},
      scratch.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // Magnitude, phase and the decay rate.
  const std::string dom = CheckPage(chromium, folder / "report.html", 3, "receptance", 1600);
  for (const char* text : {"Landmarks of the point receptance", "pinned\xE2\x80\x93pinned",
                           "Magnitude", "Phase", "Track decay rate"})
    EXPECT_NE(dom.find(text), std::string::npos) << text;
}

TEST(ReportBrowser, HammerReportDrawsEveryChartWithoutError) {
  REQUIRE_CHROMIUM();
  ScratchDir scratch("report-browser-hammer");
  const fs::path folder = scratch.path() / "ham";
  const RunResult run = RunWheeltrack(
      {"hammer", kPaperCase.string(), "--set", "integration.solver=modal", "--set",
       "simulation.time_step=1e-5", "--record", "0.2", "--at", "rail:node=156", "--respond",
       "rail:node=156", "--respond", "sleeper:16", "--out", folder.string(), "--report"},
      scratch.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  // H1 magnitude, phase and force level; the pulse window's force, displacements and 2
  // accelerations; the whole record's displacements and 2 accelerations.
  const std::string dom = CheckPage(chromium, folder / "report.html", 10, "hammer", 2200);
  for (const char* text : {"Hammer test of", "Processing", "Record tail to peak", "H1 receptance",
                           "Force spectrum level", "Force pulse and early response"})
    EXPECT_NE(dom.find(text), std::string::npos) << text;
}

TEST(ReportBrowser, CalibrationReportDrawsEveryChartWithoutError) {
  REQUIRE_CHROMIUM();
  ScratchDir scratch("report-browser-calibration");
  const fs::path folder = scratch.path() / "fit";
  WriteCalibrationFolder(folder);
  const RunResult run = RunWheeltrack({"report", folder.string()}, scratch.path());
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const std::string dom = CheckPage(chromium, folder / "report.html", 4, "calibration", 2300);
  for (const char* text : {"Identifiability warnings", "s1.offset is at its upper bound",
                           "diverged at step 812", "Correlation of the estimates", "Cost history"})
    EXPECT_NE(dom.find(text), std::string::npos) << text;
  // The warning's markup is text, not markup.
  EXPECT_NE(dom.find("a &lt;b&gt;tag&lt;/b&gt; &amp; an address"), std::string::npos);
}

}  // namespace
}  // namespace wt::report_test
