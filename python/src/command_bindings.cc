// The commands as library calls (cli/calibrate.h, report/report.h): synth's trace and
// calibrate's outcome as arrays and dicts (their files only when asked), the HTML report.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "base/errors.h"
#include "bindings.h"
#include "cli/calibrate.h"
#include "io/run_folder.h"
#include "model/run_output.h"
#include "report/report.h"

namespace wt::python {
namespace {

// A NumPy array that takes over `values` (no copy).
py::array_t<double> Take(std::vector<double>&& values) {
  auto* owned = new std::vector<double>(std::move(values));
  py::capsule free(owned, [](void* p) { delete static_cast<std::vector<double>*>(p); });
  return py::array_t<double>(static_cast<py::ssize_t>(owned->size()), owned->data(), free);
}

// synth's trace: (time, [(name, unit, values)]); with `out`, also the CSV `wheeltrack synth`
// writes (staged: complete or absent).
py::tuple Synth(const PyCase& c, const std::vector<std::string>& channels, double rate_hz,
                double noise, double noise_fraction, double offset_s, unsigned seed,
                const std::string& out, bool overwrite) {
  calib::SynthOptions options;
  options.case_file = c.source;
  options.channels = channels;
  options.rate_hz = rate_hz;
  options.noise = noise;
  options.noise_fraction = noise_fraction;
  options.offset_s = offset_s;
  options.seed = seed;
  options.out = out;
  options.overwrite = overwrite;
  const Case resolved = c.resolved;  // a copy: another thread may set() the case meanwhile
  calib::SynthTrace trace = RunReleased([&] {
    if (!out.empty()) calib::CheckSynthOut(options);
    calib::SynthTrace t = calib::MakeSynthTrace(options, resolved);
    if (!out.empty()) WriteCsvAtomically(std::filesystem::absolute(out), t.time, t.channels);
    return t;
  });
  py::list series;
  for (Channel& channel : trace.channels)
    series.append(py::make_tuple(channel.name, channel.unit, Take(std::move(channel.values))));
  return py::make_tuple(Take(std::move(trace.time)), series);
}

// calibrate's outcome as a dict: "result" (calibration.json's text), "parameter_names",
// "values" (evaluations x parameters), "cost", "wall_s", "purpose", "status", "exit_code"
// (0, 4, 5; -1 when interrupted: its folder is complete, as the CLI's), "folder".
// `spec`: a spec file, or a dict shaped like one (its relative paths resolve against the current
// directory).
py::dict Calibrate(const py::object& spec, const std::vector<std::string>& overrides,
                   const std::string& out, bool overwrite) {
  calib::CalibrateOptions options;
  toml::table tree;
  if (py::isinstance<py::dict>(spec)) {
    tree = TableFromDict(spec.cast<py::dict>(), "<dict>");
    options.spec_file = "<dict>";
    options.spec_tree = &tree;
  } else {
    options.spec_file = spec.cast<std::string>();
  }
  options.overrides = overrides;
  options.out = out;
  options.overwrite = overwrite;
  options.write_folder = !out.empty();
  calib::CalibrationOutcome o = RunReleased([&] {
    calib::CalibrationOutcome outcome = calib::Calibrate(options);
    if (InterruptRequested()) outcome.exit_code = -1;
    return outcome;
  });
  const size_t rows = o.evaluation_values.size(), columns = o.parameter_names.size();
  py::array_t<double> values({rows, columns});
  auto v = values.mutable_unchecked<2>();
  for (size_t i = 0; i < rows; ++i)
    for (size_t j = 0; j < columns; ++j) v(i, j) = o.evaluation_values[i][j];
  py::dict d;
  d["result"] = ToJson(o.result);
  d["parameter_names"] = o.parameter_names;
  d["values"] = values;
  d["cost"] = Take(std::move(o.evaluation_cost));
  d["wall_s"] = Take(std::move(o.evaluation_wall_s));
  d["purpose"] = o.evaluation_purpose;
  d["status"] = o.evaluation_status;
  d["exit_code"] = o.exit_code;
  d["folder"] = o.folder;
  return d;
}

std::string Report(const std::string& folder, const std::string& out) {
  return RunReleased([&] { return report::WriteReport(folder, out).string(); });
}

}  // namespace

void BindCommands(py::module_& m) {
  m.def("_synth", &Synth, py::arg("case"), py::arg("channels"), py::arg("rate_hz"),
        py::arg("noise"), py::arg("noise_fraction"), py::arg("offset_s"), py::arg("seed"),
        py::arg("out"), py::arg("overwrite"));
  m.def("_calibrate", &Calibrate, py::arg("spec"), py::arg("overrides"), py::arg("out"),
        py::arg("overwrite"));
  m.def("report", &Report, py::arg("folder"), py::arg("out") = "",
        "Writes the self-contained HTML report of a run, sweep, calibration, receptance or "
        "hammer folder as `wheeltrack report FOLDER` does (default FOLDER/report.html). "
        "Returns the file written.");
}

}  // namespace wt::python
