// The output channels of a drop that are functions of the state, the contact modes and the model alone, so that
// their derivatives along a state sensitivity s_j = dy/dp_j are d c / d p_j = (dc/dy) s_j + dc/dp_j (the forward
// sensitivities of core/sensitivity_probe.h record them on the output grid, SensitivityProbeOptions::channels).
// Each value is the one DropRecorder writes under the same name (core/drop_recorder.h): a state entry (x, z,
// ring_speed, ...), a field of TouchdownModel::Forces (radial_force, axial_force, slip_velocity, ...) or a node
// temperature. Channels with a history (dissipated_energy, energy_residual, the capacity channels, whose load
// distribution is warm-started) or a threshold inside (whirl_speed) are not among them.
#ifndef TDB_CORE_CHANNEL_SENSITIVITIES_H_
#define TDB_CORE_CHANNEL_SENSITIVITIES_H_

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/touchdown_model.h"

namespace tdb {

// The differentiable channels, in a fixed order (StateChannelIndex); their values at one state as one vector.
inline constexpr int kStateChannelCount = 27;
using StateChannelValues = Eigen::Matrix<double, kStateChannelCount, 1>;

// The names, in the order of StateChannelValues (DropRecorder's names: "x", "z", "axial_force", "T_balls", ...).
const std::vector<std::string>& StateChannelNames();
// The index of `name` in StateChannelValues; nullopt when the channel is not a function of the state alone.
std::optional<int> StateChannelIndex(const std::string& name);

// Every differentiable channel at state y under `modes` (the temperatures absolute, ambient + rise, as written).
StateChannelValues EvaluateStateChannels(const TouchdownModel& model, const double* y, const ContactModes& modes);

}  // namespace tdb

#endif  // TDB_CORE_CHANNEL_SENSITIVITIES_H_
