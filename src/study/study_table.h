// The result table of a study: one row per point in input order (whatever the order in which
// the points finished), the design's values, the status, every scalar output of the points'
// summaries (study_point.h, ScalarOutputs) and the error. Built from the points' journal lines
// alone, so a serial run, a run on N ranks, a resumed run and merged shards give the same
// table, bit for bit.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "io/channels_hdf5.h"
#include "study/design.h"

namespace wt {

struct StudyTable {
  std::vector<std::string> keys;     // the design's keys
  std::vector<std::string> outputs;  // the union of the rows' scalar outputs (see below)
  struct Row {
    size_t point = 0;
    std::vector<std::string> values;  // per key, as applied
    std::string status;               // "ok", "failed" or "not run"
    std::vector<double> outputs;      // per output; NaN where the row has none
    std::string error;
  };
  std::vector<Row> rows;

  // The column of `output` (NaN for rows without it), or empty if no row has it.
  std::vector<double> Column(const std::string& output) const;
};

// `lines[p]` is point p's journal line (nullopt: not run; `points` are the rows, in order).
// Outputs are ordered as in the first row that has them, new names of later rows after.
StudyTable BuildStudyTable(const StudyDesign& design, const std::vector<size_t>& points,
                           const std::vector<std::optional<nlohmann::json>>& lines);

// sweep.csv: point, the keys, status, the outputs (shortest round-trip text), error.
std::string StudyTableCsv(const StudyTable& table);

// The same columns for sweep.h5 (io/channels_hdf5.h, WriteTableHdf5): point, a key as numbers
// when every value of it is one (else as text), status and error as text, the outputs as
// float64 (NaN where the CSV is empty).
std::vector<Hdf5TableColumn> StudyTableColumns(const StudyTable& table);

}  // namespace wt
