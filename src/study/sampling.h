// Space-filling designs on the unit hypercube: a Latin hypercube and a scrambled Sobol
// sequence. Row-major n x d matrices of points in the open interval (0, 1), reproducible from
// the seed on every platform with the same standard library.
#pragma once

#include <cstdint>
#include <vector>

namespace wt {

// n points, d coordinates (row-major, n * d values). Each coordinate takes each of the n
// strata [k/n, (k+1)/n) exactly once, at a uniform position within it (McKay, Beckman and
// Conover 1979); the columns' permutations are independent (std::mt19937_64 from the seed).
// Throws std::invalid_argument unless n >= 1 and d >= 1.
std::vector<double> LatinHypercube(int n, int d, uint64_t seed);

// The first n points of the Sobol sequence in d dimensions (Joe and Kuo direction numbers,
// Boost.Random, in its Gray-code order, starting at the origin), Owen-scrambled (nested
// uniform scrambling, hashed as in Burley 2020, JCGT 9(4)) with an independent scramble per
// dimension drawn from the seed. Keeps the (t, m, s)-net property of the unscrambled sequence:
// for n = 2^m, each coordinate takes each of the n strata exactly once, and the first two
// coordinates are a (0, m, 2)-net. Values are the centres of a 2^-32 grid. Throws
// std::invalid_argument unless n >= 1 and 1 <= d <= 3667 (Boost's table).
std::vector<double> ScrambledSobol(int n, int d, uint64_t seed);

}  // namespace wt
