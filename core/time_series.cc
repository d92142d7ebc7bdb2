#include "core/time_series.h"

#include <stdexcept>

namespace tdb {

const Channel* TimeSeries::Find(const std::string& name) const {
  for (const Channel& channel : channels)
    if (channel.name == name) return &channel;
  return nullptr;
}

const std::vector<double>& TimeSeries::Values(const std::string& name) const {
  const Channel* channel = Find(name);
  if (!channel) throw std::out_of_range("time series has no channel '" + name + "'");
  return channel->values;
}

}  // namespace tdb
