// The FRF residual rows (core/frf_data.h) against closed forms: a "measurement" that is the
// model's own receptance times a known complex factor q, so that H / M = 1 / q exactly, in each
// quantity (receptance, mobility, accelerance) and each residual choice; the bands, the
// grouping by excitation and the spec's checks.
#include "core/frf_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>
#include <vector>

#include "base/errors.h"
#include "base/format.h"
#include "cli/cli_test_support.h"
#include "core/analysis.h"
#include "core/problem.h"
#include "model/case_io.h"

namespace wt::calib {
namespace {

// The CSV keeps 9 significant digits (io/run_folder.h): rows agree to ~1e-9 relative, times the
// 1/sd = 33 of the rows; 1e-6 leaves room and still fails on any real error (a wrong sign, a
// missed conversion is O(1)).
constexpr double kRowTolerance = 1e-6;
constexpr double kSd = 0.03, kPhaseSdDeg = 2.0;

const std::vector<double> kFrequencies = {30, 100, 450, 1000, 2500};
const std::complex<double> kFactor = std::polar(1.05, 3.0 * std::numbers::pi / 180);  // M = q H

// Writes the model's receptance from rail:node=156 to `respond`, times kFactor, as `unit`.
std::string WriteMeasurement(const cli_test::ScratchDir& dir, const Case& c,
                             const std::string& respond, FrfQuantity quantity,
                             const std::string& unit) {
  const TrackFrequencyResponse response(c.rail, c.track);
  const Eigen::MatrixXcd h = response.Receptance(ParseTrackPoint("rail:node=156"),
                                                 {ParseTrackPoint(respond)}, kFrequencies);
  std::string text = "frequency [Hz],m.real [" + unit + "],m.imag [" + unit + "],extra [-]\n";
  for (size_t k = 0; k < kFrequencies.size(); ++k) {
    const std::complex<double> m = FromReceptance(kFactor * h(k, 0), kFrequencies[k], quantity);
    text += FormatShortest(kFrequencies[k]) + "," + FormatShortest(m.real()) + "," +
            FormatShortest(m.imag()) + ",7\n";
  }
  static int written = 0;
  const std::string path = (dir.path() / ("m" + std::to_string(written++) + ".csv")).string();
  cli_test::WriteFile(path, text);
  return path;
}

FrfSpec Entry(const std::string& file, const std::string& respond, FrfResidual residual) {
  FrfSpec f;
  f.file = file;
  f.excite = "rail:node=156";
  f.respond = respond;
  f.residual = residual;
  f.noise_sd = kSd;
  f.phase_noise_deg = kPhaseSdDeg;
  return f;
}

TEST(FrfData, RowsAreTheClosedFormsInEveryQuantityAndResidual) {
  cli_test::ScratchDir dir("frf-data");
  const Case c = LoadCase(cli_test::kPaperCase.string());
  const double log_row = -std::log(std::abs(kFactor)) / kSd;  // ln|H| - ln|qH|
  const double phase_row = -std::arg(kFactor) / (kPhaseSdDeg * std::numbers::pi / 180);
  const std::complex<double> complex_row = (1.0 - kFactor) / (kSd * std::abs(kFactor));
  const std::vector<std::pair<FrfQuantity, std::string>> quantities = {
      {FrfQuantity::kReceptance, "m/N"},
      {FrfQuantity::kMobility, "m/s/N"},
      {FrfQuantity::kAccelerance, "m/s^2/N"}};
  for (const auto& [quantity, unit] : quantities) {
    SCOPED_TRACE(unit);
    // One file per residual choice: the same file twice would be refused as double counting.
    auto file = [&] { return WriteMeasurement(dir, c, "sleeper:16", quantity, unit); };
    const std::vector<FrfSpec> specs = {Entry(file(), "sleeper:16", FrfResidual::kLogMagnitude),
                                        Entry(file(), "sleeper:16", FrfResidual::kComplex),
                                        Entry(file(), "sleeper:16", FrfResidual::kMagnitudePhase)};
    const Eigen::MatrixXcd h = TrackFrequencyResponse(c.rail, c.track)
                                   .Receptance(ParseTrackPoint("rail:node=156"),
                                               {ParseTrackPoint("sleeper:16")}, kFrequencies);
    const FrfMeasurements frfs(specs, "spec.toml", c);
    const size_t n = kFrequencies.size();
    ASSERT_EQ(frfs.num_residuals(), static_cast<int>(5 * n));
    std::vector<double> rows(frfs.num_residuals());
    frfs.Residuals(frfs.Compute(c), rows);
    for (size_t k = 0; k < n; ++k) {
      EXPECT_NEAR(rows[k], log_row, kRowTolerance) << "log_magnitude " << k;
      // (H - M) / (sd |M|) with M = q H: the closed form rotated by the phase of H, in full (a
      // conjugated or rotated row fails).
      const std::complex<double> expected = complex_row * h(k, 0) / std::abs(h(k, 0));
      EXPECT_NEAR(rows[n + 2 * k], expected.real(), kRowTolerance) << "complex re " << k;
      EXPECT_NEAR(rows[n + 2 * k + 1], expected.imag(), kRowTolerance) << "complex im " << k;
      EXPECT_NEAR(rows[3 * n + 2 * k], log_row, kRowTolerance) << "magnitude_phase " << k;
      EXPECT_NEAR(rows[3 * n + 2 * k + 1], phase_row, kRowTolerance) << "phase " << k;
    }
    EXPECT_EQ(frfs.StatedRows(), std::vector<char>(5 * n, 1));
  }
}

TEST(FrfData, BandKeepsItsFrequenciesAndWeightReplacesTheSd) {
  cli_test::ScratchDir dir("frf-data-band");
  const Case c = LoadCase(cli_test::kPaperCase.string());
  const std::string file =
      WriteMeasurement(dir, c, "rail:node=156", FrfQuantity::kReceptance, "m/N");
  FrfSpec entry = Entry(file, "rail:node=156", FrfResidual::kLogMagnitude);
  entry.band_hz = {100, 1000};  // inclusive: 100, 450, 1000
  entry.noise_sd = 0;
  entry.weight = 2.0;
  const FrfMeasurements frfs({entry}, "spec.toml", c);
  ASSERT_EQ(frfs.num_residuals(), 3);
  std::vector<double> rows(3);
  frfs.Residuals(frfs.Compute(c), rows);
  for (double r : rows) EXPECT_NEAR(r, -2.0 * std::log(std::abs(kFactor)), kRowTolerance);
  EXPECT_EQ(frfs.StatedRows(), std::vector<char>(3, 0));
  EXPECT_EQ(frfs.WeightedEntries(), std::vector<std::string>{"frf[0]"});
  const std::vector<FittedFrf> fitted = frfs.Fitted(frfs.Compute(c));
  ASSERT_EQ(fitted.size(), 1u);
  EXPECT_EQ(fitted[0].frequency_hz, (std::vector<double>{100, 450, 1000}));
  EXPECT_NEAR(std::abs(fitted[0].measured[0] / fitted[0].fitted[0]), std::abs(kFactor),
              kRowTolerance);
}

TEST(FrfData, SpecChecksTheBandAndThePhaseNoise) {
  cli_test::ScratchDir dir("frf-spec");
  const std::string base = "format_version = 1\nbase_case = \"" + cli_test::kPaperCase.string() +
                           "\"\n[[parameter]]\nkey = \"track.support.pad_stiffness\"\n"
                           "initial = 1e8\nlower = 1e7\nupper = 1e9\n[[frf]]\nfile = \"h.csv\"\n"
                           "excite = \"rail:node=156\"\nrespond = \"sleeper:16\"\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"band_hz = [100]\n", "frf[0].band_hz: expected [lowest, highest] with lowest < highest"},
      {"band_hz = [300, 100]\n",
       "frf[0].band_hz: expected [lowest, highest] with lowest < highest"},
      {"residual = \"magnitude_phase\"\nnoise_sd = 0.03\n",
       "frf[0].phase_noise_deg: magnitude_phase with noise_sd needs the phase noise sd too"},
      {"residual = \"phase\"\n", "frf[0].residual"},
  };
  for (const auto& [extra, expected] : cases) {
    const std::filesystem::path spec = dir.path() / "spec.toml";
    cli_test::WriteFile(spec, base + extra);
    try {
      LoadCalibrationSpec(spec.string());
      ADD_FAILURE() << "no error for " << extra;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace wt::calib

namespace wt::calib {
namespace {

const std::string kHammerTwin =
    std::string(WHEELTRACK_SOURCE_DIR) + "/data/calibration/hammer-twin.toml";

// A key the FRF does not see is determined by its prior row: not refused as unidentifiable.
TEST(FrfIdentifiability, AParameterWithAPriorIsNotRefused) {
  CalibrationSpec spec = LoadCalibrationSpec(kHammerTwin);
  FreeParameter mass;
  mass.key = "vehicle.masses[1]";
  mass.initial = 640;
  mass.lower = 300;
  mass.upper = 1000;
  spec.parameters.push_back(mass);
  EXPECT_THROW(CalibrationProblem{spec}, InputError);
  spec.parameters.back().prior_mean = 640;
  spec.parameters.back().prior_sd = 20;
  EXPECT_NO_THROW(CalibrationProblem{spec});
}

// One FRF row per parameter: s^2 is undefined, but with every sd stated the standard errors
// are those of the stated noise, finite, and the analysis says so.
TEST(FrfIdentifiability, NoSpareRowsGivesStatedNoiseErrorsNotNaN) {
  CalibrationSpec spec = LoadCalibrationSpec(kHammerTwin);
  spec.parameters.resize(1);            // pad stiffness
  spec.frfs.resize(1);                  // the rail point receptance
  spec.frfs[0].band_hz = {19.9, 20.1};  // its 20 Hz row only
  const CalibrationProblem problem(spec);
  ASSERT_EQ(problem.num_residuals(), 1);
  const FitAnalysis a = AnalyzeFit(problem, problem.InitialPoint());
  EXPECT_TRUE(std::isfinite(a.parameters[0].standard_error));
  bool said = false;
  for (const std::string& w : a.warnings)
    said = said || w.find("as many parameters") != std::string::npos;
  EXPECT_TRUE(said);
}

}  // namespace
}  // namespace wt::calib
