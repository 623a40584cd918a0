// libFuzzer target: what `sweep --points FILE --resume` reads from disk, with the promises of
// study/design.h, study/journal.h, study/study_point.h and study/study_table.h checked.
//
// The input is a --points CSV, then a line "%%", then the journal's points.jsonl (no "%%": all
// of it is the CSV, and the journal is empty). Both go to files in /dev/shm. The CSV is read
// by MakeDesign; when it is refused, the journal is read against a fixed 3-point design. Each
// finished line goes through ParseStudyPointLine, is copied as sweep.json takes it and written,
// and goes through the sweep's resume rule (a point in range, the first line of a point wins);
// then the table is built and written as CSV and HDF5 columns.
//
// Expected outcomes are a design or a wt::InputError, a journal or a wt::InputError, and for
// each line a JSON object or a wt::InputError. A crash, a sanitizer report, another exception, a
// hang, or a broken property (WT_FUZZ_EXPECT aborts) is a bug.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "base/errors.h"
#include "fuzz_support.h"
#include "study/design.h"
#include "study/journal.h"
#include "study/study_point.h"
#include "study/study_table.h"

namespace fs = std::filesystem;

namespace {

const fs::path& Folder() {
  static const fs::path folder = "/dev/shm/wt-fuzz-study-" + std::to_string(::getpid());
  return folder;
}

void WriteFile(const fs::path& path, std::string_view text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

// One line, naming a source and a reason.
void CheckError(const wt::InputError& e) {
  const std::string_view what = e.what();
  WT_FUZZ_EXPECT(!e.source().empty());
  WT_FUZZ_EXPECT(!e.reason().empty());
  WT_FUZZ_EXPECT(std::none_of(what.begin(), what.end(), [](char c) { return c == '\n'; }));
}

void CheckDesign(const wt::StudyDesign& design) {
  WT_FUZZ_EXPECT(design.kind == "table");
  WT_FUZZ_EXPECT(!design.keys.empty() && design.points() >= 1);
  WT_FUZZ_EXPECT(design.key_options.size() == design.keys.size());
  WT_FUZZ_EXPECT(design.values.size() == design.points() * design.keys.size());
  for (const std::string& v : design.values) WT_FUZZ_EXPECT(!v.empty());
}

// Records of a CSV written without quoting (base/format.h CsvSafeField): lines, each with as
// many fields as the header; -1 if not so, or if the text does not end with a newline.
long CsvRecords(const std::string& csv) {
  if (csv.empty() || csv.back() != '\n') return -1;
  long records = 0, header_fields = -1;
  size_t start = 0;
  for (size_t end; (end = csv.find('\n', start)) != std::string::npos; start = end + 1) {
    const long fields = 1 + std::count(csv.begin() + start, csv.begin() + end, ',');
    if (header_fields < 0) header_fields = fields;
    if (fields != header_fields || csv.find('"', start) < end) return -1;
    ++records;
  }
  return records;
}

void CheckTable(const wt::StudyDesign& design, const std::vector<size_t>& points,
                const wt::StudyTable& table) {
  WT_FUZZ_EXPECT(table.keys == design.keys);
  WT_FUZZ_EXPECT(table.rows.size() == points.size());
  for (size_t r = 0; r < table.rows.size(); ++r) {
    const wt::StudyTable::Row& row = table.rows[r];
    WT_FUZZ_EXPECT(row.point == points[r]);
    WT_FUZZ_EXPECT(row.values.size() == design.keys.size());
    WT_FUZZ_EXPECT(row.outputs.size() == table.outputs.size());
    WT_FUZZ_EXPECT(!row.status.empty());
  }
  WT_FUZZ_EXPECT(CsvRecords(wt::StudyTableCsv(table)) == static_cast<long>(points.size()) + 1);
  const std::vector<wt::Hdf5TableColumn> columns = wt::StudyTableColumns(table);
  WT_FUZZ_EXPECT(!columns.empty());
}

wt::StudyDesign FallbackDesign() {
  wt::StudyDesign design;
  design.kind = "table";
  design.keys = {"vehicle.speed_kmh"};
  design.key_options = {"fuzz"};
  design.values = {"40", "60", "80"};
  return design;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const wt::fuzz::InTarget in_target;
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  const size_t split = input.find("\n%%\n");
  const std::string_view csv = input.substr(0, split);
  const std::string_view journal_text =
      split == std::string_view::npos ? std::string_view() : input.substr(split + 4);
  std::error_code ec;
  fs::remove_all(Folder(), ec);
  fs::create_directories(Folder() / "study.progress");
  WriteFile(Folder() / "points.csv", csv);

  wt::StudyDesign design;
  try {
    wt::DesignOptions options;
    options.points_file = (Folder() / "points.csv").string();
    design = wt::MakeDesign(options);
    CheckDesign(design);
  } catch (const wt::InputError& e) {
    CheckError(e);
    design = FallbackDesign();
  }

  const std::string identity = R"({"study":"fuzz"})";
  WriteFile(Folder() / "study.progress" / "study.json", identity + "\n");
  WriteFile(Folder() / "study.progress" / "points.jsonl", journal_text);
  std::vector<std::optional<nlohmann::json>> lines(design.points());
  try {
    wt::StudyJournal journal(Folder() / "study.progress", identity, /*resume=*/true,
                             /*restart=*/false);
    for (size_t i = 0; i < journal.finished().size(); ++i) {
      WT_FUZZ_EXPECT(!journal.finished()[i].empty());
      WT_FUZZ_EXPECT(journal.finished()[i].find('\n') == std::string::npos);
      try {
        nlohmann::json line =
            wt::ParseStudyPointLine(journal.finished()[i], "fuzz:" + std::to_string(i));
        WT_FUZZ_EXPECT(line.is_object() && line.at("point").is_number_unsigned());
        const size_t p = line.at("point").get<size_t>();
        // As sweep.json takes the line (src/cli/sweep.cc StudyJson), then written.
        nlohmann::json row;
        for (const char* member : {"status", "summary", "error", "wall_s"})
          if (line.contains(member)) row[member] = line.at(member);
        if (row.contains("summary") && row.contains("wall_s"))
          row["summary"]["wall_time_s"] = row["wall_s"];
        WT_FUZZ_EXPECT(!row.dump().empty());
        if (p < lines.size() && !lines[p]) lines[p] = std::move(line);
      } catch (const wt::InputError& e) {
        CheckError(e);
      }
    }
  } catch (const wt::InputError& e) {
    CheckError(e);
  }
  std::vector<size_t> points(design.points());
  for (size_t p = 0; p < points.size(); ++p) points[p] = p;
  CheckTable(design, points, wt::BuildStudyTable(design, points, lines));
  fs::remove_all(Folder(), ec);
  return 0;
}
