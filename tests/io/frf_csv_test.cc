// FRF CSV reader (io/frf_csv.h): the accepted format, exact values, and one InputError
// (file:line, column, reason) per bad input.
#include "io/frf_csv.h"

#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <numbers>
#include <string>

#include "base/errors.h"

namespace wt {
namespace {

// polar(m, phase) rounds in the last bits: 4 ulp of the magnitude.
constexpr double kPolarTolerance = 1e-15;

std::string ErrorOf(const std::string& text) {
  try {
    ParseFrfCsv(text, "frf.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FrfCsv, ReadsRealImagAndMagnitudePhaseWithExtraColumns) {
  const std::string text =
      "\xEF\xBB\xBF"
      "frequency [Hz], rail:x=3.8.real [m/N],rail:x=3.8.imag [m/N],coherence [-],"
      "sleeper:16.magnitude [m/s^2/N],sleeper:16.phase [deg]\r\n"
      "10,1e-9,-2e-9,0.99,0.5,90\r\n"
      "+20,3e-9,4e-9,0.98,2,-180\r\n"
      "\n";
  const FrfTable t = ParseFrfCsv(text, "frf.csv");
  ASSERT_EQ(t.frequency_hz, (std::vector<double>{10, 20}));
  ASSERT_EQ(t.series.size(), 2u);
  const FrfSeries* rail = t.Find("rail:x=3.8");
  ASSERT_NE(rail, nullptr);
  EXPECT_EQ(rail->unit, "m/N");
  EXPECT_EQ(rail->values[1], std::complex<double>(3e-9, 4e-9));  // exact: no conversion
  const FrfSeries* sleeper = t.Find("sleeper:16");
  ASSERT_NE(sleeper, nullptr);
  EXPECT_EQ(sleeper->unit, "m/s^2/N");
  EXPECT_NEAR(sleeper->values[0].real(), 0.0, kPolarTolerance);
  EXPECT_NEAR(sleeper->values[0].imag(), 0.5, kPolarTolerance);
  EXPECT_NEAR(std::abs(std::arg(sleeper->values[1])), std::numbers::pi,
              kPolarTolerance);  // -180 deg
  EXPECT_EQ(t.Find("coherence"), nullptr);
}

struct Bad {
  const char* name;
  std::string text;
  std::string expected;  // the whole message
};

TEST(FrfCsv, RefusesBadInputWithFileLineColumnAndReason) {
  const std::string h = "frequency [Hz],p.real [m/N],p.imag [m/N]\n";
  const Bad cases[] = {
      {"not increasing", h + "10,1,1\n20,1,1\n15,1,1\n",
       "frf.csv:4: frequency: frequency 15 Hz is not above the previous 20 Hz: the frequencies "
       "must be strictly increasing"},
      {"repeated", h + "10,1,1\n10,1,1\n",
       "frf.csv:3: frequency: frequency 10 Hz is not above the previous 10 Hz: the frequencies "
       "must be strictly increasing"},
      {"negative", h + "-10,1,1\n", "frf.csv:2: frequency: frequency -10 Hz: must be > 0"},
      {"zero", h + "0,1,1\n", "frf.csv:2: frequency: frequency 0 Hz: must be > 0"},
      {"nan", h + "10,nan,1\n",
       "frf.csv:2: p.real: NaN and infinite values are not allowed: \"nan\""},
      {"inf", h + "10,1,-inf\n",
       "frf.csv:2: p.imag: NaN and infinite values are not allowed: \"-inf\""},
      {"mixed units", "frequency [Hz],p.real [m/N],p.imag [m/s/N]\n10,1,1\n",
       "frf.csv:1: p.imag: mixed units in the FRF p: \"m/s/N\" here, \"m/N\" in another of its "
       "columns"},
      {"not an FRF unit", "frequency [Hz],p.real [m],p.imag [m]\n10,1,1\n",
       "frf.csv:1: p.real: unit \"m\" is not an FRF unit; one of m/N, m/s/N, m/s^2/N "
       "(receptance, mobility, accelerance)"},
      {"phase not in deg", "frequency [Hz],p.magnitude [m/N],p.phase [rad]\n10,1,1\n",
       "frf.csv:1: p.phase: the unit of a phase must be deg, not \"rad\""},
      {"magnitude zero", "frequency [Hz],p.magnitude [m/N],p.phase [deg]\n10,0,1\n",
       "frf.csv:2: p.magnitude: magnitude 0: must be > 0"},
      {"half a pair", "frequency [Hz],p.real [m/N],q [-]\n10,1,1\n",
       "frf.csv:1: p: an FRF needs both p.real and p.imag, or both p.magnitude and p.phase "
       "columns"},
      {"time first", "time [s],p.real [m/N],p.imag [m/N]\n",
       "frf.csv:1: header: the first column must be \"frequency [Hz]\", not \"time [s]\""},
      {"no FRF", "frequency [Hz],q [-]\n10,1\n",
       "frf.csv:1: header: no FRF column: name them \"<id>.real [m/N]\" and \"<id>.imag [m/N]\" "
       "(or \"<id>.magnitude\" and \"<id>.phase [deg]\")"},
      {"no rows", h, "frf.csv:1: frequency: no data rows"},
      {"short row", h + "10,1\n",
       "frf.csv:2: p.imag: missing value: the row has 2 values, the header names 3 columns"},
      // Found by fuzz_frf_csv: an empty file was reported at line 0, which does not exist.
      {"empty", "", "frf.csv:1: header: the file is empty"},
      {"only a BOM", "\xEF\xBB\xBF", "frf.csv:1: header: the file is empty"},
      // Found by fuzz_frf_csv: a CR inside the header (CR-only line ends) was copied into the
      // message, which then did not print as one line.
      {"CR-only line ends", "frequency [Hz]\r20,1\r",
       "frf.csv:1: header: column 1 \"frequency [Hz]?20\" contains a control character"},
      {"CR inside a name", "frequency [Hz],p\r.real [m/N],p.imag [m/N]\n10,1,1\n",
       "frf.csv:1: header: column 2 \"p?.real [m/N]\" contains a control character"},
  };
  for (const Bad& bad : cases) EXPECT_EQ(ErrorOf(bad.text), bad.expected) << bad.name;
}

TEST(FrfCsv, RefusesMoreRowsThanTheLimit) {
  FrfCsvOptions options;
  options.max_rows = 2;
  const std::string text = "frequency [Hz],p.real [m/N],p.imag [m/N]\n1,1,1\n2,1,1\n3,1,1\n";
  try {
    ParseFrfCsv(text, "frf.csv", options);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              "frf.csv:4: frequency: more than 2 data rows: the file is too large "
              "(FrfCsvOptions::max_rows)");
  }
}

TEST(DecayRateCsv, ReadsTheCentresAndTheDecayRateIgnoringOtherColumns) {
  const DecayRateTable t = ParseDecayRateCsv(
      "band_centre [Hz],band_lower [Hz],decay_rate [dB/m]\r\n100,89.1,8.5\r\n125,112.2,+7.25\n",
      "tdr.csv");
  EXPECT_EQ(t.centre_hz, (std::vector<double>{100, 125}));
  EXPECT_EQ(t.decay_db_per_m, (std::vector<double>{8.5, 7.25}));
}

TEST(DecayRateCsv, RefusesBadInputWithFileLineColumnAndReason) {
  auto error = [](const std::string& text) {
    try {
      ParseDecayRateCsv(text, "tdr.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string h = "band_centre [Hz],decay_rate [dB/m]\n";
  EXPECT_EQ(error(h + "100,8\n80,7\n"),
            "tdr.csv:3: band_centre: band centre 80 Hz is not above the previous one: the bands "
            "must increase");
  EXPECT_EQ(error(h + "100,0\n"), "tdr.csv:2: decay_rate: decay rate 0 dB/m: must be > 0");
  EXPECT_EQ(error(h + "100,inf\n"),
            "tdr.csv:2: decay_rate: NaN and infinite values are not allowed: \"inf\"");
  EXPECT_EQ(error("band_centre [Hz],dr [dB/m]\n"),
            "tdr.csv:1: header: no column \"decay_rate [dB/m]\"");
  EXPECT_EQ(error(h), "tdr.csv:1: band_centre: no data rows");
  // Found by fuzz_frf_csv: an empty file was reported at line 0.
  EXPECT_EQ(error(""), "tdr.csv:1: header: the file is empty");
}

TEST(FrfCsv, ReadsAFolderAsAnError) { EXPECT_THROW(ReadFrfCsv("/tmp"), InputError); }

}  // namespace
}  // namespace wt
