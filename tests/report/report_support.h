// Helpers of the report tests: sample run folders made with the built binary, and a synthetic
// calibration folder (a real calibration takes half a minute).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"
#include "base/json.h"
#include "report/report.h"

namespace wt::report_test {

namespace fs = std::filesystem;
using cli_test::kPaperCase;
using cli_test::ReadFile;
using cli_test::RunResult;
using cli_test::RunWheeltrack;
using cli_test::ScratchDir;
using cli_test::WriteFile;

// The short paper case of the issue: 0.2 s (one impact at 0.14 s), every 5th step written.
inline const std::vector<std::string> kShortPaper = {"--set", "simulation.duration=0.2", "--set",
                                                     "output.every=5"};

// Simulates the short paper case into `folder` with --report.
inline RunResult SimulateShortPaper(const fs::path& work_dir, const fs::path& folder) {
  std::vector<std::string> args = {"simulate", kPaperCase.string()};
  args.insert(args.end(), kShortPaper.begin(), kShortPaper.end());
  for (const char* extra : {"--report", "--out"}) args.push_back(extra);
  args.push_back(folder.string());
  return RunWheeltrack(args, work_dir);
}

// A sweep of two speeds over 0.01 s, the second of which (10060 km/h) cannot run: the wheel
// would leave the modelled rail. So the folder has an ok row and a failed one.
inline RunResult SweepWithAFailure(const fs::path& work_dir, const fs::path& folder) {
  return RunWheeltrack({"sweep", kPaperCase.string(), "--range", "vehicle.speed_kmh=60:10060:10000",
                        "--set", "simulation.duration=0.01", "--set", "output.every=10", "--report",
                        "--out", folder.string()},
                       work_dir);
}

// A calibration folder as `wheeltrack calibrate` writes it: calibration.json with two
// parameters, a warning and a failure, evaluations.csv with one failed row, fitted_s1.csv with
// 6000 samples (a spike at sample 4321) and case.fitted.toml.
inline void WriteCalibrationFolder(const fs::path& folder) {
  fs::create_directories(folder);
  WriteFile(folder / "calibration.json", R"({
    "condition_number" : 1234.5,
    "correlation" : [ [ 1.0, 0.991 ], [ 0.991, 1.0 ] ],
    "cost" : 12.5,
    "cost_history" : [ 900.0, 40.0, 12.6, 12.5 ],
    "evaluations" : 5,
    "failures" : 1,
    "iterations" : 3,
    "method" : "ceres_lm",
    "name" : "synthetic-fit",
    "parameters" : [
      { "at_bound" : false, "initial" : 182e6, "lower" : 50e6,
        "name" : "track.support.pad_stiffness", "relative_error" : 0.3, "scale" : "log",
        "sensitivity" : 0.06, "standard_error" : 42e6,
        "upper" : 400e6, "value" : 141e6, "well_determined" : false,
        "prior" : { "mean" : 140e6, "sd" : 30e6 } },
      { "at_bound" : true, "initial" : 0.0, "lower" : -0.002, "name" : "s1.offset",
        "relative_error" : 0.01, "scale" : "linear", "sensitivity" : 1.5, "standard_error" : 2e-5,
        "upper" : 0.002, "value" : 0.002, "well_determined" : true }
    ],
    "residual_lag1_autocorrelation" : 0.7,
    "residuals" : 6000,
    "s2" : 1.02,
    "starts" : [ { "cost" : 12.5, "iterations" : 3,
                   "termination" : "Function tolerance reached." } ],
    "success" : true,
    "termination" : "Function tolerance reached.",
    "wall_time_s" : 4.5,
    "warnings" : [
      "track.support.pad_stiffness is poorly determined: standard error 30 % of its value",
      "s1.offset is at its upper bound",
      "a <b>tag</b> & an address http://example.invalid" ]
  })");
  WriteFile(folder / "evaluations.csv",
            "index,purpose,track.support.pad_stiffness,s1.offset,cost,status,wall_time_s\n"
            "0,residual,182000000,0,900,ok,0.9\n"
            "1,jacobian,182036400,0,880,ok,0.9\n"
            "2,residual,60000000,0.001,,diverged at step 812 (t = 0.00406 s),0.4\n"
            "3,residual,141000000,0.002,12.6,ok,0.9\n"
            "4,analysis,141000000,0.002,12.5,ok,0.9\n");
  std::string fitted = "time [s],measured [m/s^2],simulated [m/s^2],residual [sd]\n";
  for (int i = 0; i < 6000; ++i) {
    const double t = i * 4e-5;
    double measured = 10 * std::sin(2 * M_PI * 50 * t) + (i % 7) * 0.3;
    if (i == 4321) measured = 987.5;  // a one-sample spike
    if (i == 1234) measured = -654.25;
    const double simulated = 10 * std::sin(2 * M_PI * 50 * t);
    fitted += std::to_string(t) + "," + std::to_string(measured) + "," + std::to_string(simulated) +
              "," + std::to_string((simulated - measured) / 11.6) + "\n";
  }
  WriteFile(folder / "fitted_s1.csv", fitted);
  WriteFile(folder / "case.fitted.toml",
            "format_version = 1\nname = \"synthetic\"\n[track.support]\npad_stiffness = 141e6\n"
            "[vehicle]\nnames = [\"contact_mass\", \"wheelset\"]\nmasses = [110.0, 640.0]\n");
}

// Whether `file` starts with the PNG signature.
inline bool IsPng(const fs::path& file) {
  const std::string bytes = ReadFile(file);
  return bytes.size() > 8 && bytes.compare(0, 8, "\x89PNG\r\n\x1a\n") == 0;
}

}  // namespace wt::report_test
