// Signal post-processing: zero-phase Butterworth low-pass and linear resampling.
#pragma once

#include <span>
#include <string>
#include <vector>

namespace wt {

// Zero-phase Butterworth low-pass.
//
// Design: a digital Butterworth of `order` (even, 2..8) from the analog prototype by the
// bilinear transform with the cutoff pre-warped (wc = 2 fs tan(pi fc / fs)), so the one-pass
// magnitude is exactly 1/sqrt(2) at `cutoff_hz`. It runs as order/2 cascaded second-order
// sections, forward then backward (filtfilt): zero phase, magnitude |H|^2 (-6.02 dB at the
// cutoff). Each section is a trapezoidal state-variable filter: the same transfer function as
// the direct-form bilinear biquad, but accurate at low fc / fs and with a DC gain of exactly 1.
//
// Edges: the signal is extended at both ends by odd-symmetric padding about the end samples,
// x[-k] = 2 x[0] - x[k] (scipy filtfilt padtype='odd'), and each pass starts from the
// filter's steady state for its first padded sample (as scipy's lfilter_zi). The pad is
// padlen = max(3 (order + 1), ceil(20 fs / (2 pi fc sin(pi / (2 order))))) samples, capped at
// size - 1: long enough for the start-up transient of the least damped pole pair to decay by
// e^-20, much longer than scipy's default 3 (order + 1). A constant passes bit for bit,
// edges included; a ramp to < 1e-9 of its rise per cutoff period unless the pad is capped by
// a short record (see the tests).
//
// Throws InputError("case", key, ...) when cutoff_hz <= 0, cutoff_hz >= sample_rate_hz / 2,
// sample_rate_hz <= 0 or order is not even in 2..8.
std::vector<double> LowPassZeroPhase(std::span<const double> signal, double sample_rate_hz,
                                     double cutoff_hz, int order = 4,
                                     const std::string& key = "cutoff");

// Magnitude |H(e^{j 2 pi f / fs})| of the single (one-pass) digital filter that
// LowPassZeroPhase runs, from its sections' transfer function (periodic in f with period fs).
// For tests and docs. Throws InputError("case", "cutoff", ...) on the same bad arguments as
// LowPassZeroPhase.
double ButterworthMagnitude(double f_hz, double sample_rate_hz, double cutoff_hz, int order);

// Linear interpolation of value(time) at each query time; `time` strictly increasing
// (uniform or not), queries in any order. Outside [time.front(), time.back()] the end values
// are held. Mismatched lengths, an empty record or unsorted time are internal misuse
// (WT_CHECK).
std::vector<double> ResampleLinear(std::span<const double> time, std::span<const double> value,
                                   std::span<const double> query_time);

}  // namespace wt
