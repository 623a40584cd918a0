#include "integration/modal_kernels.h"

#include <gtest/gtest.h>

#include <complex>
#include <random>
#include <vector>

namespace wt::modal_kernels {
namespace {

// Sums of 37 products of O(1) numbers: round-off of a few 1e-16, whatever the summation order
// the vectorised loop picks.
constexpr double kKernelTolerance = 1e-13;

// Uniform random numbers in [-1, 1) from a fixed seed.
class RandomFill {
 public:
  explicit RandomFill(unsigned seed) : generator_(seed) {}
  std::vector<double> operator()(int n) {
    std::vector<double> v(n);
    for (double& x : v) x = uniform_(generator_);
    return v;
  }

 private:
  std::mt19937 generator_;
  std::uniform_real_distribution<double> uniform_{-1.0, 1.0};
};

TEST(RealProjection, MatchesTheComplexDotProductsForEveryVectorCount) {
  const int modes = 37, rows = 7;  // a four-row block and three tail rows; 37: a vector tail
  RandomFill fill(7);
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
        EXPECT_NEAR(out[k][r], sum.real(), kKernelTolerance) << "count " << count << " k " << k;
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

TEST(TrapezoidalUpdate, ManyRowsMatchTheComplexFormulas) {
  // 37 modes and 11 load rows, two of them unloaded: the four-row passes, the tail rows and the
  // skipped rows against the formulas of modal_kernels.h in complex arithmetic.
  const int modes = 37, rows = 11;
  RandomFill fill(11);
  const std::vector<double> shape_re = fill(rows * modes), shape_im = fill(rows * modes);
  std::vector<double> force = fill(rows);
  force[2] = force[7] = 0.0;
  const std::vector<double> decay_re = fill(modes), decay_im = fill(modes), input_re = fill(modes),
                            input_im = fill(modes), lambda_re = fill(modes),
                            lambda_im = fill(modes), weight = fill(modes);
  std::vector<double> state_re = fill(modes), state_im = fill(modes);
  const std::vector<double> state0_re = state_re, state0_im = state_im;
  std::vector<double> state_rate_re(modes), state_rate_im(modes), eta_re(modes), eta_im(modes),
      eta_rate_re(modes), eta_rate_im(modes), accel_re(modes), accel_im(modes);
  TrapezoidalUpdate(modes, rows, shape_re.data(), shape_im.data(), force.data(), decay_re.data(),
                    decay_im.data(), input_re.data(), input_im.data(), lambda_re.data(),
                    lambda_im.data(), weight.data(), state_re.data(), state_im.data(),
                    state_rate_re.data(), state_rate_im.data(), eta_re.data(), eta_im.data(),
                    eta_rate_re.data(), eta_rate_im.data(), accel_re.data(), accel_im.data());
  using C = std::complex<double>;
  for (int j = 0; j < modes; ++j) {
    C g = 0.0;
    for (int k = 0; k < rows; ++k)
      g += C(shape_re[k * modes + j], shape_im[k * modes + j]) * force[k];
    const C lambda(lambda_re[j], lambda_im[j]), b = C(input_re[j], input_im[j]) * g,
                                                eta = C(state0_re[j], state0_im[j]) + b,
                                                state = C(decay_re[j], decay_im[j]) * eta + b;
    auto expect = [&](double re, double im, C z, const char* what) {
      EXPECT_NEAR(re, z.real(), kKernelTolerance) << what << " mode " << j;
      EXPECT_NEAR(im, z.imag(), kKernelTolerance) << what << " mode " << j;
    };
    expect(eta_re[j], eta_im[j], eta, "eta");
    expect(eta_rate_re[j], eta_rate_im[j], lambda * eta, "eta_rate");
    expect(accel_re[j], accel_im[j], lambda * (lambda * eta + weight[j] * g), "accel");
    expect(state_re[j], state_im[j], state, "state");
    expect(state_rate_re[j], state_rate_im[j], lambda * state, "state_rate");
  }
}

}  // namespace
}  // namespace wt::modal_kernels
