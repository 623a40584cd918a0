#include "integration/modal_kernels.h"

// GCC builds an x86-64-v3 (AVX2, FMA) clone and a baseline clone of each kernel and picks one
// when the program loads (function multi-versioning). "arch=haswell" would dispatch on the CPU
// model (Intel Haswell and later only) and leave AMD processors on the baseline clone; the
// helpers are always inlined so that they are compiled for the clone's target.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WT_KERNEL __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define WT_KERNEL
#endif

namespace wt::modal_kernels {

namespace {

// Rows in blocks of four: for each vector, eight independent sums (real and imaginary products
// apart), enough to hide the latency of the fused multiply-adds. The block (4 rows of `modes`,
// 14 kB at 225 modes) stays in L1 while the vectors pass over it, so each row is read from
// memory once per call.
template <int V>
[[gnu::always_inline]] inline void Project(int modes, int rows, const double* shape_re,
                                           const double* shape_im, const ComplexSpan* vectors,
                                           double* const* out) {
  int r = 0;
  for (; r + 4 <= rows; r += 4) {
    const double* a0 = shape_re + static_cast<long>(r) * modes;
    const double* b0 = shape_im + static_cast<long>(r) * modes;
    const double *a1 = a0 + modes, *a2 = a1 + modes, *a3 = a2 + modes;
    const double *b1 = b0 + modes, *b2 = b1 + modes, *b3 = b2 + modes;
    for (int k = 0; k < V; ++k) {
      const double* x = vectors[k].re;
      const double* y = vectors[k].im;
      double p0 = 0.0, p1 = 0.0, p2 = 0.0, p3 = 0.0, q0 = 0.0, q1 = 0.0, q2 = 0.0, q3 = 0.0;
#pragma omp simd reduction(+ : p0, p1, p2, p3, q0, q1, q2, q3)
      for (int j = 0; j < modes; ++j) {
        p0 += a0[j] * x[j];
        q0 += b0[j] * y[j];
        p1 += a1[j] * x[j];
        q1 += b1[j] * y[j];
        p2 += a2[j] * x[j];
        q2 += b2[j] * y[j];
        p3 += a3[j] * x[j];
        q3 += b3[j] * y[j];
      }
      out[k][r] = p0 - q0;
      out[k][r + 1] = p1 - q1;
      out[k][r + 2] = p2 - q2;
      out[k][r + 3] = p3 - q3;
    }
  }
  for (; r < rows; ++r) {
    const double* a = shape_re + static_cast<long>(r) * modes;
    const double* b = shape_im + static_cast<long>(r) * modes;
    for (int k = 0; k < V; ++k) {
      const double* x = vectors[k].re;
      const double* y = vectors[k].im;
      double p = 0.0, q = 0.0;
#pragma omp simd reduction(+ : p, q)
      for (int j = 0; j < modes; ++j) {
        p += a[j] * x[j];
        q += b[j] * y[j];
      }
      out[k][r] = p - q;
    }
  }
}

}  // namespace

WT_KERNEL void RealProjection(int modes, int rows, const double* shape_re, const double* shape_im,
                              int vector_count, const ComplexSpan* vectors, double* const* out) {
  switch (vector_count) {
    case 1:
      Project<1>(modes, rows, shape_re, shape_im, vectors, out);
      break;
    case 2:
      Project<2>(modes, rows, shape_re, shape_im, vectors, out);
      break;
    default:
      Project<3>(modes, rows, shape_re, shape_im, vectors, out);
      break;
  }
}

WT_KERNEL void TrapezoidalUpdate(
    int modes, int rows, const double* shape_re, const double* shape_im, const double* force,
    const double* decay_re, const double* decay_im, const double* input_re, const double* input_im,
    const double* lambda_re, const double* lambda_im, const double* weight, double* state_re,
    double* state_im, double* state_rate_re, double* state_rate_im, double* eta_re, double* eta_im,
    double* eta_rate_re, double* eta_rate_im, double* accel_re, double* accel_im) {
  // Modal loads g = Phi^T f, accumulated row by row into accel (used as scratch).
  for (int j = 0; j < modes; ++j) accel_re[j] = accel_im[j] = 0.0;
  for (int k = 0; k < rows; ++k) {
    const double fk = force[k];
    if (fk == 0.0) continue;
    const double* a = shape_re + static_cast<long>(k) * modes;
    const double* b = shape_im + static_cast<long>(k) * modes;
#pragma omp simd
    for (int j = 0; j < modes; ++j) {
      accel_re[j] += a[j] * fk;
      accel_im[j] += b[j] * fk;
    }
  }
#pragma omp simd
  for (int j = 0; j < modes; ++j) {
    const double gr = accel_re[j], gi = accel_im[j];
    const double lr = lambda_re[j], li = lambda_im[j];
    const double br = input_re[j] * gr - input_im[j] * gi;
    const double bi = input_re[j] * gi + input_im[j] * gr;
    const double er = state_re[j] + br, ei = state_im[j] + bi;
    eta_re[j] = er;
    eta_im[j] = ei;
    const double vr = lr * er - li * ei, vi = lr * ei + li * er;  // lambda eta
    eta_rate_re[j] = vr;
    eta_rate_im[j] = vi;
    const double rr = vr + weight[j] * gr, ri = vi + weight[j] * gi;  // eta'
    accel_re[j] = lr * rr - li * ri;
    accel_im[j] = lr * ri + li * rr;
    const double sr = decay_re[j] * er - decay_im[j] * ei + br;
    const double si = decay_re[j] * ei + decay_im[j] * er + bi;
    state_re[j] = sr;
    state_im[j] = si;
    state_rate_re[j] = lr * sr - li * si;
    state_rate_im[j] = lr * si + li * sr;
  }
}

}  // namespace wt::modal_kernels
