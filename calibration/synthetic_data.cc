#include "calibration/synthetic_data.h"

#include <cmath>
#include <random>
#include <sstream>

#include "core/simulation.h"

namespace tdb::calibration {
namespace {

// Standard normals by Box-Muller from std::mt19937 (fully specified by the standard, unlike
// std::normal_distribution).
class GaussianSource {
 public:
  explicit GaussianSource(std::uint32_t seed) : engine_(seed) {}
  double Next() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = (static_cast<double>(engine_()) + 0.5) / 4294967296.0;  // (0, 1)
    const double u2 = (static_cast<double>(engine_()) + 0.5) / 4294967296.0;
    const double radius = std::sqrt(-2.0 * std::log(u1));
    spare_ = radius * std::sin(2.0 * kPi * u2);
    has_spare_ = true;
    return radius * std::cos(2.0 * kPi * u2);
  }

 private:
  std::mt19937 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

}  // namespace

bool SyntheticDropOptions::IsValid(std::string* why) const {
  std::ostringstream out;
  if (!(sample_rate > 0) || !std::isfinite(sample_rate))
    out << "sample_rate " << sample_rate << " Hz must be > 0";
  else if (!(t_begin >= 0) || !std::isfinite(t_begin))
    out << "t_begin " << t_begin << " s must be >= 0";
  else if (!(t_end > t_begin))
    out << "t_end " << t_end << " s must be > t_begin " << t_begin << " s";
  else if (!std::isfinite(trigger_delay))
    out << "trigger_delay " << trigger_delay << " s is not finite";
  else if (channels.empty())
    out << "no channels to sample";
  for (std::size_t k = 0; k < channels.size() && out.tellp() == 0; ++k) {
    if (channels[k].name.empty())
      out << "channels[" << k << "] has no name";
    else if (!(channels[k].noise_sigma >= 0) || !std::isfinite(channels[k].noise_sigma))
      out << "channels[" << k << "] '" << channels[k].name << "': noise_sigma " << channels[k].noise_sigma
          << " must be >= 0";
    else if (!std::isfinite(channels[k].bias))
      out << "channels[" << k << "] '" << channels[k].name << "': bias " << channels[k].bias
          << " is not finite";
    else if (!(channels[k].gain > 0) || !std::isfinite(channels[k].gain))
      out << "channels[" << k << "] '" << channels[k].name << "': gain " << channels[k].gain << " must be > 0";
  }
  if (out.tellp() == 0) return true;
  if (why) *why = out.str();
  return false;
}

SyntheticDropResult GenerateSyntheticDrop(const ModelParameters& truth, const SimulationOptions& options,
                                          const SyntheticDropOptions& synthetic) {
  SyntheticDropResult result;
  std::string why;
  if (!synthetic.IsValid(&why)) {
    result.message = why;
    return result;
  }
  const SimulationResult simulation = Simulate(truth, options);
  if (!simulation.ok()) {
    result.message = std::string("simulation ") + SimulationStatusName(simulation.status) + ": " + simulation.message;
    return result;
  }
  result.drop.options = options;
  const std::vector<double>& t = simulation.series.Values("t");
  // sample times t_begin + k / rate up to t_end (within the simulated run, read trigger_delay later)
  const double end = std::min(synthetic.t_end, t.back() - std::max(synthetic.trigger_delay, 0.0));
  std::vector<double> times;
  for (long k = 0;; ++k) {
    const double time = synthetic.t_begin + static_cast<double>(k) / synthetic.sample_rate;
    if (time > end + 1e-9 / synthetic.sample_rate) break;
    times.push_back(time);
  }
  if (times.empty()) {
    result.message = "no sample time in [" + std::to_string(synthetic.t_begin) + ", " + std::to_string(end) + "] s";
    return result;
  }
  GaussianSource noise(synthetic.seed);
  for (const SyntheticChannel& spec : synthetic.channels) {
    const Channel* channel = simulation.series.Find(spec.name);
    if (!channel) {
      result.message = "'" + spec.name + "' is not a simulated channel";
      return result;
    }
    MeasuredChannel clean{spec.name, times, {}}, noisy{spec.name, times, {}};
    for (double time : times) {
      const double value = InterpolateLinear(t, channel->values, time + synthetic.trigger_delay);
      clean.values.push_back(value);
      noisy.values.push_back(spec.gain * value + spec.bias + spec.noise_sigma * noise.Next());
    }
    result.clean.push_back(std::move(clean));
    result.drop.channels.push_back(std::move(noisy));
  }
  result.ok = true;
  return result;
}

}  // namespace tdb::calibration
