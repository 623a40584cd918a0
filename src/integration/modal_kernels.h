// The per-mode loops of the modal solver, on structure-of-arrays data (real and imaginary parts
// in separate arrays, row-major rows of length `modes`). They know nothing of the physics. They
// are compiled for AVX2/FMA with a portable fallback chosen at load time.
#pragma once

namespace wt::modal_kernels {

// out[r] = sum_j Re(shape[r][j] * state[j]) for r < rows.
void RealProjection(int modes, int rows, const double* shape_re, const double* shape_im,
                    const double* state_re, const double* state_im, double* out);

// With g_j = sum_k shape[k][j] force[k] (k < rows) and b_j = input_j g_j:
//   eta_j = state_j + b_j                     (the state at the end of the step)
//   rate_j = lambda_j eta_j + weight_j g_j    (its time derivative)
//   state_j = decay_j eta_j + b_j             (the predictor of the next step)
void TrapezoidalUpdate(int modes, int rows, const double* shape_re, const double* shape_im,
                       const double* force, const double* decay_re, const double* decay_im,
                       const double* input_re, const double* input_im, const double* lambda_re,
                       const double* lambda_im, const double* weight, double* state_re,
                       double* state_im, double* eta_re, double* eta_im, double* rate_re,
                       double* rate_im);

}  // namespace wt::modal_kernels
