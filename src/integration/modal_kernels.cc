#include "integration/modal_kernels.h"

// GCC builds an AVX2/FMA clone and a baseline clone of each kernel and picks one when the
// program loads (function multi-versioning).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WT_KERNEL __attribute__((target_clones("arch=haswell", "default")))
#else
#define WT_KERNEL
#endif

namespace wt::modal_kernels {

WT_KERNEL void RealProjection(int modes, int rows, const double* shape_re, const double* shape_im,
                              const double* state_re, const double* state_im, double* out) {
  int r = 0;
  // Four rows at a time share the loads of the state.
  for (; r + 4 <= rows; r += 4) {
    const double* a0 = shape_re + static_cast<long>(r) * modes;
    const double* b0 = shape_im + static_cast<long>(r) * modes;
    const double *a1 = a0 + modes, *a2 = a1 + modes, *a3 = a2 + modes;
    const double *b1 = b0 + modes, *b2 = b1 + modes, *b3 = b2 + modes;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2, s3)
    for (int j = 0; j < modes; ++j) {
      const double x = state_re[j], y = state_im[j];
      s0 += a0[j] * x - b0[j] * y;
      s1 += a1[j] * x - b1[j] * y;
      s2 += a2[j] * x - b2[j] * y;
      s3 += a3[j] * x - b3[j] * y;
    }
    out[r] = s0;
    out[r + 1] = s1;
    out[r + 2] = s2;
    out[r + 3] = s3;
  }
  for (; r < rows; ++r) {
    const double* a = shape_re + static_cast<long>(r) * modes;
    const double* b = shape_im + static_cast<long>(r) * modes;
    double sum = 0.0;
#pragma omp simd reduction(+ : sum)
    for (int j = 0; j < modes; ++j) sum += a[j] * state_re[j] - b[j] * state_im[j];
    out[r] = sum;
  }
}

WT_KERNEL void TrapezoidalUpdate(int modes, int rows, const double* shape_re,
                                 const double* shape_im, const double* force,
                                 const double* decay_re, const double* decay_im,
                                 const double* input_re, const double* input_im,
                                 const double* lambda_re, const double* lambda_im,
                                 const double* weight, double* state_re, double* state_im,
                                 double* eta_re, double* eta_im, double* rate_re, double* rate_im) {
  // Modal loads g = Phi^T f, accumulated row by row into rate (used as scratch).
  for (int j = 0; j < modes; ++j) rate_re[j] = rate_im[j] = 0.0;
  for (int k = 0; k < rows; ++k) {
    const double fk = force[k];
    if (fk == 0.0) continue;
    const double* a = shape_re + static_cast<long>(k) * modes;
    const double* b = shape_im + static_cast<long>(k) * modes;
#pragma omp simd
    for (int j = 0; j < modes; ++j) {
      rate_re[j] += a[j] * fk;
      rate_im[j] += b[j] * fk;
    }
  }
#pragma omp simd
  for (int j = 0; j < modes; ++j) {
    const double gr = rate_re[j], gi = rate_im[j];
    const double br = input_re[j] * gr - input_im[j] * gi;
    const double bi = input_re[j] * gi + input_im[j] * gr;
    const double er = state_re[j] + br, ei = state_im[j] + bi;
    eta_re[j] = er;
    eta_im[j] = ei;
    rate_re[j] = lambda_re[j] * er - lambda_im[j] * ei + weight[j] * gr;
    rate_im[j] = lambda_re[j] * ei + lambda_im[j] * er + weight[j] * gi;
    state_re[j] = decay_re[j] * er - decay_im[j] * ei + br;
    state_im[j] = decay_re[j] * ei + decay_im[j] * er + bi;
  }
}

}  // namespace wt::modal_kernels
