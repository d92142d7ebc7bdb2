// The sampled history of one drop: named channels with units on a fixed output grid.
#ifndef TDB_CORE_TIME_SERIES_H_
#define TDB_CORE_TIME_SERIES_H_

#include <cstddef>
#include <string>
#include <vector>

namespace tdb {

struct Channel {
  std::string name;  // e.g. "radial_force"
  std::string unit;  // e.g. "N" (written as "radial_force [N]")
  std::vector<double> values;
};

struct TimeSeries {
  std::vector<Channel> channels;  // channels[0] is time "t" [s]

  std::size_t size() const { return channels.empty() ? 0 : channels.front().values.size(); }
  // The channel named `name`, or nullptr.
  const Channel* Find(const std::string& name) const;
  // The channel named `name`; throws std::out_of_range naming it when absent.
  const std::vector<double>& Values(const std::string& name) const;
};

}  // namespace tdb

#endif  // TDB_CORE_TIME_SERIES_H_
