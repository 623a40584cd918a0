// The commands that write files, called as the CLI calls them (cli/calibrate.h, report/report.h):
// synth's trace CSV, calibrate's folder, the HTML report. wheeltrack/__init__.py reads their
// files back into arrays and dicts.
#include <pybind11/stl.h>

#include <fstream>
#include <string>
#include <vector>

#include "base/errors.h"
#include "bindings.h"
#include "cli/calibrate.h"
#include "report/report.h"

namespace wt::python {
namespace {

int Synth(const std::string& case_file, const std::vector<std::string>& overrides,
          const std::vector<std::string>& channels, double rate_hz, double noise,
          double noise_fraction, double offset_s, unsigned seed, const std::string& out,
          bool overwrite) {
  calib::SynthOptions options;
  options.case_file = case_file;
  options.overrides = overrides;
  options.channels = channels;
  options.rate_hz = rate_hz;
  options.noise = noise;
  options.noise_fraction = noise_fraction;
  options.offset_s = offset_s;
  options.seed = seed;
  options.out = out;
  options.overwrite = overwrite;
  return RunReleased([&] { return calib::RunSynthCommand(options); });
}

// calibrate's exit code (0 success, 4 not converged, 5 the fit does not describe the data);
// -1 for an interrupted run (its folder is complete, as the CLI's).
int Calibrate(const std::string& spec_file, const std::vector<std::string>& overrides,
              const std::string& out, bool overwrite) {
  calib::CalibrateOptions options;
  options.spec_file = spec_file;
  options.overrides = overrides;
  options.out = out;
  options.overwrite = overwrite;
  return RunReleased([&] {
    const int code = calib::RunCalibrateCommand(options);
    return InterruptRequested() ? -1 : code;
  });
}

std::string Report(const std::string& folder, const std::string& out) {
  return RunReleased([&] { return report::WriteReport(folder, out).string(); });
}

void WriteToml(const py::dict& dict, const std::string& path) {
  const toml::table table = TableFromDict(dict, "<dict>");
  std::ofstream file(path);
  file << table << "\n";
  if (!file) throw InputError(path, "", "cannot write the file");
}

}  // namespace

void BindCommands(py::module_& m) {
  m.def("_synth", &Synth, py::arg("case_file"), py::arg("overrides"), py::arg("channels"),
        py::arg("rate_hz"), py::arg("noise"), py::arg("noise_fraction"), py::arg("offset_s"),
        py::arg("seed"), py::arg("out"), py::arg("overwrite"));
  m.def("_calibrate", &Calibrate, py::arg("spec_file"), py::arg("overrides"), py::arg("out"),
        py::arg("overwrite"));
  m.def("report", &Report, py::arg("folder"), py::arg("out") = "",
        "Writes the self-contained HTML report of a run, sweep, calibration, receptance or "
        "hammer folder as `wheeltrack report FOLDER` does (default FOLDER/report.html). "
        "Returns the file written.");
  m.def("_write_toml", &WriteToml, py::arg("d"), py::arg("path"));
}

}  // namespace wt::python
