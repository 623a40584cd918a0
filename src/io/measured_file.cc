#include "io/measured_file.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <variant>

#include "base/errors.h"
#include "base/format.h"
#include "io/input_file.h"
#include "io/trace_hdf5.h"
#include "io/trace_mat.h"

namespace wt {
namespace {

// The units of io/trace_csv.h.
constexpr std::string_view kTraceUnits[] = {"s", "m", "m/s", "m/s^2", "g", "N", "N/m", "rad", "-"};
constexpr const char* kTraceUnitList = "s, m, m/s, m/s^2, g, N, N/m, rad, -";
// A rate or start time in both the spec and the file agrees within this relative difference
// (a float32 attribute of 25600 Hz is exact; of 0.1 s, not).
constexpr double kAttributeAgreement = 1e-6;

// A .mat or an HDF5 file, opened after the checks of io/input_file.h.
class VectorFile {
 public:
  VectorFile(const std::string& path, MeasuredFormat format, std::uintmax_t max_bytes) {
    const bool mat = format == MeasuredFormat::kMat;
    RequireRegularFile(path, mat ? "MATLAB .mat file" : "HDF5 file", mat ? "MAT" : "HDF5");
    std::error_code ec;
    if (const std::uintmax_t size = std::filesystem::file_size(path, ec); !ec && size > max_bytes)
      throw InputError(path, "",
                       "the file has " + std::to_string(size) + " bytes, more than the limit of " +
                           std::to_string(max_bytes));
    if (mat)
      file_.emplace<std::unique_ptr<MatFile>>(std::make_unique<MatFile>(path));
    else
      file_.emplace<std::unique_ptr<Hdf5File>>(std::make_unique<Hdf5File>(path));
  }
  MeasuredVector Read(const std::string& path, VectorKind kind, size_t max_samples) const {
    return std::visit([&](const auto& file) { return file->Read(path, kind, max_samples); }, file_);
  }

 private:
  std::variant<std::unique_ptr<MatFile>, std::unique_ptr<Hdf5File>> file_;
};

void RequireFinite(const std::vector<double>& values, const std::string& file,
                   const std::string& name) {
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i]))
      throw InputError(file, name,
                       "element " + std::to_string(i + 1) + " is " + FormatShortest(values[i]) +
                           ", not a finite number");
}

void RequireIncreasing(const std::vector<double>& values, const std::string& file,
                       const std::string& name, const char* what) {
  for (size_t i = 1; i < values.size(); ++i)
    if (!(values[i] > values[i - 1]))
      throw InputError(file, name,
                       std::string(what) + " must increase strictly: element " +
                           std::to_string(i + 1) + " (" + FormatShortest(values[i]) + ") after " +
                           FormatShortest(values[i - 1]));
}

// The unit of a vector: the request's, the file's, or both when they agree.
std::string UnitOf(const std::string& requested, const MeasuredVector& v, const std::string& file,
                   const std::string& name) {
  if (!requested.empty() && !v.unit.empty() && requested != v.unit)
    throw InputError(file, name,
                     "the spec's unit '" + requested + "' disagrees with the file's unit '" +
                         PrintableText(v.unit) + "'");
  return requested.empty() ? v.unit : requested;
}

// One of the spec's and the file's rate or start time: both when they agree.
std::optional<double> Agreed(std::optional<double> spec, std::optional<double> file_value,
                             const char* key, const std::string& file, const std::string& name) {
  if (spec && file_value &&
      !(std::abs(*spec - *file_value) <= kAttributeAgreement * std::abs(*spec)))
    throw InputError(file, name,
                     std::string("the spec's ") + key + " " + FormatShortest(*spec) +
                         " disagrees with the file's attribute " + key + " " +
                         FormatShortest(*file_value));
  return spec ? spec : file_value;
}

std::vector<double> TimeOf(const MeasuredTraceRequest& r, const VectorFile& file,
                           const std::vector<MeasuredVector>& channels,
                           const std::vector<std::string>& names) {
  const size_t n = channels[0].real.size();
  if (!r.time.empty()) {
    MeasuredVector time = file.Read(r.time, VectorKind::kReal, r.max_samples);
    if (!time.unit.empty() && time.unit != "s")
      throw InputError(r.file, r.time,
                       "the time's unit must be s, not '" + PrintableText(time.unit) + "'");
    RequireFinite(time.real, r.file, r.time);
    RequireIncreasing(time.real, r.file, r.time, "the time");
    if (time.real.size() != n)
      throw InputError(r.file, names[0],
                       std::to_string(n) + " samples, but the time '" + r.time + "' has " +
                           std::to_string(time.real.size()));
    return std::move(time.real);
  }
  std::optional<double> rate = r.rate_hz, start = r.start_s;
  for (size_t c = 0; c < channels.size(); ++c) {
    rate = Agreed(rate, channels[c].rate_hz, "rate_hz", r.file, names[c]);
    start = Agreed(start, channels[c].start_s, "start_s", r.file, names[c]);
  }
  if (!rate)
    throw InputError(r.file, names[0],
                     "no time: give the spec's time (a time vector) or rate_hz, or write a "
                     "rate_hz attribute on the dataset");
  if (!(std::isfinite(*rate) && *rate > 0))
    throw InputError(r.file, names[0], "rate_hz must be a finite number > 0");
  if (!std::isfinite(start.value_or(0)))
    throw InputError(r.file, names[0], "start_s must be a finite number");
  std::vector<double> time(n);
  for (size_t i = 0; i < n; ++i) time[i] = start.value_or(0) + static_cast<double>(i) / *rate;
  RequireIncreasing(time, r.file, names[0], "the time from rate_hz and start_s");
  return time;
}

}  // namespace

MeasuredFormat ResolveMeasuredFormat(MeasuredFormat format, const std::string& file) {
  if (format != MeasuredFormat::kAuto) return format;
  std::string extension = std::filesystem::path(file).extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (extension == ".csv") return MeasuredFormat::kCsv;
  if (extension == ".mat") return MeasuredFormat::kMat;
  if (extension == ".h5" || extension == ".hdf5") return MeasuredFormat::kHdf5;
  // Any other name (run12.txt, meas.dat, no extension) is a CSV: such specs keep loading.
  return MeasuredFormat::kCsv;
}

Trace ReadMeasuredTrace(const MeasuredTraceRequest& r) {
  const MeasuredFormat format = ResolveMeasuredFormat(r.format, r.file);
  if (format == MeasuredFormat::kCsv) return ReadTraceCsv(r.file);
  if (r.channels.empty()) throw InputError(r.file, "", "no channel to read");
  const VectorFile file(r.file, format, r.max_file_bytes);
  Trace trace;
  trace.file = r.file;
  std::vector<MeasuredVector> vectors;
  std::vector<std::string> names;  // variable or dataset per vector
  for (const MeasuredChannelRequest& c : r.channels) {
    const std::string& variable = c.variable.empty() ? c.name : c.variable;
    if (const TraceChannel* seen = trace.Find(c.name)) {  // one column mapped to two outputs
      const std::string& first = names[static_cast<size_t>(seen - trace.channels.data())];
      if (first != variable)
        throw InputError(r.file, variable,
                         "the channel '" + c.name + "' is already read from '" + first + "'");
      continue;
    }
    vectors.push_back(file.Read(variable, VectorKind::kReal, r.max_samples));
    names.push_back(variable);
    const std::string unit = UnitOf(c.unit, vectors.back(), r.file, variable);
    if (unit.empty())
      throw InputError(r.file, variable,
                       std::string("no unit: give the channel's unit in the spec (one of ") +
                           kTraceUnitList + ")");
    if (std::find(std::begin(kTraceUnits), std::end(kTraceUnits), unit) == std::end(kTraceUnits))
      throw InputError(r.file, variable,
                       "unknown unit '" + PrintableText(unit) + "'; allowed: " + kTraceUnitList);
    RequireFinite(vectors.back().real, r.file, variable);
    if (vectors.back().real.size() != vectors[0].real.size())
      throw InputError(r.file, variable,
                       std::to_string(vectors.back().real.size()) + " samples, but '" + names[0] +
                           "' has " + std::to_string(vectors[0].real.size()));
    trace.channels.push_back({c.name, unit, {}});
  }
  trace.time = TimeOf(r, file, vectors, names);
  for (size_t c = 0; c < vectors.size(); ++c) trace.channels[c].values = std::move(vectors[c].real);
  return trace;
}

FrfTable ReadMeasuredFrf(const MeasuredFrfRequest& r) {
  const MeasuredFormat format = ResolveMeasuredFormat(r.format, r.file);
  if (format == MeasuredFormat::kCsv) return ReadFrfCsv(r.file);
  const std::string& variable = r.variable.empty() ? r.id : r.variable;
  if (variable.empty()) throw InputError(r.file, "", "no FRF variable named");
  if (r.frequency.empty()) throw InputError(r.file, variable, "no frequency variable named");
  const VectorFile file(r.file, format, r.max_file_bytes);
  MeasuredVector h = file.Read(variable, VectorKind::kComplex, r.max_samples);
  MeasuredVector f = file.Read(r.frequency, VectorKind::kReal, r.max_samples);
  const std::string unit = UnitOf(r.unit, h, r.file, variable);
  if (unit.empty())
    throw InputError(r.file, variable,
                     "no unit: give the FRF's unit in the spec (m/N, m/s/N or m/s^2/N)");
  if (std::find(std::begin(kFrfUnits), std::end(kFrfUnits), unit) == std::end(kFrfUnits))
    throw InputError(
        r.file, variable,
        "unknown FRF unit '" + PrintableText(unit) + "'; allowed: m/N, m/s/N, m/s^2/N");
  if (!f.unit.empty() && f.unit != "Hz")
    throw InputError(r.file, r.frequency,
                     "the frequency's unit must be Hz, not '" + PrintableText(f.unit) + "'");
  RequireFinite(f.real, r.file, r.frequency);
  RequireIncreasing(f.real, r.file, r.frequency, "the frequency");
  if (!(f.real[0] > 0)) throw InputError(r.file, r.frequency, "the frequencies must be > 0");
  RequireFinite(h.real, r.file, variable);
  RequireFinite(h.imag, r.file, variable);
  if (h.real.size() != f.real.size())
    throw InputError(r.file, variable,
                     std::to_string(h.real.size()) + " values, but the frequency '" + r.frequency +
                         "' has " + std::to_string(f.real.size()));
  FrfTable table;
  table.file = r.file;
  table.frequency_hz = std::move(f.real);
  FrfSeries& series = table.series.emplace_back();
  series.id = r.id.empty() ? variable : r.id;
  series.unit = unit;
  series.values.resize(h.real.size());
  for (size_t i = 0; i < h.real.size(); ++i) series.values[i] = {h.real[i], h.imag[i]};
  return table;
}

}  // namespace wt
