#include "calibration/measured_drop.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace tdb::calibration {

const MeasuredChannel* MeasuredDrop::Find(const std::string& channel_name) const {
  for (const auto& channel : channels)
    if (channel.name == channel_name) return &channel;
  return nullptr;
}

std::string MeasuredDrop::Label(std::size_t index) const {
  std::ostringstream out;
  out << "drop " << index;
  if (!name.empty()) out << " '" << name << "'";
  return out.str();
}

bool IsValidChannel(const MeasuredChannel& channel, std::string* why) {
  std::ostringstream out;
  if (channel.name.empty()) {
    out << "a measured channel has no name";
  } else if (channel.times.size() != channel.values.size()) {
    out << "channel '" << channel.name << "' has " << channel.times.size() << " times but "
        << channel.values.size() << " values";
  } else if (channel.times.empty()) {
    out << "channel '" << channel.name << "' has no samples";
  } else {
    for (std::size_t i = 0; i < channel.times.size(); ++i) {
      if (!std::isfinite(channel.times[i])) {
        out << "channel '" << channel.name << "' sample " << i << ": time " << channel.times[i] << " is not finite";
        break;
      }
      if (!std::isfinite(channel.values[i])) {
        out << "channel '" << channel.name << "' sample " << i << " (t = " << channel.times[i]
            << " s): value " << channel.values[i] << " is not finite";
        break;
      }
      if (i > 0 && !(channel.times[i] > channel.times[i - 1])) {
        out << "channel '" << channel.name << "' sample " << i << ": time " << channel.times[i]
            << " s does not increase (previous " << channel.times[i - 1] << " s)";
        break;
      }
    }
  }
  if (out.tellp() == 0) return true;
  if (why) *why = out.str();
  return false;
}

double InterpolateLinear(const std::vector<double>& times, const std::vector<double>& values, double t) {
  if (times.empty()) return std::nan("");
  if (t <= times.front()) return values.front();
  if (t >= times.back()) return values.back();
  // first sample at or after t; the bracket [i - 1, i] holds t
  const auto i = static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
  const double a = (t - times[i - 1]) / (times[i] - times[i - 1]);
  return values[i - 1] + a * (values[i] - values[i - 1]);
}

}  // namespace tdb::calibration
