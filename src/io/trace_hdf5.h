// One numeric vector from an HDF5 file, for io/measured_file.h: a dataset by path
// ("/sensors/s8" or "sensors/s8"), with its attributes `unit` (or `units`), `rate_hz` and
// `start_s`. A real vector is an integer or float dataset; a complex one is a compound of two
// numeric members named r and i (h5py's numpy complex) or real and imag.
#pragma once

#include <string>

#include "io/measured_vector.h"

namespace wt {

class Hdf5File {
 public:
  // Opens `path` read-only (the file checks of io/input_file.h are the caller's); HDF5's error
  // printing is silenced. Throws InputError(path, "", ...) if it is not an HDF5 file.
  explicit Hdf5File(const std::string& path);
  ~Hdf5File();
  Hdf5File(const Hdf5File&) = delete;
  Hdf5File& operator=(const Hdf5File&) = delete;

  // The vector at dataset `path` (2 to max_samples elements, 1-D, 1xN or Nx1; NaN and Inf are
  // passed on), with its attributes. Throws InputError(file, path, reason).
  MeasuredVector Read(const std::string& path, VectorKind kind, size_t max_samples) const;

 private:
  std::string file_;
  long long id_ = -1;  // hid_t
};

}  // namespace wt
