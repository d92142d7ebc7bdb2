#include "core/channel_sensitivities.h"

#include <cmath>

#include "core/thermal_network.h"

namespace tdb {
namespace {

// the state entries written as they are, by channel name (DropRecorder::Sample)
struct StateEntry {
  const char* name;
  int index;
};
constexpr StateEntry kStateEntries[] = {
    {"x", kX},          {"y", kY},          {"z", kZ},          {"rotor_speed", kOmegaR}, {"ring_speed", kOmegaB},
    {"ring_x", kXi},    {"ring_y", kYi},    {"ring_z", kZi},    {"outer_ring_x", kXo},    {"outer_ring_y", kYo},
    {"outer_ring_z", kZo},
};
constexpr int kStateEntryCount = static_cast<int>(sizeof(kStateEntries) / sizeof(kStateEntries[0]));
// then the fields of ForceEvaluation, orbit_radius, the node temperatures and the thermal load
constexpr const char* kForceChannels[] = {"radial_force",  "axial_force",    "radial_penetration",
                                          "axial_penetration", "slip_velocity", "friction_force",
                                          "end_face_torque",   "drag_torque",   "bearing_load"};
constexpr int kForceChannelCount = static_cast<int>(sizeof(kForceChannels) / sizeof(kForceChannels[0]));
constexpr int kOrbitRadius = kStateEntryCount + kForceChannelCount;
constexpr int kFirstNodeTemperature = kOrbitRadius + 1;
constexpr int kThermalLoad = kFirstNodeTemperature + kThermalNodes;
static_assert(kThermalLoad + 1 == kStateChannelCount, "kStateChannelCount counts every differentiable channel");

}  // namespace

const std::vector<std::string>& StateChannelNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const StateEntry& entry : kStateEntries) out.emplace_back(entry.name);
    for (const char* name : kForceChannels) out.emplace_back(name);
    out.emplace_back("orbit_radius");
    for (int node = 0; node < kThermalNodes; ++node) out.push_back(std::string("T_") + ThermalNodeName(node));
    out.emplace_back("thermal_load");
    return out;
  }();
  return names;
}

std::optional<int> StateChannelIndex(const std::string& name) {
  const std::vector<std::string>& names = StateChannelNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return std::nullopt;
}

StateChannelValues EvaluateStateChannels(const TouchdownModel& model, const double* y, const ContactModes& modes) {
  StateChannelValues out;
  for (int i = 0; i < kStateEntryCount; ++i) out[i] = y[kStateEntries[i].index];
  ForceEvaluation f;
  model.Forces(y, modes, &f);
  const double forces[kForceChannelCount] = {f.radial_force,    f.axial_force,   f.radial_penetration,
                                             f.axial_penetration, f.slip_velocity, f.friction_force,
                                             f.end_face_torque,   f.drag_torque,   f.bearing_load};
  for (int i = 0; i < kForceChannelCount; ++i) out[kStateEntryCount + i] = forces[i];
  out[kOrbitRadius] = std::sqrt(y[kX] * y[kX] + y[kY] * y[kY]);
  const double ambient = model.parameters().thermal.ambient_temperature;
  for (int node = 0; node < kThermalNodes; ++node)
    out[kFirstNodeTemperature + node] = ambient + y[kFirstTemperature + node];
  out[kThermalLoad] = f.thermal_load;
  return out;
}

}  // namespace tdb
