// wheeltrack._core: the module's definition and the project's errors as Python exceptions.
#include <string>

#include "base/errors.h"
#include "base/format.h"
#include "base/interrupt.h"
#include "bindings.h"

namespace wt::python {}  // namespace wt::python

PYBIND11_MODULE(_core, m) {
  namespace py = pybind11;
  using namespace wt::python;
  m.doc() = "wheeltrack's C++ core (the Python package wheeltrack wraps it).";
  static py::exception<wt::InputError> input_error(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad user input (a case or spec key, a value out of range, a file): the one-line message "
      "of the CLI (exit 2).";
  static py::exception<wt::SimulationError> simulation_error(m, "SimulationError",
                                                             PyExc_RuntimeError);
  simulation_error.doc() = "A run that started from valid input but could not finish (exit 4).";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const wt::InputError& e) {
      PyErr_SetString(input_error.ptr(), wt::OneLine(e.what()).c_str());
    } catch (const wt::SimulationError& e) {
      PyErr_SetString(simulation_error.ptr(), wt::OneLine(e.what()).c_str());
    } catch (const wt::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    }
  });
  BindCase(m);
  BindSimulation(m);
  BindCommands(m);
}
