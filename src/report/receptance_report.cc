// The report of a receptance folder: summary.json (the landmarks), receptance.csv (magnitude and
// phase of each response) and decay_rate.csv when present, with the case's parameters.
#include <cmath>

#include "base/errors.h"
#include "report/folder_data.h"

namespace wt::report {
namespace fs = std::filesystem;

namespace {

// The column `<id>.<part>` of receptance.csv.
const CsvColumn& ReceptanceFrfColumn(const CsvTable& table, const std::string& id,
                                     const std::string& part) {
  const CsvColumn* column = table.Find(id + "." + part);
  if (!column)
    throw InputError(table.file.string(), id + "." + part,
                     "no such column (summary.json lists the response " + id + ")");
  return *column;
}

}  // namespace

Json ReceptanceData(const fs::path& folder, const ReportOptions& options) {
  const Json summary = ReadJsonFile(folder / "summary.json");
  Json data = Json::object();
  data["format"] = 1;
  data["header"] = Header(folder, FolderKind::kReceptance, folder / "summary.json", options);
  data["summary"] = summary;
  if (fs::exists(folder / "case.resolved.toml"))
    data["parameters"] = CaseParameters(folder / "case.resolved.toml");

  const CsvTable frf = ReadCsvTable(folder / "receptance.csv");
  if (frf.columns.empty() || frf.columns[0].name != "frequency")
    throw InputError((folder / "receptance.csv").string(), "header",
                     "the first column must be frequency [Hz]");
  Json responses = Json::array();
  for (const Json& id : JsonItems(JsonMember(summary, "responses"))) {
    const std::string name = JsonStringOr(id, "");
    const CsvColumn& magnitude = ReceptanceFrfColumn(frf, name, "magnitude");
    Json response = Json::object();
    response["id"] = name;
    response["unit"] = magnitude.unit;
    response["magnitude"] = NumberArray(magnitude.values, kValueDigits);
    response["phase_deg"] =
        NumberArray(ReceptanceFrfColumn(frf, name, "phase").values, kValueDigits);
    responses.push_back(std::move(response));
  }
  data["frequency_hz"] = NumberArray(frf.columns[0].values, kValueDigits);
  data["responses"] = std::move(responses);

  if (fs::exists(folder / "decay_rate.csv")) {
    const CsvTable tdr = ReadCsvTable(folder / "decay_rate.csv");
    const CsvColumn* rate = tdr.Find("decay_rate");
    if (!rate || tdr.columns[0].name != "band_centre")
      throw InputError((folder / "decay_rate.csv").string(), "header",
                       "expected band_centre [Hz],band_lower [Hz],band_upper [Hz],decay_rate "
                       "[dB/m]");
    data["decay_rate"] = {{"band_centre_hz", NumberArray(tdr.columns[0].values, kValueDigits)},
                          {"decay_db_per_m", NumberArray(rate->values, kValueDigits)}};
  }
  return data;
}

}  // namespace wt::report
