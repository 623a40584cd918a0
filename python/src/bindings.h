// The Python module wheeltrack._core: shared pieces of the binding files (python/src/*.cc).
#pragma once

#include <pybind11/pybind11.h>
#include <toml++/toml.h>

#include <string>
#include <utility>
#include <vector>

#include "base/interrupt.h"
#include "model/case.h"

namespace wt::python {

namespace py = pybind11;

// A case as Python holds it: the tree it came from (a file or a dict), the --set overrides
// applied since, and the case they resolve to.
struct PyCase {
  toml::table doc;     // from a dict
  std::string text;    // from a file: its text (parsed again for each use, so
                       // that messages keep the file's line numbers)
  std::string source;  // the file, or "<dict>"
  bool from_file = false;
  std::vector<std::string> overrides;  // "key=value", as --set
  Case resolved;

  // The tree before the overrides, with its source positions (a copied toml::table has none).
  toml::table Tree() const { return from_file ? toml::parse(text, source) : doc; }
  // The case of the tree with `with` applied, as LoadCase(source, with) resolves it.
  Case Resolve(const std::vector<std::string>& with) const;
};

// Runs `work` without the GIL and with the project's Ctrl-C handler installed (restoring
// Python's afterwards); a signal during it raises KeyboardInterrupt (wt::Interrupted, translated
// by the module).
template <typename Work>
auto RunReleased(Work&& work) {
  py::gil_scoped_release release;
  ScopedInterruptHandler handler;
  return std::forward<Work>(work)();
}

// py dict/list/scalar <-> TOML (tables, arrays, arrays of tables, booleans, integers, floats,
// strings). Throws InputError(source, key, reason) for a value TOML cannot hold.
toml::table TableFromDict(const py::dict& dict, const std::string& source,
                          const std::string& prefix = "");
py::dict DictFromTable(const toml::table& table);

void BindCase(py::module_& m);
void BindSimulation(py::module_& m);
void BindCommands(py::module_& m);

}  // namespace wt::python
