// One numeric vector from a MATLAB .mat file (v5, v7 or v7.3, through matio), for
// io/measured_file.h: a variable, or a field of a 1x1 struct ("meas.s8", nested "a.b.c").
#pragma once

#include <memory>
#include <string>

#include "io/measured_vector.h"

struct _mat_t;  // matio's file handle

namespace wt {

class MatFile {
 public:
  // Opens `path` read-only (the file checks of io/input_file.h are the caller's). Throws
  // InputError(path, "", ...) if it is not a .mat file matio reads.
  explicit MatFile(const std::string& path);
  ~MatFile();
  MatFile(const MatFile&) = delete;
  MatFile& operator=(const MatFile&) = delete;

  // The vector at `path`: a real (kReal) or complex (kComplex) numeric vector of 2 to
  // max_samples elements of any numeric class (converted to double; NaN and Inf are passed on).
  // Throws InputError(file, path, reason) for anything else. A .mat file has no units.
  MeasuredVector Read(const std::string& path, VectorKind kind, size_t max_samples) const;

 private:
  struct Close {
    void operator()(_mat_t* mat) const;
  };
  std::string file_;
  std::unique_ptr<_mat_t, Close> mat_;
};

}  // namespace wt
