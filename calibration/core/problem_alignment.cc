// CalibrationProblem::AlignOffsets (problem.h): the offsets that overlay the energy envelopes
// of core/alignment.h, at a point's model parameters.
#include <algorithm>
#include <cmath>

#include "core/alignment.h"
#include "core/problem.h"

namespace wt::calib {

std::vector<OffsetAlignment> CalibrationProblem::AlignOffsets(std::span<const double> u,
                                                              double envelope_hz,
                                                              std::string* error) const {
  std::vector<OffsetAlignment> result;
  const std::shared_ptr<const ModelOutputs> model = RunModel(ModelValues(u));
  if (!model->ok) {
    if (error) *error = model->error;
    return result;
  }
  const double model_step = base_case_.simulation.time_step;
  for (size_t k = 0; k < channels_.size(); ++k) {
    const ChannelData& c = channels_[k];
    if (c.offset_index < 0 || !c.map->align_offset) continue;
    const ParameterInfo& p = parameters_[c.offset_index];
    const std::vector<double> model_envelope =
        EnergyEnvelope(model->channel[k], 1.0 / model_step, envelope_hz);
    const std::vector<double> measured_envelope = EnergyEnvelope(c.values, c.rate_hz, envelope_hz);
    const double step = std::min(model_step, 1.0 / c.rate_hz);
    const EnvelopeAlignment a = AlignEnvelopes(
        model->time, model_envelope, c.time, measured_envelope, ToPhysical(c.offset_index, p.lower),
        ToPhysical(c.offset_index, p.upper), step);
    OffsetAlignment out;
    out.parameter = c.offset_index;
    out.name = p.name;
    out.from = ToPhysical(c.offset_index, u[c.offset_index]);
    out.offset = std::isfinite(a.correlation) ? a.offset : out.from;
    out.correlation = a.correlation;
    result.push_back(out);
  }
  return result;
}

}  // namespace wt::calib
