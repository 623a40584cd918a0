#include "integration/modal_kernels.h"

#include <gtest/gtest.h>

#include <complex>
#include <random>
#include <vector>

namespace wt::modal_kernels {
namespace {

// Sums of 37 products of O(1) numbers: round-off of a few 1e-16, whatever the summation order
// the vectorised loop picks.
constexpr double kTolerance = 1e-13;

TEST(RealProjection, MatchesTheComplexDotProductsForEveryVectorCount) {
  const int modes = 37, rows = 5;  // odd: the two-row blocks and the tail row
  std::mt19937 gen(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  auto fill = [&](int n) {
    std::vector<double> v(n);
    for (double& x : v) x = uniform(gen);
    return v;
  };
  const std::vector<double> shape_re = fill(rows * modes), shape_im = fill(rows * modes);
  std::vector<std::vector<double>> re, im;
  for (int k = 0; k < 3; ++k) {
    re.push_back(fill(modes));
    im.push_back(fill(modes));
  }
  for (int count = 1; count <= 3; ++count) {
    std::vector<ComplexSpan> vectors;
    std::vector<std::vector<double>> out(count, std::vector<double>(rows, NAN));
    std::vector<double*> out_ptr;
    for (int k = 0; k < count; ++k) {
      vectors.push_back({re[k].data(), im[k].data()});
      out_ptr.push_back(out[k].data());
    }
    RealProjection(modes, rows, shape_re.data(), shape_im.data(), count, vectors.data(),
                   out_ptr.data());
    for (int k = 0; k < count; ++k)
      for (int r = 0; r < rows; ++r) {
        std::complex<double> sum = 0.0;
        for (int j = 0; j < modes; ++j)
          sum += std::complex<double>(shape_re[r * modes + j], shape_im[r * modes + j]) *
                 std::complex<double>(re[k][j], im[k][j]);
        EXPECT_NEAR(out[k][r], sum.real(), kTolerance) << "count " << count << " k " << k;
      }
  }
}

TEST(TrapezoidalUpdate, OneModeByHand) {
  // One mode, one load row: every output against its formula in modal_kernels.h.
  const std::complex<double> phi(0.3, -0.2), decay(0.9, 0.1), input(0.01, 0.02),
      lambda(-5.0, 300.0), state0(0.4, -0.7);
  const double weight = 2.0, force = 3.0;
  double shape_re = phi.real(), shape_im = phi.imag();
  double decay_re = decay.real(), decay_im = decay.imag(), input_re = input.real(),
         input_im = input.imag(), lambda_re = lambda.real(), lambda_im = lambda.imag();
  double state_re = state0.real(), state_im = state0.imag(), state_rate_re, state_rate_im, eta_re,
         eta_im, eta_rate_re, eta_rate_im, accel_re, accel_im;
  TrapezoidalUpdate(1, 1, &shape_re, &shape_im, &force, &decay_re, &decay_im, &input_re, &input_im,
                    &lambda_re, &lambda_im, &weight, &state_re, &state_im, &state_rate_re,
                    &state_rate_im, &eta_re, &eta_im, &eta_rate_re, &eta_rate_im, &accel_re,
                    &accel_im);
  const std::complex<double> g = phi * force, b = input * g, eta = state0 + b,
                             state = decay * eta + b;
  auto expect = [](double re, double im, std::complex<double> z) {
    EXPECT_NEAR(re, z.real(), 1e-12 * std::abs(z));
    EXPECT_NEAR(im, z.imag(), 1e-12 * std::abs(z));
  };
  expect(eta_re, eta_im, eta);
  expect(eta_rate_re, eta_rate_im, lambda * eta);
  expect(accel_re, accel_im, lambda * (lambda * eta + weight * g));
  expect(state_re, state_im, state);
  expect(state_rate_re, state_rate_im, lambda * state);
}

}  // namespace
}  // namespace wt::modal_kernels
