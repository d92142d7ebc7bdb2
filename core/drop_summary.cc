#include "core/drop_summary.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "core/bearing_capacity.h"

namespace tdb {
namespace {

// Thermal metrics from the recorded temperatures (docs/MODEL.md §5, §8). Thermal runaway is reported when a node
// reaches thermal.runaway_temperature, or when the feedback through F_th shows in the settle window: the
// inner ring heats at least 50 % faster over its second half than over its first while F_th carries at least
// 10 % of the bearing load (the drag then grows with the heat it makes).
void ComputeThermalMetrics(const TimeSeries& series, const ThermalParameters& thermal, double settle_fraction,
                           DropMetrics* m) {
  const std::vector<double>& t = series.Values("t");
  const std::size_t n = t.size();
  if (n < 2) return;
  for (int node = 0; node < kThermalNodes; ++node) {
    const std::vector<double>& temperature = series.Values(std::string("T_") + ThermalNodeName(node));
    const double highest = *std::max_element(temperature.begin(), temperature.end());
    m->max_temperature_K[node] = highest;
    m->temperature_rise_K[node] = highest - thermal.ambient_temperature;
    for (std::size_t i = 0; i < n; ++i) {
      if (temperature[i] >= thermal.runaway_temperature) {
        if (!m->thermal_runaway || t[i] < m->thermal_runaway_time_s) m->thermal_runaway_time_s = t[i];
        m->thermal_runaway = true;
        break;
      }
    }
  }
  const std::vector<double>& load = series.Values("thermal_load");
  m->peak_thermal_load_N = *std::max_element(load.begin(), load.end());
  if (m->thermal_runaway) return;
  const std::vector<double>& ring = series.Values("T_inner_ring");
  const std::vector<double>& bearing = series.Values("bearing_load");
  const double start = t.back() - settle_fraction * (t.back() - t.front());
  std::size_t first = 0;
  while (first + 1 < n && t[first] < start) ++first;
  const std::size_t middle = (first + n - 1) / 2;
  if (middle <= first || middle >= n - 1) return;
  const double early = (ring[middle] - ring[first]) / (t[middle] - t[first]);
  const double late = (ring[n - 1] - ring[middle]) / (t[n - 1] - t[middle]);
  if (late > 1.5 * early && late > 0 && load.back() >= 0.1 * bearing.back()) {
    m->thermal_runaway = true;
    m->thermal_runaway_time_s = t.back();
  }
}

// Time from `start` until ring speed first reaches 95 % of rotor speed, linearly interpolated on the grid.
double RingSpinupTime(const TimeSeries& series, double start) {
  if (!std::isfinite(start)) return kNotApplicable;
  const auto& t = series.channels[kChT].values;
  const auto& rotor = series.channels[kChRotorSpeed].values;
  const auto& ring = series.channels[kChRingSpeed].values;
  double previous = -1;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const double margin = ring[i] - 0.95 * rotor[i];
    if (t[i] >= start && margin >= 0 && rotor[i] > 0) {
      if (i == 0 || previous >= 0 || t[i - 1] < start) return t[i] - start;
      const double s = previous / (previous - margin);
      return t[i - 1] + s * (t[i] - t[i - 1]) - start;
    }
    previous = margin;
  }
  return kNotApplicable;
}

// The trailing full-resolution rows of a decimated series (the end of the drop, sample by sample), for the
// settle-window metrics.
TimeSeries TrailingFullResolution(const TimeSeries& series) {
  std::size_t first = series.size();
  while (first > 0 && series.full_resolution[first - 1]) --first;
  TimeSeries tail;
  for (const Channel& channel : series.channels)
    tail.channels.push_back(Channel{channel.name, channel.unit,
                                    std::vector<double>(channel.values.begin() + static_cast<long>(first),
                                                        channel.values.end())});
  return tail;
}

}  // namespace

void CompleteDropMetrics(const ModelParameters& parameters, const TouchdownModel& model,
                         const SimulationOptions& options, const PeakTracker& peaks, const double* work,
                         DropRecorder& recorder, SimulationResult* out) {
  SimulationResult& result = *out;
  DropMetrics& metrics = result.metrics;
  recorder.FillMetrics(&metrics);
  result.series = recorder.Finish();
  result.end_time = result.series.size() ? result.series.channels[kChT].values.back() : 0.0;
  metrics.end_rotor_speed_rad_s = result.series.size() ? result.series.channels[kChRotorSpeed].values.back() : kNotApplicable;
  if (!result.windows.empty()) result.windows.front().end_s = std::min(result.windows.front().end_s, result.end_time);
  // metrics (docs/MODEL.md §8)
  metrics.peak_axial_force_N = peaks.axial;
  metrics.peak_axial_force_time_s = peaks.axial_time;
  metrics.peak_radial_force_N = peaks.radial;
  metrics.peak_radial_force_time_s = peaks.radial_time;
  metrics.ring_spinup_time_s = RingSpinupTime(result.series, metrics.first_axial_impact_s);
  const TdbParameters& tdb = parameters.tdb;
  metrics.peak_radial_contact_stress_Pa =
      HertzLineContactPressure(peaks.radial, tdb.width, model.journal_radius(), EndFaceInnerRadius(tdb),
                               parameters.materials.rotor, parameters.materials.ring);
  const double r1 = EndFaceInnerRadius(tdb), r2 = EndFaceOuterRadius(tdb);
  metrics.peak_axial_contact_pressure_Pa = peaks.axial / (kPi * (r2 * r2 - r1 * r1));
  metrics.peak_contact_stress_Pa =
      std::max(metrics.peak_radial_contact_stress_Pa, metrics.peak_axial_contact_pressure_Pa);
  DissipatedEnergy& w = metrics.dissipated_energy;
  w.contact_damping_radial = work[kContactDampingRadial];
  w.contact_damping_axial = work[kContactDampingAxial];
  w.friction_radial = work[kFrictionRadial];
  w.friction_end_face = work[kFrictionEndFace];
  w.bearing_drag = work[kBearingDrag];
  w.ball_damping = work[kBallDamping];
  w.support_damping = work[kSupportDamping];
  w.braking = work[kBraking];
  metrics.energy_residual = recorder.max_residual();
  const auto metrics_start = std::chrono::steady_clock::now();
  if (result.series.size() > 1) {
    // the settle window: of the whole drop, or of its end at full resolution when the drop was decimated
    // (a copy only of the decimated series' tail: copying a whole drop's history costs as much as its metrics)
    const TimeSeries decimated_tail =
        result.series.decimated() ? TrailingFullResolution(result.series) : TimeSeries{};
    const TimeSeries& tail = result.series.decimated() ? decimated_tail : result.series;
    const double fraction = result.series.decimated() ? 1.0 : options.settle_fraction;
    if (tail.size() > 1) {
      ComputeSettledMetrics(tail, fraction, &metrics);
      // the whirl is a motion of the fast time: where the slow states were sped up, its speed and spectrum are
      // taken over the fast time tau (dt / k per row), the heating rates stay those of real time
      if (const Channel* speedup = tail.Find("speedup")) {
        TimeSeries fast = tail;
        std::vector<double>& t = fast.channels[kChT].values;
        for (std::size_t i = 1; i < t.size(); ++i)
          t[i] = t[i - 1] + (tail.channels[kChT].values[i] - tail.channels[kChT].values[i - 1]) / speedup->values[i];
        DropMetrics whirl = metrics;
        ComputeSettledMetrics(fast, fraction, &whirl);
        whirl.heating_rate_K_per_s = metrics.heating_rate_K_per_s;
        whirl.inner_ring_heating_rate_K_per_s = metrics.inner_ring_heating_rate_K_per_s;
        metrics = whirl;
      }
    }
    if (result.series.decimated()) metrics.ks_radial_force_N = KsAggregate(result.series.Values("radial_force"));
    if (parameters.thermal.enabled) {
      const double root_runaway_time = metrics.thermal_runaway_time_s;
      ComputeThermalMetrics(result.series, parameters.thermal, options.settle_fraction, &metrics);
      if (std::isfinite(root_runaway_time)) metrics.thermal_runaway_time_s = root_runaway_time;
      recorder.FillMetrics(&metrics);  // the peaks of every sample, not only of the written rows
    }
  }

  metrics.solver.metrics_wall_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - metrics_start).count();
}

}  // namespace tdb
