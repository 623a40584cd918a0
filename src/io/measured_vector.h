// What the .mat and HDF5 readers (io/trace_mat.h, io/trace_hdf5.h) return for one variable or
// dataset, and the checks they share. Internal to io/measured_file.cc and the fuzzers.
#pragma once

#include <cstddef>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace wt {

enum class VectorKind { kReal, kComplex };

struct MeasuredVector {
  std::vector<double> real;
  std::vector<double> imag;                // same length as real when complex, else empty
  std::string unit;                        // the file's unit attribute; empty: none
  std::optional<double> rate_hz, start_s;  // the file's attributes (HDF5)
};

// Throws InputError(file, name, ...) unless `dims` (the array's dimensions) is a vector of 2 to
// max_samples elements: 1-D, 1xN or Nx1 (more dimensions only of extent 1).
size_t CheckVectorShape(const std::string& file, const std::string& name,
                        const std::vector<size_t>& dims, size_t max_samples);

// " (did you mean 'x'?)" for the name of `names` nearest to `wanted` by edit distance, if one
// is near; " (the file holds no variable)" when names is empty; else "".
std::string ClosestNameHint(const std::string& wanted, const std::vector<std::string>& names);

// `text` with control characters replaced by '?', at most 200 bytes (for messages).
std::string PrintableText(const std::string& text);

// Serial HDF5 is not thread-safe: every use of libhdf5 (also through matio's v7.3 reader) holds
// this lock.
std::mutex& Hdf5Lock();

// Turns off HDF5's automatic printing of its error stack (with Hdf5Lock() held).
void SilenceHdf5Errors();

}  // namespace wt
