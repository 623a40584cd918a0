#include "study/sampling.h"

#include <boost/random/sobol.hpp>
#include <cmath>
#include <cstddef>
#include <random>
#include <stdexcept>
#include <string>

namespace wt {
namespace {

// Uniform integer in [0, range) from raw 64-bit draws, unbiased by rejection; unlike
// std::uniform_int_distribution, the same on every standard library.
uint64_t UniformBelow(std::mt19937_64& rng, uint64_t range) {
  const uint64_t threshold = (0 - range) % range;  // 2^64 mod range draws are rejected
  uint64_t draw = rng();
  while (draw < threshold) draw = rng();
  return draw % range;
}

// Uniform in (0, 1): the top 52 bits of a draw at the centres of their 2^52 cells.
double UniformOpen(std::mt19937_64& rng) {
  return (static_cast<double>(rng() >> 12) + 0.5) * 0x1p-52;
}

// SplitMix64's finaliser (Steele, Lea and Flood 2014): decorrelates nearby seeds.
uint64_t Mix64(uint64_t x) {
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

uint32_t ReverseBits(uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0f0f0f0fu) | ((x & 0x0f0f0f0fu) << 4);
  x = ((x >> 8) & 0x00ff00ffu) | ((x & 0x00ff00ffu) << 8);
  return (x >> 16) | (x << 16);
}

// Burley 2020 (JCGT 9(4)): on the bit-reversed value, adding the seed and each x ^= x * c (c even)
// flip bit k by a function of bits 0..k-1 only (the carry; x * c = (x * c/2) << 1). Bit k of
// the reversed value is binary digit k + 1 of the coordinate, so each digit is flipped by a
// function of the digits before it: a nested uniform (Owen) scramble, which keeps every
// elementary interval's count. The constants are Burley's improved Laine-Karras multipliers.
uint32_t OwenScramble(uint32_t coordinate, uint32_t seed) {
  uint32_t x = ReverseBits(coordinate);
  x += seed;
  x ^= x * 0x6c50b47cu;
  x ^= x * 0xb82f1e52u;
  x ^= x * 0xc7afe638u;
  x ^= x * 0x8d22f6e6u;
  return ReverseBits(x);
}

void CheckSize(const char* function, int n, int d) {
  if (n < 1) throw std::invalid_argument(std::string(function) + ": n must be >= 1");
  if (d < 1) throw std::invalid_argument(std::string(function) + ": d must be >= 1");
}

}  // namespace

std::vector<double> LatinHypercube(int n, int d, uint64_t seed) {
  CheckSize("LatinHypercube", n, d);
  std::mt19937_64 rng(seed);
  const auto rows = static_cast<size_t>(n), cols = static_cast<size_t>(d);
  std::vector<double> points(rows * cols);
  std::vector<int> strata(rows);
  for (size_t j = 0; j < cols; ++j) {
    for (size_t k = 0; k < rows; ++k) strata[k] = static_cast<int>(k);
    for (size_t k = rows - 1; k > 0; --k) {  // Fisher-Yates
      std::swap(strata[k], strata[UniformBelow(rng, k + 1)]);
    }
    for (size_t k = 0; k < rows; ++k) {
      const double stratum = strata[k];
      double value = (stratum + UniformOpen(rng)) / n;
      // Round-off must not carry a value out of its stratum (floor(value * n) == stratum).
      while (value * n >= stratum + 1) value = std::nextafter(value, 0.0);
      while (value * n < stratum) value = std::nextafter(value, 1.0);
      points[k * cols + j] = value;
    }
  }
  return points;
}

std::vector<double> ScrambledSobol(int n, int d, uint64_t seed) {
  CheckSize("ScrambledSobol", n, d);
  using SobolTable = boost::random::default_sobol_table;
  if (d > static_cast<int>(SobolTable::max_dimension)) {
    throw std::invalid_argument(
        "ScrambledSobol: d must be <= " + std::to_string(SobolTable::max_dimension) +
        " (Boost's Joe-Kuo table)");
  }
  const auto rows = static_cast<size_t>(n), cols = static_cast<size_t>(d);
  std::vector<uint32_t> dimension_seeds(cols);
  for (size_t j = 0; j < cols; ++j) {
    dimension_seeds[j] = static_cast<uint32_t>(Mix64(Mix64(seed) + j) >> 32);
  }
  // 32-bit coordinates: n < 2^31 points never exhaust them, and the Owen scramble randomises
  // the digits below log2(n) too, so the 2^-32 grid is the resolution of the design.
  // Boost's engine starts at the sequence's second point (in Gray-code order); the first is
  // the origin. With it, the first 2^m points are the full (t, m, s)-net.
  boost::random::sobol_engine<uint32_t, 32> sobol(cols);
  std::vector<double> points(rows * cols);
  for (size_t k = 0; k < rows; ++k) {
    for (size_t j = 0; j < cols; ++j) {
      const uint32_t unscrambled = k == 0 ? 0u : sobol();
      const uint32_t digits = OwenScramble(unscrambled, dimension_seeds[j]);
      // The centre of the cell: strictly inside (0, 1), exact in a double.
      points[k * cols + j] = (static_cast<double>(digits) + 0.5) * 0x1p-32;
    }
  }
  return points;
}

}  // namespace wt
