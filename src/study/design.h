// The points of a study: which case keys it varies and the value of each at each point, from a
// one-key range, a full grid, a Latin hypercube, a scrambled Sobol sequence, a Saltelli design
// for Sobol indices, or a table of points in a CSV file. Every process of a study builds the
// same design from the same options, so only point indices travel between them.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace wt {

// A varied key of a sampled design: values between lo and hi, uniform or uniform in log.
struct VariedKey {
  std::string key;
  double lo = 0.0, hi = 0.0;
  bool log = false;
};

struct DesignOptions {
  std::string range;              // --range KEY=FROM:TO:STEP (one grid axis)
  std::vector<std::string> grid;  // --grid KEY=a,b,c | KEY=FROM:TO:STEP (repeatable)
  std::string sample;             // --sample lhs | sobol | saltelli ("" = none)
  int samples = 0;                // --samples: points (lhs, sobol) or base rows (saltelli)
  std::vector<std::string> vary;  // --vary KEY=LO:HI[:log] (repeatable; with --sample)
  uint64_t seed = 1;              // --seed of lhs, sobol and saltelli
  std::string points_file;        // --points FILE.csv: a header of keys, one row per point
};

struct StudyDesign {
  // "grid", "lhs", "sobol", "saltelli" or "table".
  std::string kind;
  std::vector<std::string> keys;
  // Per key, the option that varies it, for messages: "--range", "--grid", "--vary", or
  // "FILE" of --points.
  std::vector<std::string> key_options;
  // Row-major, points x keys: the text each point gives its keys, as --set would (numbers as
  // the shortest text that reads back to the same double).
  std::vector<std::string> values;
  std::vector<VariedKey> varied;  // lhs, sobol, saltelli: the bounds
  int saltelli_rows = 0;          // saltelli: base rows (points = rows * (keys + 2))
  uint64_t seed = 0;
  std::string source;  // what made it, for the folder's study.json: the options as text

  size_t points() const { return keys.empty() ? 0 : values.size() / keys.size(); }
  const std::string& Value(size_t point, size_t key) const {
    return values[point * keys.size() + key];
  }
};

// Throws InputError naming the option (or the file and line of --points) and why: no design,
// a grid with a sampler, an unknown key (with a "did you mean"), bad bounds, too many points.
StudyDesign MakeDesign(const DesignOptions& options);

// The values of FROM:TO:STEP (inclusive of TO within round-off, rounded to 12 significant
// digits). Throws InputError naming `option`.
std::vector<double> ParseRangeValues(const std::string& text, const std::string& option,
                                     std::string* key);

// `text` (blanks around it allowed) as a finite double, or false: the rule by which a design
// value is a number (in the table, its HDF5 columns and the sensitivity's inputs).
bool ParseFiniteNumber(std::string_view text, double* value);

// Throws InputError (naming `option`) unless `key` names a case key or an entry of a case
// table array ("track.sleeper_override[3].gap").
void RequireCaseKey(const std::string& key, const std::string& option);

// The most points a study may have.
inline constexpr size_t kMaxStudyPoints = 10'000'000;

}  // namespace wt
