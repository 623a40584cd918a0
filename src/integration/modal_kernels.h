// The per-mode loops of the modal solver, on structure-of-arrays data (real and imaginary parts
// in separate arrays, row-major rows of length `modes`). They know nothing of the physics. They
// are compiled for AVX-512 and AVX2/FMA with a portable fallback chosen at load time.
#pragma once

namespace wt::modal_kernels {

// A complex vector of length `modes` as two arrays.
struct ComplexSpan {
  const double* re;
  const double* im;
};

// out[k][r] = sum_j Re(shape[r][j] * vector_k[j]) for r < rows and k < vector_count (1 to 3):
// one pass over the rows serves every vector, so the rows are read from memory once.
void RealProjection(int modes, int rows, const double* shape_re, const double* shape_im,
                    int vector_count, const ComplexSpan* vectors, double* const* out);

// Most load rows TrapezoidalUpdate takes (the contact's local DOFs).
inline constexpr int kMaxUpdateRows = 96;

// With g_j = sum_k shape[k][j] force[k] (k < rows <= kMaxUpdateRows) and b_j = input_j g_j:
//   eta_j = state_j + b_j                          (the state at the end of the step)
//   eta_rate_j = lambda_j eta_j                    (what gives the velocity)
//   accel_j = lambda_j (lambda_j eta_j + weight_j g_j)  (the acceleration: lambda eta')
//   state_j = decay_j eta_j + b_j                  (the predictor of the next step)
//   state_rate_j = lambda_j state_j
void TrapezoidalUpdate(int modes, int rows, const double* shape_re, const double* shape_im,
                       const double* force, const double* decay_re, const double* decay_im,
                       const double* input_re, const double* input_im, const double* lambda_re,
                       const double* lambda_im, const double* weight, double* state_re,
                       double* state_im, double* state_rate_re, double* state_rate_im,
                       double* eta_re, double* eta_im, double* eta_rate_re, double* eta_rate_im,
                       double* accel_re, double* accel_im);

}  // namespace wt::modal_kernels
