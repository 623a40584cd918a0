#include "study/design.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

#include "base/errors.h"
#include "base/format.h"
#include "base/schema.h"
#include "io/csv_text.h"
#include "model/case_io.h"
#include "study/sampling.h"
#include "study/sensitivity.h"

namespace wt {
namespace {

std::vector<std::string> Split(std::string_view text, char separator) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    const size_t at = text.find(separator, start);
    parts.emplace_back(TrimBlanks(text.substr(start, at - start)));
    if (at == std::string_view::npos) return parts;
    start = at + 1;
  }
}

// KEY=REST: the key (checked) and REST; `form` names the expected shape in the message.
std::string KeyOf(const std::string& text, const std::string& option, const std::string& form,
                  std::string* rest) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(option, text, "expected " + form);
  std::string key(TrimBlanks(std::string_view(text).substr(0, eq)));
  RequireCaseKey(key, option);
  *rest = text.substr(eq + 1);
  return key;
}

// One axis of a grid: KEY=FROM:TO:STEP, or KEY=a,b,c (numbers or words, e.g. a solver name).
std::vector<std::string> GridAxis(const std::string& text, const std::string& option,
                                  std::string* key) {
  std::string rest;
  *key = KeyOf(text, option, "KEY=a,b,c or KEY=FROM:TO:STEP", &rest);
  std::vector<std::string> values;
  if (rest.find(':') != std::string::npos && rest.find(',') == std::string::npos) {
    std::string range_key;
    for (double v : ParseRangeValues(*key + "=" + rest, option, &range_key))
      values.push_back(FormatShortest(v));
    return values;
  }
  for (std::string& v : Split(rest, ',')) {
    if (v.empty()) throw InputError(option, text, "an empty value in the list");
    double number = 0.0;
    values.push_back(ParseFiniteNumber(v, &number) ? FormatShortest(number) : v);
  }
  return values;
}

// The full factorial of the axes, the first axis outermost (the last varies fastest).
StudyDesign GridDesign(const DesignOptions& options) {
  StudyDesign design;
  design.kind = "grid";
  std::vector<std::vector<std::string>> axes;
  auto add = [&](const std::string& text, const std::string& option) {
    std::string key;
    axes.push_back(GridAxis(text, option, &key));
    for (const std::string& k : design.keys)
      if (k == key) throw InputError(option, text, "the key '" + key + "' is varied twice");
    design.keys.push_back(key);
    design.key_options.push_back(option);
    design.source += (design.source.empty() ? "" : " ") + option + " " + text;
  };
  if (!options.range.empty()) add(options.range, "--range");
  for (const std::string& g : options.grid) add(g, "--grid");
  double total = 1;
  for (const auto& axis : axes) total *= static_cast<double>(axis.size());
  if (total > static_cast<double>(kMaxStudyPoints))
    throw InputError("--grid", design.source,
                     "the grid has " + FormatShortest(total) + " points, more than " +
                         std::to_string(kMaxStudyPoints));
  const size_t points = static_cast<size_t>(total);
  design.values.resize(points * axes.size());
  for (size_t p = 0; p < points; ++p) {
    size_t rest = p;
    for (size_t a = axes.size(); a-- > 0;) {
      design.values[p * axes.size() + a] = axes[a][rest % axes[a].size()];
      rest /= axes[a].size();
    }
  }
  return design;
}

VariedKey ParseVaried(const std::string& text) {
  std::string rest;
  VariedKey v;
  v.key = KeyOf(text, "--vary", "KEY=LO:HI or KEY=LO:HI:log", &rest);
  const std::vector<std::string> parts = Split(rest, ':');
  if (parts.size() < 2 || parts.size() > 3 || (parts.size() == 3 && parts[2] != "log"))
    throw InputError("--vary", text, "expected KEY=LO:HI or KEY=LO:HI:log");
  if (!ParseFiniteNumber(parts[0], &v.lo) || !ParseFiniteNumber(parts[1], &v.hi))
    throw InputError("--vary", text, "LO and HI must be numbers");
  v.log = parts.size() == 3;
  if (!(v.lo < v.hi)) throw InputError("--vary", text, "LO must be below HI");
  if (v.log && v.lo <= 0) throw InputError("--vary", text, "a log range needs LO > 0");
  return v;
}

// x in (0, 1) mapped into the key's bounds.
double Scale(const VariedKey& v, double x) {
  if (v.log) return std::exp(std::log(v.lo) + x * (std::log(v.hi) - std::log(v.lo)));
  return v.lo + x * (v.hi - v.lo);
}

StudyDesign SampledDesign(const DesignOptions& options) {
  StudyDesign design;
  design.kind = options.sample;
  design.seed = options.seed;
  if (options.sample != "lhs" && options.sample != "sobol" && options.sample != "saltelli")
    throw InputError("--sample", options.sample, "expected lhs, sobol or saltelli");
  if (options.vary.empty())
    throw InputError("--sample", options.sample, "give the keys and bounds with --vary");
  if (options.samples < 1)
    throw InputError("--samples", std::to_string(options.samples), "must be at least 1");
  for (const std::string& text : options.vary) {
    design.varied.push_back(ParseVaried(text));
    for (size_t k = 0; k < design.keys.size(); ++k)
      if (design.keys[k] == design.varied.back().key)
        throw InputError("--vary", text, "the key is varied twice");
    design.keys.push_back(design.varied.back().key);
    design.key_options.push_back("--vary");
  }
  const int d = static_cast<int>(design.keys.size());
  const double points =
      static_cast<double>(options.samples) * (options.sample == "saltelli" ? d + 2 : 1);
  if (points > static_cast<double>(kMaxStudyPoints))
    throw InputError("--samples", std::to_string(options.samples),
                     "gives " + FormatShortest(points) + " points, more than " +
                         std::to_string(kMaxStudyPoints));
  std::vector<double> unit;
  try {
    if (options.sample == "lhs") unit = LatinHypercube(options.samples, d, options.seed);
    if (options.sample == "sobol") unit = ScrambledSobol(options.samples, d, options.seed);
    if (options.sample == "saltelli") unit = SaltelliPoints(options.samples, d, options.seed);
  } catch (const std::invalid_argument& e) {
    throw InputError("--sample", options.sample, e.what());
  }
  if (options.sample == "saltelli") design.saltelli_rows = options.samples;
  design.values.reserve(unit.size());
  for (size_t i = 0; i < unit.size(); ++i)
    design.values.push_back(FormatShortest(Scale(design.varied[i % d], unit[i])));
  design.source = "--sample " + options.sample + " --samples " + std::to_string(options.samples) +
                  " --seed " + std::to_string(options.seed);
  for (const std::string& v : options.vary) design.source += " --vary " + v;
  return design;
}

// --points FILE: a header naming the keys, then one row of values per point ('#' lines and
// blank lines skipped).
StudyDesign TableDesign(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file, "--points", "cannot open the file");
  StudyDesign design;
  design.kind = "table";
  design.source = "--points " + file;
  std::string line;
  int line_number = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line_number == 1 && line.rfind(kUtf8Bom, 0) == 0) line.erase(0, kUtf8Bom.size());
    if (TrimBlanks(line).empty() || TrimBlanks(line).front() == '#') continue;
    std::vector<std::string> fields = Split(line, ',');
    const std::string where = file + ":" + std::to_string(line_number);
    if (design.keys.empty()) {
      for (const std::string& key : fields) {
        if (key.empty()) throw InputError(where, "header", "an empty column name");
        RequireCaseKey(key, where);
        for (const std::string& k : design.keys)
          if (k == key) throw InputError(where, key, "the column appears twice");
        design.keys.push_back(key);
        design.key_options.push_back(file);
      }
      continue;
    }
    if (fields.size() != design.keys.size())
      throw InputError(where, "row",
                       std::to_string(fields.size()) + " values for " +
                           std::to_string(design.keys.size()) + " columns");
    for (size_t k = 0; k < fields.size(); ++k) {
      if (fields[k].empty()) throw InputError(where, design.keys[k], "an empty value");
      double number = 0.0;
      design.values.push_back(ParseFiniteNumber(fields[k], &number) ? FormatShortest(number)
                                                                    : fields[k]);
    }
    if (design.points() > kMaxStudyPoints)
      throw InputError(where, "row", "more than " + std::to_string(kMaxStudyPoints) + " points");
  }
  if (design.keys.empty()) throw InputError(file, "--points", "no header line of case keys");
  if (design.values.empty()) throw InputError(file, "--points", "no point after the header");
  return design;
}

}  // namespace

std::vector<double> ParseRangeValues(const std::string& text, const std::string& option,
                                     std::string* key) {
  const size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(option, text, "expected KEY=FROM:TO:STEP");
  *key = text.substr(0, eq);
  const std::vector<std::string> parts = Split(std::string_view(text).substr(eq + 1), ':');
  if (parts.size() != 3) throw InputError(option, text, "expected KEY=FROM:TO:STEP");
  double number[3];
  for (int i = 0; i < 3; ++i)
    if (!ParseFiniteNumber(parts[i], &number[i]))
      throw InputError(option, text, "'" + parts[i] + "' is not a number");
  const double from = number[0], to = number[1], step = number[2];
  if (step == 0 || (to - from) / step < 0)
    throw InputError(option, text, "STEP must be non-zero and go from FROM towards TO");
  const double count = std::floor((to - from) / step + 1e-9) + 1;
  if (count > 100000) throw InputError(option, text, "more than 100000 values");
  std::vector<double> values;
  for (int i = 0; i < static_cast<int>(count); ++i) {
    // Rounded to 12 significant digits: 0.1 + 2 * 0.1 is 0.3, not 0.30000000000000004.
    values.push_back(RoundToSignificant(from + i * step, 12));
  }
  return values;
}

bool ParseFiniteNumber(std::string_view text, double* value) {
  text = TrimBlanks(text);
  auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(*value);
}

void RequireCaseKey(const std::string& key, const std::string& option) {
  const std::string base = key.substr(0, key.find('['));
  const Schema<Case>& schema = CaseSchema();
  if (schema.Find(base) || schema.IsTableArray(base)) return;
  std::vector<std::string> keys;
  for (const auto& field : schema.fields()) keys.push_back(field.key);
  const std::string hint = ClosestKey(base, keys);
  throw InputError(option, key,
                   "unknown key" + (hint.empty() ? "" : " (did you mean '" + hint + "'?)"));
}

StudyDesign MakeDesign(const DesignOptions& options) {
  const int kinds = (!options.range.empty() || !options.grid.empty()) + !options.sample.empty() +
                    !options.points_file.empty();
  if (kinds == 0)
    throw InputError("sweep", "design", "give --range, --grid, --sample (with --vary) or --points");
  if (kinds > 1)
    throw InputError("sweep", "design",
                     "--range/--grid, --sample and --points are alternatives; give one");
  if (!options.vary.empty() && options.sample.empty())
    throw InputError("--vary", options.vary[0], "needs --sample lhs, sobol or saltelli");
  if (!options.sample.empty()) return SampledDesign(options);
  if (!options.points_file.empty()) return TableDesign(options.points_file);
  return GridDesign(options);
}

}  // namespace wt
