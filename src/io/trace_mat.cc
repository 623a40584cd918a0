#include "io/trace_mat.h"

#include <matio.h>

#include <cstdint>
#include <vector>

#include "base/errors.h"

namespace wt {
namespace {

struct VarFree {
  void operator()(matvar_t* var) const { Mat_VarFree(var); }
};
using VarPtr = std::unique_ptr<matvar_t, VarFree>;

// matio reports through its logger (to stderr by default): the reader's InputError says it.
void QuietLog(int /*level*/, char* /*message*/) {}

std::vector<std::string> Split(const std::string& path) {
  std::vector<std::string> parts(1);
  for (char c : path) {
    if (c == '.')
      parts.emplace_back();
    else
      parts.back().push_back(c);
  }
  return parts;
}

std::vector<size_t> DimsOf(const matvar_t& var) {
  if (var.rank <= 0 || !var.dims) return {};
  return std::vector<size_t>(var.dims, var.dims + var.rank);
}

size_t Count(const matvar_t& var) {
  size_t n = 1;
  for (size_t d : DimsOf(var)) n *= d;
  return n;
}

std::string ClassName(const matvar_t& var) {
  switch (var.class_type) {
    case MAT_C_CHAR:
      return "char (text)";
    case MAT_C_CELL:
      return "a cell array";
    case MAT_C_STRUCT:
      return "a struct";
    case MAT_C_SPARSE:
      return "a sparse matrix";
    case MAT_C_EMPTY:
      return "empty";
    case MAT_C_OBJECT:
    case MAT_C_FUNCTION:
    case MAT_C_OPAQUE:
      return "an object";
    default:
      return var.isLogical ? "logical" : "numeric";
  }
}

bool IsNumeric(const matvar_t& var) {
  switch (var.class_type) {
    case MAT_C_DOUBLE:
    case MAT_C_SINGLE:
    case MAT_C_INT8:
    case MAT_C_UINT8:
    case MAT_C_INT16:
    case MAT_C_UINT16:
    case MAT_C_INT32:
    case MAT_C_UINT32:
    case MAT_C_INT64:
    case MAT_C_UINT64:
      return !var.isLogical;
    default:
      return false;
  }
}

template <class T>
void Append(const void* data, size_t n, std::vector<double>& out) {
  const T* p = static_cast<const T*>(data);
  out.resize(n);
  for (size_t i = 0; i < n; ++i) out[i] = static_cast<double>(p[i]);
}

// Converts n elements of matio type `type` at `data`; false for a type that is not numeric.
bool Convert(enum matio_types type, const void* data, size_t n, std::vector<double>& out) {
  switch (type) {
    case MAT_T_DOUBLE:
      Append<double>(data, n, out);
      return true;
    case MAT_T_SINGLE:
      Append<float>(data, n, out);
      return true;
    case MAT_T_INT8:
      Append<int8_t>(data, n, out);
      return true;
    case MAT_T_UINT8:
      Append<uint8_t>(data, n, out);
      return true;
    case MAT_T_INT16:
      Append<int16_t>(data, n, out);
      return true;
    case MAT_T_UINT16:
      Append<uint16_t>(data, n, out);
      return true;
    case MAT_T_INT32:
      Append<int32_t>(data, n, out);
      return true;
    case MAT_T_UINT32:
      Append<uint32_t>(data, n, out);
      return true;
    case MAT_T_INT64:
      Append<int64_t>(data, n, out);
      return true;
    case MAT_T_UINT64:
      Append<uint64_t>(data, n, out);
      return true;
    default:
      return false;
  }
}

// The struct field at parts[1..] of `var` (the variable parts[0]).
matvar_t* FieldOf(matvar_t* var, const std::vector<std::string>& parts, const std::string& file,
                  const std::string& path) {
  std::string reached = parts[0];
  for (size_t k = 1; k < parts.size(); ++k) {
    if (var->class_type != MAT_C_STRUCT)
      throw InputError(file, path,
                       "'" + reached + "' is " + ClassName(*var) + ", not a struct (no field '" +
                           parts[k] + "')");
    if (Count(*var) != 1)
      throw InputError(file, path,
                       "'" + reached + "' is a struct array of " + std::to_string(Count(*var)) +
                           " elements, expected a 1x1 struct");
    matvar_t* field = Mat_VarGetStructFieldByName(var, parts[k].c_str(), 0);
    if (!field) {
      std::vector<std::string> names;
      char* const* fields = Mat_VarGetStructFieldnames(var);
      for (unsigned i = 0; fields && i < Mat_VarGetNumberOfFields(var); ++i)
        if (fields[i]) names.emplace_back(fields[i]);
      throw InputError(file, path,
                       "the struct '" + reached + "' has no field '" + parts[k] + "'" +
                           ClosestNameHint(parts[k], names));
    }
    var = field;
    reached += "." + parts[k];
  }
  return var;
}

// Throws unless `var` is a numeric vector of the wanted kind; returns its length.
size_t CheckVariable(const matvar_t& var, VectorKind kind, size_t max_samples,
                     const std::string& file, const std::string& path) {
  if (!IsNumeric(var)) throw InputError(file, path, "is " + ClassName(var) + ", expected numbers");
  const size_t n = CheckVectorShape(file, path, DimsOf(var), max_samples);
  if (var.isComplex && kind == VectorKind::kReal)
    throw InputError(file, path, "complex numbers, expected real ones");
  if (!var.isComplex && kind == VectorKind::kComplex)
    throw InputError(file, path, "real numbers, expected a complex FRF");
  return n;
}

}  // namespace

void MatFile::Close::operator()(_mat_t* mat) const { Mat_Close(mat); }

MatFile::MatFile(const std::string& path) : file_(path) {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  SilenceHdf5Errors();
  Mat_LogInitFunc("wheeltrack", QuietLog);
  mat_.reset(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!mat_) throw InputError(path, "", "not a MATLAB .mat file (v5, v7 or v7.3) matio can read");
}

MatFile::~MatFile() {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  mat_.reset();
}

MeasuredVector MatFile::Read(const std::string& path, VectorKind kind, size_t max_samples) const {
  const std::lock_guard<std::mutex> lock(Hdf5Lock());
  const std::vector<std::string> parts = Split(path);
  for (const std::string& part : parts)
    if (part.empty())
      throw InputError(file_, path, "expected a variable name or struct.field, e.g. meas.s8");
  // First the header alone (no data read), so that a wrong class or shape costs nothing.
  VarPtr info(Mat_VarReadInfo(mat_.get(), parts[0].c_str()));
  if (!info) {
    std::vector<std::string> names;
    Mat_Rewind(mat_.get());
    while (VarPtr next{Mat_VarReadNextInfo(mat_.get())})
      if (next->name) names.emplace_back(next->name);
    throw InputError(
        file_, path,
        "no variable '" + parts[0] + "' in the file" + ClosestNameHint(parts[0], names));
  }
  CheckVariable(*FieldOf(info.get(), parts, file_, path), kind, max_samples, file_, path);
  VarPtr whole(Mat_VarRead(mat_.get(), parts[0].c_str()));
  if (!whole) throw InputError(file_, path, "matio cannot read the variable's data");
  const matvar_t& var = *FieldOf(whole.get(), parts, file_, path);
  const size_t n = CheckVariable(var, kind, max_samples, file_, path);
  const size_t bytes = n * Mat_SizeOf(var.data_type);
  if (!var.data || bytes == 0 || var.nbytes < bytes)
    throw InputError(file_, path, "the data is shorter than the variable's dimensions");
  MeasuredVector out;
  const void* real = var.data;
  const void* imag = nullptr;
  if (var.isComplex) {
    const auto* split = static_cast<const mat_complex_split_t*>(var.data);
    real = split->Re;
    imag = split->Im;
    if (!real || !imag) throw InputError(file_, path, "complex data without its parts");
  }
  if (!Convert(var.data_type, real, n, out.real) ||
      (imag && !Convert(var.data_type, imag, n, out.imag)))
    throw InputError(file_, path, "stored in a type that is not numeric");
  return out;
}

}  // namespace wt
