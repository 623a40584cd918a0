// Time alignment of a measured channel against the model's, before any fitting: the offset
// that best overlays their energy envelopes. docs/calibration.md, "The strategy".
//
// The envelope of a sampled signal x is e = LP_fe((x - trend)^2): the least-squares straight
// line removed (the static deflection and a slow drift), squared, and low-passed at the envelope
// cut-off fe with the zero-phase Butterworth of post/filters.h. The ringing after an impact
// (1-5 kHz) becomes one bump per impact, so the overlay has a single broad peak per event
// instead of one per period of the ringing, and an amplitude or a damping that is off moves
// the bump's height, not its place. The overlay score is the Pearson correlation of the
// measured envelope with the model's, shifted by the offset (model time = measured time +
// offset), over all measured samples (the model record's end values held beyond it): a gain
// and a noise floor do not change it.
#pragma once

#include <cmath>
#include <span>
#include <vector>

namespace wt::calib {

// e = LP((x - trend)^2) at envelope_hz for a signal sampled at sample_rate_hz (uniform).
// envelope_hz is capped at 0.45 sample_rate_hz; a record of fewer than 3 samples is returned as
// zeros. Throws InputError (post/filters.h) for a non-positive rate or cut-off.
std::vector<double> EnergyEnvelope(std::span<const double> signal, double sample_rate_hz,
                                   double envelope_hz);

struct EnvelopeAlignment {
  double offset = 0.0;       // s: model time = measured time + offset
  double correlation = NAN;  // Pearson correlation of the envelopes at that offset (-1..1)
  int candidates = 0;        // offsets tried on the grid
};

// The offset in [lower, upper] that maximises the correlation of measured_envelope(t) with
// model_envelope(t + offset): a grid of spacing `step` (s, > 0; the bounds are always tried)
// refined by a parabola through the best grid point and its neighbours (clamped to the
// bounds). Model times strictly increasing; measured times in any order. A constant envelope
// on either side has no defined correlation: offset = the clamp of 0 into the bounds,
// correlation NaN.
EnvelopeAlignment AlignEnvelopes(std::span<const double> model_time,
                                 std::span<const double> model_envelope,
                                 std::span<const double> measured_time,
                                 std::span<const double> measured_envelope, double lower,
                                 double upper, double step);

}  // namespace wt::calib
