#include "integration/modal_kernels.h"

#include "base/errors.h"

// GCC builds x86-64-v4 (AVX-512), x86-64-v3 (AVX2, FMA) and baseline clones of each kernel and
// picks one when the program loads (function multi-versioning). "arch=haswell" would dispatch
// on the CPU model (Intel Haswell and later only) and leave AMD processors on the baseline
// clone; the helpers are always inlined so that they are compiled for the clone's target.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define WT_KERNEL __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define WT_KERNEL
#endif

namespace wt::modal_kernels {

namespace {

// Rows in blocks of four, every vector in the same pass over the modes: each loaded (re, im)
// pair of a shape serves all V vectors, so the loop is bound by the arithmetic, not the loads.
// One sum per (row, vector) of Re(a x) = a_re x_re - a_im x_im; the 4 V independent sums hide
// the latency.
template <int V>
[[gnu::always_inline]] inline void Project(int modes, int rows, const double* shape_re,
                                           const double* shape_im, const ComplexSpan* vectors,
                                           double* const* out) {
  const double* x0 = vectors[0].re;
  const double* y0 = vectors[0].im;
  const double* x1 = vectors[V > 1 ? 1 : 0].re;
  const double* y1 = vectors[V > 1 ? 1 : 0].im;
  const double* x2 = vectors[V > 2 ? 2 : 0].re;
  const double* y2 = vectors[V > 2 ? 2 : 0].im;
  int r = 0;
  for (; r + 4 <= rows; r += 4) {
    const double* a0 = shape_re + static_cast<long>(r) * modes;
    const double* b0 = shape_im + static_cast<long>(r) * modes;
    const double *a1 = a0 + modes, *a2 = a1 + modes, *a3 = a2 + modes;
    const double *b1 = b0 + modes, *b2 = b1 + modes, *b3 = b2 + modes;
    double s00 = 0.0, s01 = 0.0, s02 = 0.0, s03 = 0.0;  // s<vector><row>
    double s10 = 0.0, s11 = 0.0, s12 = 0.0, s13 = 0.0;
    double s20 = 0.0, s21 = 0.0, s22 = 0.0, s23 = 0.0;
#pragma omp simd reduction(+ : s00, s01, s02, s03, s10, s11, s12, s13, s20, s21, s22, s23)
    for (int j = 0; j < modes; ++j) {
      s00 += a0[j] * x0[j] - b0[j] * y0[j];
      s01 += a1[j] * x0[j] - b1[j] * y0[j];
      s02 += a2[j] * x0[j] - b2[j] * y0[j];
      s03 += a3[j] * x0[j] - b3[j] * y0[j];
      if constexpr (V > 1) {
        s10 += a0[j] * x1[j] - b0[j] * y1[j];
        s11 += a1[j] * x1[j] - b1[j] * y1[j];
        s12 += a2[j] * x1[j] - b2[j] * y1[j];
        s13 += a3[j] * x1[j] - b3[j] * y1[j];
      }
      if constexpr (V > 2) {
        s20 += a0[j] * x2[j] - b0[j] * y2[j];
        s21 += a1[j] * x2[j] - b1[j] * y2[j];
        s22 += a2[j] * x2[j] - b2[j] * y2[j];
        s23 += a3[j] * x2[j] - b3[j] * y2[j];
      }
    }
    const double sums[3][4] = {{s00, s01, s02, s03}, {s10, s11, s12, s13}, {s20, s21, s22, s23}};
    for (int k = 0; k < V; ++k)
      for (int i = 0; i < 4; ++i) out[k][r + i] = sums[k][i];
  }
  for (; r < rows; ++r) {
    const double* a = shape_re + static_cast<long>(r) * modes;
    const double* b = shape_im + static_cast<long>(r) * modes;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
#pragma omp simd reduction(+ : s0, s1, s2)
    for (int j = 0; j < modes; ++j) {
      s0 += a[j] * x0[j] - b[j] * y0[j];
      if constexpr (V > 1) s1 += a[j] * x1[j] - b[j] * y1[j];
      if constexpr (V > 2) s2 += a[j] * x2[j] - b[j] * y2[j];
    }
    const double sums[3] = {s0, s1, s2};
    for (int k = 0; k < V; ++k) out[k][r] = sums[k];
  }
}

}  // namespace

WT_KERNEL void RealProjection(int modes, int rows, const double* shape_re, const double* shape_im,
                              int vector_count, const ComplexSpan* vectors, double* const* out) {
  WT_CHECK(vector_count >= 1 && vector_count <= 3, "RealProjection: 1 to 3 vectors");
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
  // Modal loads g = Phi^T f over the loaded rows, four rows a pass, accumulated into accel
  // (used as scratch).
  WT_CHECK(rows <= kMaxUpdateRows, "TrapezoidalUpdate: more load rows than kMaxUpdateRows");
  int loaded[kMaxUpdateRows];
  int n = 0;
  for (int k = 0; k < rows; ++k)
    if (force[k] != 0.0) loaded[n++] = k;
  for (int j = 0; j < modes; ++j) accel_re[j] = accel_im[j] = 0.0;
  int i = 0;
  for (; i + 4 <= n; i += 4) {
    const double f0 = force[loaded[i]], f1 = force[loaded[i + 1]], f2 = force[loaded[i + 2]],
                 f3 = force[loaded[i + 3]];
    const double* a0 = shape_re + static_cast<long>(loaded[i]) * modes;
    const double* a1 = shape_re + static_cast<long>(loaded[i + 1]) * modes;
    const double* a2 = shape_re + static_cast<long>(loaded[i + 2]) * modes;
    const double* a3 = shape_re + static_cast<long>(loaded[i + 3]) * modes;
    const double* b0 = shape_im + static_cast<long>(loaded[i]) * modes;
    const double* b1 = shape_im + static_cast<long>(loaded[i + 1]) * modes;
    const double* b2 = shape_im + static_cast<long>(loaded[i + 2]) * modes;
    const double* b3 = shape_im + static_cast<long>(loaded[i + 3]) * modes;
#pragma omp simd
    for (int j = 0; j < modes; ++j) {
      accel_re[j] += a0[j] * f0 + a1[j] * f1 + a2[j] * f2 + a3[j] * f3;
      accel_im[j] += b0[j] * f0 + b1[j] * f1 + b2[j] * f2 + b3[j] * f3;
    }
  }
  for (; i < n; ++i) {
    const double f = force[loaded[i]];
    const double* a = shape_re + static_cast<long>(loaded[i]) * modes;
    const double* b = shape_im + static_cast<long>(loaded[i]) * modes;
#pragma omp simd
    for (int j = 0; j < modes; ++j) {
      accel_re[j] += a[j] * f;
      accel_im[j] += b[j] * f;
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
