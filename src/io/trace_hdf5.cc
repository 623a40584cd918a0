#include "io/trace_hdf5.h"

#include <hdf5.h>

#include <optional>
#include <vector>

#include "base/errors.h"

namespace wt {
namespace {

constexpr size_t kMaxNamesForHint = 10'000;  // datasets listed for "did you mean"
constexpr size_t kMaxTextAttributeBytes = 4096;

// Closes an HDF5 identifier when it goes out of scope.
class Hdf5ReadHandle {
 public:
  Hdf5ReadHandle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  ~Hdf5ReadHandle() {
    if (id_ >= 0) close_(id_);
  }
  Hdf5ReadHandle(const Hdf5ReadHandle&) = delete;
  Hdf5ReadHandle& operator=(const Hdf5ReadHandle&) = delete;
  hid_t get() const { return id_; }
  bool ok() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

// The innermost message of HDF5's error stack (the most specific), on one line.
std::string Hdf5Reason() {
  std::string message;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_UPWARD,
      [](unsigned n, const H5E_error2_t* error, void* data) -> herr_t {
        if (n == 0 && error->desc) *static_cast<std::string*>(data) = error->desc;
        return 0;
      },
      &message);
  H5Eclear2(H5E_DEFAULT);
  return message.empty() ? "HDF5 error" : PrintableText(message);
}

std::vector<std::string> DatasetNames(hid_t file) {
  std::vector<std::string> names;
  H5Lvisit(
      file, H5_INDEX_NAME, H5_ITER_NATIVE,
      [](hid_t group, const char* name, const H5L_info_t*, void* data) -> herr_t {
        auto* out = static_cast<std::vector<std::string>*>(data);
        const Hdf5ReadHandle object(H5Oopen(group, name, H5P_DEFAULT), H5Oclose);
        if (object.ok() && H5Iget_type(object.get()) == H5I_DATASET)
          out->push_back(std::string("/") + name);
        return out->size() < kMaxNamesForHint ? 0 : 1;
      },
      &names);
  H5Eclear2(H5E_DEFAULT);
  return names;
}

std::string ClassName(H5T_class_t type_class) {
  switch (type_class) {
    case H5T_STRING:
      return "text";
    case H5T_COMPOUND:
      return "a compound (not a complex {r, i} or {real, imag} pair)";
    case H5T_ENUM:
      return "an enumeration (e.g. booleans)";
    case H5T_REFERENCE:
      return "references";
    case H5T_VLEN:
      return "variable-length sequences";
    case H5T_ARRAY:
      return "arrays";
    case H5T_BITFIELD:
      return "bit fields";
    case H5T_OPAQUE:
      return "opaque data";
    default:
      return "not numbers";
  }
}

bool IsNumberClass(H5T_class_t c) { return c == H5T_INTEGER || c == H5T_FLOAT; }

// The member names of a complex compound (real first), or nothing.
std::optional<std::pair<std::string, std::string>> ComplexMembers(hid_t type) {
  if (H5Tget_nmembers(type) != 2) return std::nullopt;
  std::string names[2];
  for (unsigned i = 0; i < 2; ++i) {
    if (!IsNumberClass(H5Tget_member_class(type, i))) return std::nullopt;
    char* name = H5Tget_member_name(type, i);
    if (!name) return std::nullopt;
    names[i] = name;
    H5free_memory(name);
  }
  if ((names[0] == "r" && names[1] == "i") || (names[0] == "real" && names[1] == "imag"))
    return std::pair{names[0], names[1]};
  if ((names[1] == "r" && names[0] == "i") || (names[1] == "real" && names[0] == "imag"))
    return std::pair{names[1], names[0]};
  return std::nullopt;
}

class AttributeReader {
 public:
  AttributeReader(hid_t dataset, const std::string& file, const std::string& path)
      : dataset_(dataset), file_(file), path_(path) {}

  std::optional<std::string> Text(const char* name) const {
    if (H5Aexists(dataset_, name) <= 0) return std::nullopt;
    const Hdf5ReadHandle attribute(H5Aopen(dataset_, name, H5P_DEFAULT), H5Aclose);
    const Hdf5ReadHandle type(H5Aget_type(attribute.get()), H5Tclose);
    if (!type.ok() || H5Tget_class(type.get()) != H5T_STRING) Fail(name, "expected text");
    RequireOneValue(attribute.get(), name);
    std::string text;
    if (H5Tis_variable_str(type.get()) > 0) {
      char* value = nullptr;
      if (H5Aread(attribute.get(), type.get(), &value) < 0) Fail(name, Hdf5Reason());
      if (value) text = value;
      H5free_memory(value);
    } else {
      const size_t size = H5Tget_size(type.get());
      if (size == 0 || size > kMaxTextAttributeBytes) Fail(name, "text of an unexpected size");
      text.assign(size, '\0');
      if (H5Aread(attribute.get(), type.get(), text.data()) < 0) Fail(name, Hdf5Reason());
      text.resize(text.find('\0') == std::string::npos ? size : text.find('\0'));
    }
    while (!text.empty() && text.back() == ' ') text.pop_back();  // Fortran-style padding
    return text;
  }

  std::optional<double> Number(const char* name) const {
    if (H5Aexists(dataset_, name) <= 0) return std::nullopt;
    const Hdf5ReadHandle attribute(H5Aopen(dataset_, name, H5P_DEFAULT), H5Aclose);
    const Hdf5ReadHandle type(H5Aget_type(attribute.get()), H5Tclose);
    if (!type.ok() || !IsNumberClass(H5Tget_class(type.get()))) Fail(name, "expected a number");
    RequireOneValue(attribute.get(), name);
    double value = 0;
    if (H5Aread(attribute.get(), H5T_NATIVE_DOUBLE, &value) < 0) Fail(name, Hdf5Reason());
    return value;
  }

 private:
  void RequireOneValue(hid_t attribute, const char* name) const {
    const Hdf5ReadHandle space(H5Aget_space(attribute), H5Sclose);
    if (!space.ok() || H5Sget_simple_extent_npoints(space.get()) != 1)
      Fail(name, "expected one value");
  }
  [[noreturn]] void Fail(const char* name, const std::string& reason) const {
    throw InputError(file_, path_, std::string("attribute ") + name + ": " + reason);
  }
  hid_t dataset_;
  const std::string &file_, &path_;
};

}  // namespace

Hdf5File::Hdf5File(const std::string& path) : file_(path) {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  SilenceHdf5Errors();
  if (H5Fis_hdf5(path.c_str()) <= 0) {
    H5Eclear2(H5E_DEFAULT);
    throw InputError(path, "", "not an HDF5 file");
  }
  id_ = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  if (id_ < 0) throw InputError(path, "", "HDF5 cannot open the file: " + Hdf5Reason());
}

Hdf5File::~Hdf5File() {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  if (id_ >= 0) H5Fclose(id_);
}

MeasuredVector Hdf5File::Read(const std::string& path, VectorKind kind, size_t max_samples) const {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  SilenceHdf5Errors();
  const size_t first = path.find_first_not_of('/');
  if (first == std::string::npos)
    throw InputError(file_, path, "expected a dataset path, e.g. /sensors/s8");
  // Each link of the path in turn: H5Dopen of a path through a missing group is an error
  // without a useful message.
  for (size_t end = path.find('/', first);; end = path.find('/', end + 1)) {
    const std::string prefix = path.substr(0, end);
    if (prefix.back() != '/' && H5Lexists(id_, prefix.c_str(), H5P_DEFAULT) <= 0) {
      H5Eclear2(H5E_DEFAULT);
      throw InputError(file_, path,
                       "no dataset '" + path + "' in the file" +
                           ClosestNameHint("/" + path.substr(first), DatasetNames(id_)));
    }
    if (end == std::string::npos) break;
  }
  const Hdf5ReadHandle object(H5Oopen(id_, path.c_str(), H5P_DEFAULT), H5Oclose);
  if (!object.ok()) throw InputError(file_, path, "HDF5 cannot open it: " + Hdf5Reason());
  if (H5Iget_type(object.get()) != H5I_DATASET)
    throw InputError(file_, path, "a group (or a named type), not a dataset");
  const hid_t dataset = object.get();
  const Hdf5ReadHandle space(H5Dget_space(dataset), H5Sclose);
  const Hdf5ReadHandle type(H5Dget_type(dataset), H5Tclose);
  if (!space.ok() || !type.ok()) throw InputError(file_, path, Hdf5Reason());
  const H5S_class_t extent = H5Sget_simple_extent_type(space.get());
  if (extent == H5S_NULL) throw InputError(file_, path, "empty (a null dataspace)");
  std::vector<size_t> dims;
  if (extent == H5S_SIMPLE) {
    const int rank = H5Sget_simple_extent_ndims(space.get());
    std::vector<hsize_t> extents(static_cast<size_t>(std::max(rank, 0)));
    if (rank < 0 || H5Sget_simple_extent_dims(space.get(), extents.data(), nullptr) < 0)
      throw InputError(file_, path, Hdf5Reason());
    dims.assign(extents.begin(), extents.end());
  }
  const H5T_class_t type_class = H5Tget_class(type.get());
  const auto members = type_class == H5T_COMPOUND ? ComplexMembers(type.get()) : std::nullopt;
  if (!IsNumberClass(type_class) && !members)
    throw InputError(file_, path, "holds " + ClassName(type_class) + ", expected numbers");
  const size_t n = CheckVectorShape(file_, path, dims, max_samples);
  if (members && kind == VectorKind::kReal)
    throw InputError(file_, path, "complex numbers, expected real ones");
  if (!members && kind == VectorKind::kComplex)
    throw InputError(file_, path, "real numbers, expected a complex FRF ({r, i} compound)");
  MeasuredVector out;
  if (!members) {
    out.real.resize(n);
    if (H5Dread(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.real.data()) < 0)
      throw InputError(file_, path, "HDF5 cannot read the data: " + Hdf5Reason());
  } else {
    const Hdf5ReadHandle memory(H5Tcreate(H5T_COMPOUND, 2 * sizeof(double)), H5Tclose);
    H5Tinsert(memory.get(), members->first.c_str(), 0, H5T_NATIVE_DOUBLE);
    H5Tinsert(memory.get(), members->second.c_str(), sizeof(double), H5T_NATIVE_DOUBLE);
    std::vector<double> pairs(2 * n);
    if (H5Dread(dataset, memory.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pairs.data()) < 0)
      throw InputError(file_, path, "HDF5 cannot read the data: " + Hdf5Reason());
    out.real.resize(n);
    out.imag.resize(n);
    for (size_t i = 0; i < n; ++i) out.real[i] = pairs[2 * i], out.imag[i] = pairs[2 * i + 1];
  }
  const AttributeReader attributes(dataset, file_, path);
  const std::optional<std::string> unit = attributes.Text("unit"), units = attributes.Text("units");
  if (unit && units && *unit != *units)
    throw InputError(file_, path,
                     "attributes unit '" + PrintableText(*unit) + "' and units '" +
                         PrintableText(*units) + "' disagree");
  out.unit = unit ? *unit : units.value_or("");
  out.rate_hz = attributes.Number("rate_hz");
  out.start_s = attributes.Number("start_s");
  return out;
}

}  // namespace wt
