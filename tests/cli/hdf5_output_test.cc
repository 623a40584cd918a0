// output.format end to end: the twin-short case written as "csv" (the default), "csv+hdf5" and
// "hdf5"; channels.h5 read back by h5py (Debian's) against the CSVs of the same run, the files
// of each folder, the report of an hdf5-only folder, the size estimate and a bad value.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "cli/cli_test_support.h"
#include "cli/h5py_support.h"
#include "io/channels_hdf5.h"
#include "report/csv_table.h"
#include "report/report.h"

namespace wt::cli_test {
namespace {

const fs::path kHdf5TwinCase = kSourceDir / "data/cases/twin-short.toml";

// The CSVs hold 9 significant digits: a CSV value is within half a unit of the 9th digit of the
// full-precision value, |csv - h5| <= 5e-9 |h5|.
constexpr double kCsvRelativeTolerance = 5e-9;

const std::set<std::string> kChannelCsvs = {"rail.csv", "track.csv", "vehicle.csv", "contact.csv",
                                            "load_distribution.csv"};
const std::set<std::string> kAlwaysWritten = {".wheeltrack-run.json", "summary.json",
                                              "case.resolved.toml", "wheel_profile.csv"};

std::set<std::string> Entries(const fs::path& folder) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder))
    names.insert(entry.path().filename().string());
  return names;
}

std::set<std::string> Union(std::set<std::string> a, const std::set<std::string>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

// The three folders, simulated once for the suite.
class OutputFormatRun : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    scratch_ = std::make_unique<ScratchDir>("output-format");
    for (const auto& [folder, extra] :
         std::vector<std::pair<std::string, std::vector<std::string>>>{
             {"default", {}},
             {"csv", {"--set", "output.format=csv"}},
             {"both", {"--set", "output.format=csv+hdf5"}},
             {"hdf5", {"--set", "output.format=hdf5"}}}) {
      std::vector<std::string> args = {"simulate", kHdf5TwinCase.string()};
      args.insert(args.end(), extra.begin(), extra.end());
      args.insert(args.end(), {"--out", folder});
      const RunResult result = RunWheeltrack(args, scratch_->path());
      ASSERT_EQ(result.exit_code, 0) << folder << ": " << result.err;
      results_line_[folder] = result.out.substr(result.out.find("results: "));
    }
  }
  static void TearDownTestSuite() { scratch_.reset(); }
  static fs::path Folder(const std::string& name) { return scratch_->path() / name; }
  static std::unique_ptr<ScratchDir> scratch_;
  static std::map<std::string, std::string> results_line_;  // "results: DIR/ (files)"
};
std::unique_ptr<ScratchDir> OutputFormatRun::scratch_;
std::map<std::string, std::string> OutputFormatRun::results_line_;

TEST_F(OutputFormatRun, EachFormatWritesItsFiles) {
  EXPECT_EQ(Entries(Folder("default")), Union(kAlwaysWritten, kChannelCsvs));
  EXPECT_EQ(Entries(Folder("csv")), Entries(Folder("default")));
  EXPECT_EQ(Entries(Folder("both")), Union(Entries(Folder("default")), {"channels.h5"}));
  EXPECT_EQ(Entries(Folder("hdf5")), Union(kAlwaysWritten, {"channels.h5"}));
  // The last line of simulate names the files written.
  EXPECT_EQ(results_line_["default"].find("channels.h5"), std::string::npos);
  EXPECT_NE(results_line_["both"].find("rail.csv"), std::string::npos);
  EXPECT_NE(results_line_["both"].find("channels.h5"), std::string::npos);
  EXPECT_EQ(results_line_["hdf5"].find("rail.csv"), std::string::npos);
  EXPECT_NE(results_line_["hdf5"].find("channels.h5"), std::string::npos);
  // The marker lists channels.h5 (so that --overwrite may replace the folder).
  EXPECT_NE(ReadFile(Folder("hdf5") / ".wheeltrack-run.json").find("\"channels.h5\""),
            std::string::npos);
}

TEST_F(OutputFormatRun, CsvFilesAreTheSameWhateverTheFormat) {
  for (const std::string& name : Union(kChannelCsvs, {"wheel_profile.csv"})) {
    EXPECT_EQ(ReadFile(Folder("csv") / name), ReadFile(Folder("default") / name)) << name;
    EXPECT_EQ(ReadFile(Folder("both") / name), ReadFile(Folder("default") / name)) << name;
  }
  EXPECT_EQ(ReadFile(Folder("hdf5") / "wheel_profile.csv"),
            ReadFile(Folder("default") / "wheel_profile.csv"));
}

// Every channel of every CSV is in channels.h5 (read by h5py) under its group and label, with
// the header's unit, equal to the CSV's value to its 9 digits, and no dataset more.
TEST_F(OutputFormatRun, H5pyReadsEveryCsvChannel) {
  const h5py_test::File h5 =
      h5py_test::ReadWithH5py(Folder("both") / kChannelsHdf5File, scratch_->path());
  EXPECT_EQ(h5.attrs["wheeltrack_version"], WHEELTRACK_VERSION);
  EXPECT_EQ(h5.attrs["case_name"], "twin-short");
  EXPECT_EQ(h5.attrs["format_version"], 1);
  std::set<std::string> groups;
  for (const h5py_test::Group& g : h5.groups) groups.insert(g.name + ".csv");
  EXPECT_EQ(groups, kChannelCsvs);
  size_t beyond_nine_digits = 0;
  for (const std::string& name : kChannelCsvs) {
    const report::CsvTable csv = report::ReadCsvTable(Folder("both") / name);
    const h5py_test::Group* group = h5.Find(fs::path(name).stem().string());
    ASSERT_NE(group, nullptr) << name;
    EXPECT_EQ(group->datasets.size(), csv.columns.size()) << name;
    for (const report::CsvColumn& column : csv.columns) {
      const h5py_test::Dataset* d = group->Find(column.name);
      ASSERT_NE(d, nullptr) << name << ": " << column.name;
      EXPECT_EQ(d->dtype, "float64");
      EXPECT_EQ(d->unit, column.unit) << name << ": " << column.name;
      EXPECT_EQ(d->compression, csv.rows >= kChannelsHdf5CompressedRows ? "gzip" : "") << name;
      ASSERT_EQ(d->values.size(), csv.rows) << name << ": " << column.name;
      for (size_t i = 0; i < csv.rows; ++i) {
        const double full = d->values[i], text = column.values[i];
        ASSERT_LE(std::abs(text - full), kCsvRelativeTolerance * std::abs(full))
            << name << ": " << column.name << " row " << i;
        beyond_nine_digits += text != full;
      }
    }
  }
  EXPECT_GT(beyond_nine_digits, 0u) << "channels.h5 should keep more than the CSV's 9 digits";
}

// hdf5 alone holds the same channels as csv+hdf5, bit for bit (read by the project's reader).
TEST_F(OutputFormatRun, Hdf5AloneHoldsTheSameChannels) {
  const ChannelsHdf5Content both = ReadChannelsHdf5(Folder("both") / kChannelsHdf5File);
  const ChannelsHdf5Content alone = ReadChannelsHdf5(Folder("hdf5") / kChannelsHdf5File);
  ASSERT_EQ(alone.groups.size(), both.groups.size());
  for (size_t g = 0; g < both.groups.size(); ++g) {
    EXPECT_EQ(alone.groups[g].name, both.groups[g].name);
    EXPECT_EQ(alone.groups[g].time, both.groups[g].time);
    ASSERT_EQ(alone.groups[g].channels.size(), both.groups[g].channels.size());
    for (size_t k = 0; k < both.groups[g].channels.size(); ++k) {
      EXPECT_EQ(alone.groups[g].channels[k].name, both.groups[g].channels[k].name);
      EXPECT_EQ(alone.groups[g].channels[k].values, both.groups[g].channels[k].values);
    }
  }
  // In the CSV's column order.
  const report::CsvTable rail = report::ReadCsvTable(Folder("both") / "rail.csv");
  const ChannelsHdf5Group* group = both.Find("rail");
  ASSERT_NE(group, nullptr);
  ASSERT_EQ(group->channels.size() + 1, rail.columns.size());
  for (size_t k = 0; k < group->channels.size(); ++k)
    EXPECT_EQ(group->channels[k].name, rail.columns[k + 1].name);
}

// The report of an hdf5-only folder reads channels.h5: the same channels, units and rows as
// the CSV folder's, labelled by their group.
TEST_F(OutputFormatRun, ReportOfAnHdf5FolderReadsChannelsH5) {
  // Displayed values have 6 digits: from the full value or its 9-digit CSV text they may round
  // to neighbours, one unit in the 6th digit apart.
  constexpr double kDisplayedRelative = 1e-5;
  const RunResult cli = RunWheeltrack({"report", "hdf5"}, scratch_->path());
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_TRUE(fs::exists(Folder("hdf5") / "report.html"));
  const Json hdf5 = Json::Parse(report::BuildReportData(Folder("hdf5")).dump());
  const Json csv = Json::Parse(report::BuildReportData(Folder("default")).dump());
  ASSERT_EQ(hdf5["files"].object.size(), 4u);
  ASSERT_EQ(hdf5["files"].object.size(), csv["files"].object.size());
  for (const auto& [stem, group] : csv["files"].object) {
    ASSERT_TRUE(hdf5["files"].Has(stem)) << stem;
    const Json& from_h5 = hdf5["files"][stem];
    EXPECT_EQ(from_h5["file"].string, "channels.h5 /" + stem);
    EXPECT_EQ(from_h5["rows"].number, group["rows"].number) << stem;
    ASSERT_EQ(from_h5["channels"].array.size(), group["channels"].array.size()) << stem;
    for (size_t k = 0; k < group["channels"].array.size(); ++k) {
      const Json &a = from_h5["channels"].array[k], &b = group["channels"].array[k];
      EXPECT_EQ(a["name"].string, b["name"].string);
      EXPECT_EQ(a["unit"].string, b["unit"].string);
      EXPECT_NEAR(a["max"].number, b["max"].number,
                  kCsvRelativeTolerance * std::abs(b["max"].number));
      ASSERT_EQ(a["values"].array.size(), b["values"].array.size());
      for (size_t i = 0; i < a["values"].array.size(); ++i)
        EXPECT_NEAR(a["values"].array[i].number, b["values"].array[i].number,
                    kDisplayedRelative * std::abs(b["values"].array[i].number))
            << stem << " " << a["name"].string << " " << i;
    }
  }
  EXPECT_EQ(hdf5["load_distribution"]["file"].string, "channels.h5 /load_distribution");
  EXPECT_EQ(hdf5["load_distribution"]["snapshots"].array.size(),
            csv["load_distribution"]["snapshots"].array.size());
  EXPECT_EQ(hdf5["windows"].array.size(), csv["windows"].array.size());
}

// "about X GB of ..." in a refusal.
double EstimatedGigabytes(const std::string& error) {
  const size_t at = error.find("would write about ");
  EXPECT_NE(at, std::string::npos) << error;
  return at == std::string::npos ? NAN : std::stod(error.substr(at + 18));
}

TEST(OutputFormatEstimate, Hdf5CountsEightBytesANumber) {
  ScratchDir scratch("output-format-estimate");
  std::map<std::string, RunResult> results;
  for (const std::string format : {"csv", "hdf5", "csv+hdf5"}) {
    results[format] =
        RunWheeltrack({"simulate", kHdf5TwinCase.string(), "--set", "output.format=" + format,
                       "--max-output-gb", "1e-6", "--out", "run"},
                      scratch.path());
    EXPECT_EQ(results[format].exit_code, 2) << results[format].err;
    EXPECT_EQ(LineCount(results[format].err), 1) << results[format].err;
  }
  EXPECT_NE(results["csv"].err.find("GB of CSV ("), std::string::npos) << results["csv"].err;
  EXPECT_NE(results["hdf5"].err.find("GB of HDF5 (before compression)"), std::string::npos)
      << results["hdf5"].err;
  EXPECT_NE(results["csv+hdf5"].err.find("GB of CSV and HDF5"), std::string::npos)
      << results["csv+hdf5"].err;
  // 15 and 8 bytes a number, printed to 3 significant digits.
  constexpr double kPrintedRelative = 5e-3;
  const double csv = EstimatedGigabytes(results["csv"].err);
  EXPECT_NEAR(EstimatedGigabytes(results["hdf5"].err), csv * 8 / 15, kPrintedRelative * csv);
  EXPECT_NEAR(EstimatedGigabytes(results["csv+hdf5"].err), csv * 23 / 15, kPrintedRelative * csv);
}

TEST(OutputFormatEstimate, BadValueIsAOneLineErrorNamingTheKey) {
  ScratchDir scratch("output-format-bad");
  const std::set<std::string> before = scratch.Entries();
  const RunResult result = RunWheeltrack(
      {"simulate", kHdf5TwinCase.string(), "--set", "output.format=mat", "--out", "run"},
      scratch.path());
  ExpectCleanInputError(result, {"output.format", "mat"}, scratch, before);
}

}  // namespace
}  // namespace wt::cli_test
