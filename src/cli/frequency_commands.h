// The frequency-domain commands: `wheeltrack receptance` (the linear track's FRF and decay
// rate, src/frequency/) and `wheeltrack hammer` (a simulated hammer test in the time domain,
// processed into an H1 FRF). Thin wrappers over the library, like commands.h.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "frequency/frequency_response.h"

namespace wt {

struct ReceptanceOptions {
  std::string case_file;
  std::vector<std::string> overrides;   // --set key=value
  std::string excite;                   // track point (frequency/track_point.h)
  std::vector<std::string> respond;     // track points; default: the excitation point
  double from_hz = 10.0;                // Hz
  double to_hz = 5000.0;                // Hz
  int points = 400;                     // frequencies
  std::string spacing = "log";          // log | linear
  std::string quantity = "receptance";  // receptance | mobility | accelerance
  bool decay_rate = false;              // also write decay_rate.csv (EN 15461)
  std::vector<double> decay_positions;  // m from the excitation; default: EN 15461's
  int threads = 0;                      // frequencies solved in parallel; 0 = every core
  std::string out;                      // folder; default runs/<case name>-receptance
  bool overwrite = false;
  bool force_delete = false;
  bool quiet = false;
};
int RunReceptance(const ReceptanceOptions& options);

// The option names a frequency grid's errors give (the CLI's; the Python module's arguments).
struct FrequencyGridNames {
  const char* from = "--from";
  const char* to = "--to";
  const char* points = "--points";
  const char* spacing = "--spacing";
};
// `points` frequencies (Hz) from from_hz to to_hz, "log" or "linear" spaced, the last exactly
// to_hz. Throws InputError naming the option.
std::vector<double> FrequencyGrid(double from_hz, double to_hz, int points,
                                  const std::string& spacing, const FrequencyGridNames& names = {});
// The receptances (m/N; rows: frequencies, columns: `read`) to a unit force at `force`, solved
// in chunks with a Ctrl-C check between them (throws Interrupted).
Eigen::MatrixXcd SolveInChunks(const TrackFrequencyResponse& response, const PointWeights& force,
                               const std::vector<PointWeights>& read,
                               const std::vector<double>& frequencies, int threads);

struct HammerOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  std::string at;                    // track point hit by the hammer
  std::vector<std::string> respond;  // track points; default: the hit point
  double peak_force_n = 1000.0;      // N, half-sine peak
  double pulse_s = 0.5e-3;           // s, half-sine duration
  double record_s = 1.0;             // s, recorded time after the hit
  double from_hz = 10.0;             // Hz, lowest frequency of the written FRF
  double to_hz = 0.0;                // Hz, highest; 0 = auto: min(1 / pulse, Nyquist), below
                                     //   the half-sine spectrum's first zero 1.5 / pulse
  double exponential_end = 1.0;  // response window's value at the record end, [1e-6, 1]; 1 = none
  std::string out;               // folder; default runs/<case name>-hammer
  bool overwrite = false;
  bool force_delete = false;
  bool quiet = false;
};
int RunHammer(const HammerOptions& options);

}  // namespace wt
