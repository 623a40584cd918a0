#include "io/measured_vector.h"

#include <hdf5.h>

#include <algorithm>

#include "base/errors.h"
#include "base/format.h"

namespace wt {
namespace {

std::string DimsText(const std::vector<size_t>& dims) {
  std::string text;
  for (size_t d : dims) text += (text.empty() ? "" : "x") + std::to_string(d);
  return text;
}

}  // namespace

size_t CheckVectorShape(const std::string& file, const std::string& name,
                        const std::vector<size_t>& dims, size_t max_samples) {
  if (dims.empty()) throw InputError(file, name, "a scalar, expected a vector of samples");
  size_t count = 1, long_dims = 0;
  for (size_t d : dims) {
    if (d == 0) throw InputError(file, name, "empty (" + DimsText(dims) + ")");
    if (d > 1) ++long_dims;
    count = d > max_samples ? max_samples + 1 : std::min(count * d, max_samples + 1);
  }
  if (long_dims > 1)
    throw InputError(file, name, "a " + DimsText(dims) + " array, expected a vector (1xN or Nx1)");
  if (count == 1) throw InputError(file, name, "a single value, expected a vector of samples");
  if (count > max_samples)
    throw InputError(file, name,
                     "more than " + std::to_string(max_samples) + " samples (the limit)");
  return count;
}

std::string ClosestNameHint(const std::string& wanted, const std::vector<std::string>& names) {
  if (names.empty()) return " (the file holds no variable)";
  const std::string* best = nullptr;
  size_t best_distance = 0;
  for (const std::string& n : names) {
    const size_t d = EditDistance(wanted, n);
    if (!best || d < best_distance) best = &n, best_distance = d;
  }
  // Near: at most a third of the longer name differs.
  if (best_distance * 3 > std::max(wanted.size(), best->size())) return "";
  return " (did you mean '" + PrintableText(*best) + "'?)";
}

std::string PrintableText(const std::string& text) {
  std::string out = text.substr(0, 200);
  for (char& c : out)
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
  return out;
}

std::mutex& Hdf5Lock() {
  static std::mutex lock;
  return lock;
}

void SilenceHdf5Errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

}  // namespace wt
