// wheeltrack.Case: a case loaded from a file or a dict, edited by key as --set does, and given
// back as the resolved case (every key, as case.resolved.toml holds it).
#include <pybind11/stl.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <sstream>
#include <string>

#include "base/errors.h"
#include "base/format.h"
#include "bindings.h"
#include "io/toml_file.h"
#include "model/case_io.h"

namespace wt::python {
namespace {

py::object FromNode(const toml::node& node) {
  if (const auto* table = node.as_table()) return DictFromTable(*table);
  if (const auto* array = node.as_array()) {
    py::list list;
    for (const toml::node& element : *array) list.append(FromNode(element));
    return list;
  }
  if (const auto* v = node.as_boolean()) return py::bool_(v->get());
  if (const auto* v = node.as_integer()) return py::int_(v->get());
  if (const auto* v = node.as_floating_point()) return py::float_(v->get());
  if (const auto* v = node.as_string()) return py::str(v->get());
  std::ostringstream text;  // dates and times: as TOML writes them
  node.visit([&](auto&& v) { text << v; });
  return py::str(text.str());
}

// NumPy scalars and arrays as Python scalars and lists (tolist()); anything else unchanged.
py::object Plain(const py::handle& value) {
  if (py::hasattr(value, "ndim") && py::hasattr(value, "tolist")) return value.attr("tolist")();
  return py::reinterpret_borrow<py::object>(value);
}

std::string TypeName(const py::handle& value) {
  return py::str(value.get_type().attr("__name__")).cast<std::string>();
}

bool IsSequence(const py::handle& v) {
  return py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v);
}

// A Python value as a TOML node. Integers stay integers.
void AppendValue(const py::handle& raw, const std::string& source, const std::string& key,
                 const std::function<void(toml::node&&)>& put) {
  const py::object value = Plain(raw);
  if (py::isinstance<py::bool_>(value)) {
    put(toml::value<bool>(value.cast<bool>()));
  } else if (py::isinstance<py::int_>(value)) {
    put(toml::value<int64_t>(value.cast<int64_t>()));
  } else if (py::isinstance<py::float_>(value)) {
    put(toml::value<double>(value.cast<double>()));
  } else if (py::isinstance<py::str>(value)) {
    put(toml::value<std::string>(value.cast<std::string>()));
  } else if (py::isinstance<py::dict>(value)) {
    put(TableFromDict(value.cast<py::dict>(), source, key + "."));
  } else if (IsSequence(value)) {
    toml::array array;
    int index = 0;
    for (const py::handle& item : value)
      AppendValue(item, source, key + "[" + std::to_string(index++) + "]",
                  [&](toml::node&& n) { array.push_back(std::move(n)); });
    put(std::move(array));
  } else {
    throw InputError(source, key,
                     "a value of Python type " + TypeName(raw) +
                         " has no TOML form (give a number, bool, str, list or dict)");
  }
}

// A Python value as the text of --set KEY=VALUE: numbers in their shortest exact form, lists in
// TOML syntax (strings quoted), a bare str as the CLI takes it.
std::string ValueText(const py::handle& raw, const std::string& key, bool in_list = false) {
  const py::object value = Plain(raw);
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::int_>(value)) return py::str(value).cast<std::string>();
  if (py::isinstance<py::float_>(value)) {
    const double x = value.cast<double>();
    if (std::isnan(x)) return "nan";
    if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
    return FormatShortest(x);
  }
  if (py::isinstance<py::str>(value)) {
    if (!in_list) return value.cast<std::string>();
    std::ostringstream text;
    text << toml::value<std::string>(value.cast<std::string>());
    return text.str();
  }
  if (IsSequence(value)) {
    std::string text = "[";
    for (const py::handle& item : value) {
      if (text.size() > 1) text += ", ";
      text += ValueText(item, key, true);
    }
    return text + "]";
  }
  throw InputError("--set", key,
                   "a value of Python type " + TypeName(raw) +
                       " has no --set form (give a number, bool, str or list)");
}

PyCase LoadPyCase(const std::string& path) {
  PyCase c;
  ReadTomlFile(path);  // the file's checks and messages
  std::ifstream file(path, std::ios::binary);
  c.text.assign(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
  if (c.text.compare(0, 3, "\xEF\xBB\xBF") == 0) c.text.erase(0, 3);
  c.source = path;
  c.from_file = true;
  c.resolved = c.Resolve({});
  return c;
}

PyCase PyCaseFromDict(const py::dict& dict) {
  PyCase c;
  c.source = "<dict>";
  c.doc = TableFromDict(dict, c.source);
  c.resolved = c.Resolve({});
  return c;
}

// case.set(key, value): the --set of the CLI on the case's tree, all overrides re-applied so
// that the message of a bad key or value is the CLI's. The case is unchanged on error.
void SetValue(PyCase& c, const std::string& key, const py::handle& value) {
  std::vector<std::string> overrides = c.overrides;
  overrides.push_back(key + "=" + ValueText(value, key));
  c.resolved = c.Resolve(overrides);
  c.overrides = std::move(overrides);
}

py::object GetValue(const PyCase& c, const std::string& key) {
  const toml::table resolved = toml::parse(CaseToToml(c.resolved));
  const toml::node_view<const toml::node> node = resolved.at_path(key);
  if (!node) throw InputError(c.source, key, "no such key in the resolved case");
  return FromNode(*node.node());
}

}  // namespace

Case PyCase::Resolve(const std::vector<std::string>& with) const {
  return CaseFromToml(Tree(), source, with);
}

toml::table TableFromDict(const py::dict& dict, const std::string& source,
                          const std::string& prefix) {
  toml::table table;
  for (const auto& [k, v] : dict) {
    if (!py::isinstance<py::str>(k))
      throw InputError(source, prefix + py::str(k).cast<std::string>(), "a key must be a str");
    const std::string key = k.cast<std::string>();
    AppendValue(v, source, prefix + key,
                [&](toml::node&& n) { table.insert_or_assign(key, std::move(n)); });
  }
  return table;
}

py::dict DictFromTable(const toml::table& table) {
  py::dict dict;
  for (const auto& [key, node] : table) dict[py::str(std::string(key.str()))] = FromNode(node);
  return dict;
}

void BindCase(py::module_& m) {
  py::class_<PyCase>(m, "Case",
                     R"(A simulation case: every key of the case file (docs/config-reference.md),
with its unit, default and range, checked as `wheeltrack simulate` checks it.)")
      .def_static(
          "load", &LoadPyCase, py::arg("path"),
          "Loads and validates a case file (TOML). Raises InputError with the CLI's message.")
      .def_static("from_dict", &PyCaseFromDict, py::arg("d"),
                  "A case from a dict shaped like the case file (sections as nested dicts, "
                  "[[...]] lists as lists of dicts); omitted keys take their defaults. Raises "
                  "InputError (source '<dict>').")
      .def("set", &SetValue, py::arg("key"), py::arg("value"),
           "Sets one key as --set KEY=VALUE does: the same key paths (e.g. "
           "'track.support.pad_stiffness', 'vehicle.masses[0]'), units (those of the case file: "
           "N/m, kg, m, s, km/h ...), ranges and one-line messages. value: a number, bool, str "
           "or list. Raises InputError and leaves the case unchanged when refused.")
      .def("get", &GetValue, py::arg("key"),
           "The resolved value of one key (e.g. 'vehicle.speed_kmh', in km/h), "
           "as case.resolved.toml holds it.")
      .def(
          "to_dict",
          [](const PyCase& c) { return DictFromTable(toml::parse(CaseToToml(c.resolved))); },
          "The resolved case as a dict: every key (defaults included), in the case file's "
          "units, as case.resolved.toml holds it; Case.from_dict gives the same case back.")
      .def(
          "to_toml", [](const PyCase& c) { return CaseToToml(c.resolved); },
          "The resolved case as TOML text (case.resolved.toml).")
      .def(
          "copy", [](const PyCase& c) { return PyCase(c); }, "An independent copy.")
      .def("__copy__", [](const PyCase& c) { return PyCase(c); })
      .def(
          "__deepcopy__", [](const PyCase& c, py::dict) { return PyCase(c); }, py::arg("memo"))
      .def_property_readonly(
          "name", [](const PyCase& c) { return c.resolved.name; }, "The case's name (key 'name').")
      .def_property_readonly(
          "source", [](const PyCase& c) { return c.source; },
          "The file the case was loaded from, or '<dict>'.")
      .def_property_readonly(
          "overrides", [](const PyCase& c) { return c.overrides; },
          "The set() calls applied, as --set KEY=VALUE texts.")
      .def("__repr__", [](const PyCase& c) {
        return "<wheeltrack.Case '" + c.resolved.name + "' from " + c.source + ", " +
               std::to_string(c.overrides.size()) + " override(s)>";
      });
}

}  // namespace wt::python
