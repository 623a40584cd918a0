// wheeltrack.simulate and wheeltrack.Result: a run of the model, its channels as NumPy arrays
// over the C++ buffers (no copy; the Result is each array's base), its summary as summary.json
// holds it, and the run folder on request; wheeltrack.receptance: the track's FRF.
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "base/errors.h"
#include "base/format.h"
#include "bindings.h"
#include "cli/frequency_commands.h"
#include "frequency/frequency_response.h"
#include "frequency/track_point.h"
#include "io/run_folder.h"
#include "model/case_io.h"
#include "model/run_output.h"
#include "model/simulation.h"
#include "model/track_at_rest.h"

namespace wt::python {
namespace {

// A finished run: the case it ran, the model (WriteRunFolder needs it) and the result.
struct PyRun {
  Case c;
  std::unique_ptr<Simulation> simulation;
  SimulationResult result;
};

// A read-only float64 view of `values`, kept alive by `owner` (the Python Result).
py::array View(const std::vector<double>& values, const py::object& owner) {
  py::array array(py::dtype::of<double>(), {static_cast<py::ssize_t>(values.size())},
                  {static_cast<py::ssize_t>(sizeof(double))}, values.data(), owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

std::shared_ptr<PyRun> Simulate(const PyCase& py_case,
                                const std::optional<std::vector<std::string>>& channels,
                                const std::optional<std::string>& solver) {
  std::vector<std::string> overrides = py_case.overrides;
  if (solver) overrides.push_back("integration.solver=" + *solver);
  auto run = std::make_shared<PyRun>();
  run->c = solver ? py_case.Resolve(overrides) : py_case.resolved;
  RunReleased([&] {
    run->simulation = std::make_unique<Simulation>(run->c);
    if (!channels) {
      run->result = run->simulation->Run();
      return;
    }
    OutputRequest request = run->simulation->DefaultOutputRequest();
    request.channels = *channels;
    request.files.clear();
    run->result = run->simulation->Run(request);
  });
  return run;
}

std::string Save(PyRun& run, const std::string& folder, bool overwrite) {
  return RunReleased([&] {
    StagedDirectory staged(folder, StagingOptions{overwrite, false, "simulate"});
    WriteRunFolder(staged.path(), run.c, *run.simulation, run.result);
    ThrowIfInterrupted();  // a signal while the files were written: nothing is kept
    staged.Commit();
    return staged.target().string();
  });
}

py::dict Channels(const py::object& self) {
  const PyRun& run = self.cast<const PyRun&>();
  py::dict channels;
  for (const ChannelInfo& info : run.result.layout.channels())
    if (!channels.contains(info.id))
      channels[py::str(info.id)] =
          View(run.result.groups[info.group].channels[info.column].values, self);
  return channels;
}

py::dict Units(const PyRun& run, bool labels) {
  py::dict units;
  for (const ChannelInfo& info : run.result.layout.channels())
    units[py::str(info.id)] = labels ? info.label : info.unit;
  return units;
}

// Frequencies given by the caller: finite, > 0 and increasing, as a grid's are.
void CheckFrequencies(const std::vector<double>& f) {
  if (f.empty()) throw InputError("frequencies_hz", "", "give at least one frequency");
  for (size_t i = 0; i < f.size(); ++i) {
    if (!std::isfinite(f[i]) || !(f[i] > 0.0))
      throw InputError("frequencies_hz", "[" + std::to_string(i) + "]",
                       FormatShortest(f[i]) + " is not a positive frequency (Hz)");
    if (i > 0 && !(f[i] > f[i - 1]))
      throw InputError("frequencies_hz", "[" + std::to_string(i) + "]",
                       "the frequencies must increase");
  }
}

py::dict Receptance(const PyCase& py_case, const std::string& excite,
                    const std::vector<std::string>& respond,
                    const std::optional<std::vector<double>>& frequencies_hz, double from_hz,
                    double to_hz, int points, const std::string& spacing,
                    const std::string& quantity_name, int threads) {
  const Case c = py_case.resolved;  // a copy: another thread may set() the case meanwhile
  const FrfQuantity quantity = ParseFrfQuantity(quantity_name, "quantity", quantity_name);
  const std::vector<double> f = frequencies_hz
                                    ? *frequencies_hz
                                    : FrequencyGrid(from_hz, to_hz, points, spacing,
                                                    {"from_hz", "to_hz", "points", "spacing"});
  if (frequencies_hz) CheckFrequencies(f);
  const TrackPoint force = ParseTrackPoint(excite, "excite");
  std::vector<TrackPoint> responses;
  for (const std::string& r : respond) responses.push_back(ParseTrackPoint(r, "respond"));
  if (responses.empty()) responses.push_back(force);
  const Eigen::MatrixXcd h = RunReleased([&] {
    const TrackAtRest rest = SolveTrackAtRest(c.rail, c.track, c.simulation.gravity);
    const TrackFrequencyResponse response(c.rail, rest.linearized);
    const PointWeights w = WeightsOf(response.track(), force, "excite");
    std::vector<PointWeights> read;
    for (const TrackPoint& r : responses) read.push_back(WeightsOf(response.track(), r, "respond"));
    const int n = threads > 0 ? threads : std::max(1u, std::thread::hardware_concurrency());
    return SolveInChunks(response, w, read, f, n);
  });
  py::dict values;
  for (size_t r = 0; r < responses.size(); ++r) {
    py::array_t<std::complex<double>> column(static_cast<py::ssize_t>(f.size()));
    auto out = column.mutable_unchecked<1>();
    for (size_t i = 0; i < f.size(); ++i)
      out(static_cast<py::ssize_t>(i)) = FromReceptance(
          h(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(r)), f[i], quantity);
    values[py::str(responses[r].id())] = column;
  }
  py::dict out;
  out["frequency_hz"] = py::array_t<double>(static_cast<py::ssize_t>(f.size()), f.data());
  out["responses"] = values;
  out["excite"] = force.id();
  out["quantity"] = std::string(FrfQuantityName(quantity));
  out["unit"] = std::string(FrfQuantityUnit(quantity));
  return out;
}

}  // namespace

void BindSimulation(py::module_& m) {
  py::class_<PyRun, std::shared_ptr<PyRun>>(m, "Result", "A finished run of the model.")
      .def_property_readonly(
          "time",
          [](const py::object& self) { return View(self.cast<const PyRun&>().result.time, self); },
          "Output times (s), float64, read-only, no copy (every output.every-th step).")
      .def_property_readonly("channels", &Channels,
                             "dict: channel id (model/output_layout.h, e.g. "
                             "'rail_accel:node=71') -> float64 array over `time`, read-only, no "
                             "copy; units in `units`.")
      .def_property_readonly(
          "units", [](const PyRun& r) { return Units(r, false); },
          "dict: channel id -> unit ('m', 'm/s', 'm/s^2', 'N', ...).")
      .def_property_readonly(
          "labels", [](const PyRun& r) { return Units(r, true); },
          "dict: channel id -> CSV column name in the run folder.")
      .def_property_readonly(
          "summary_json", [](const PyRun& r) { return ToJson(SummaryJson(r.c, r.result.summary)); },
          "summary.json's text (Result.summary is it parsed).")
      .def_property_readonly(
          "contact_force",
          [](const py::object& self) {
            const PyRun& r = self.cast<const PyRun&>();
            return py::make_tuple(View(r.result.step_time, self), View(r.result.step_force, self));
          },
          "(step_time [s], step_force [N]): the contact force at every time step (full rate), "
          "no copy.")
      .def_property_readonly("case_name", [](const PyRun& r) { return r.c.name; })
      .def("save", &Save, py::arg("folder"), py::arg("overwrite") = false,
           "Writes the run folder as `wheeltrack simulate --out folder` does (summary.json, "
           "case.resolved.toml, the channel CSVs and/or channels.h5 by output.format), staged: the "
           "folder appears complete or not "
           "at all. overwrite: replace a run folder wheeltrack wrote. Returns the folder.");
  m.def("_simulate", &Simulate, py::arg("case"), py::arg("channels") = py::none(),
        py::arg("solver") = py::none(),
        "Runs the case (static equilibrium, then time integration) without the GIL.");
  m.def("_receptance", &Receptance, py::arg("case"), py::arg("excite"), py::arg("respond"),
        py::arg("frequencies_hz"), py::arg("from_hz"), py::arg("to_hz"), py::arg("points"),
        py::arg("spacing"), py::arg("quantity"), py::arg("threads"));
}

}  // namespace wt::python
