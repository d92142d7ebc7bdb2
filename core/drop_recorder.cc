#include "core/drop_recorder.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/contact_laws.h"
#include "core/thermal_network.h"

namespace tdb {
namespace {

const char* const kChannelNames[kChannelCount][2] = {
    {"t", "s"},
    {"x", "m"},
    {"y", "m"},
    {"z", "m"},
    {"rotor_speed", "rad/s"},
    {"ring_speed", "rad/s"},
    {"whirl_speed", "rad/s"},
    {"radial_force", "N"},
    {"axial_force", "N"},
    {"ring_x", "m"},
    {"ring_y", "m"},
    {"ring_z", "m"},
    {"outer_ring_x", "m"},
    {"outer_ring_y", "m"},
    {"outer_ring_z", "m"},
    {"orbit_radius", "m"},
    {"radial_penetration", "m"},
    {"axial_penetration", "m"},
    {"slip_velocity", "m/s"},
    {"friction_force", "N"},
    {"end_face_torque", "N*m"},
    {"drag_torque", "N*m"},
    {"bearing_load", "N"},
    {"dissipated_energy", "J"},
    {"energy_residual", "-"},
};

}  // namespace

double SlowEnergy(const ModelParameters& model, const double* y) {
  const RotorParameters& r = model.rotor;
  return 0.5 * (r.polar_inertia + r.mass * r.eccentricity * r.eccentricity) * y[kOmegaR] * y[kOmegaR];
}

DropRecorder::DropRecorder(const TouchdownModel& model, const RecorderSettings& settings)
    : model_(model),
      settings_(settings),
      thermal_(model.parameters().thermal.enabled),
      capacity_on_(false),
      ambient_(model.parameters().thermal.ambient_temperature) {
  for (const auto& name : kChannelNames) names_.emplace_back(name[0], name[1]);
  // with the heat network: T_<node> [K] and the thermally induced load
  if (thermal_) {
    for (int node = 0; node < kThermalNodes; ++node)
      names_.emplace_back(std::string("T_") + ThermalNodeName(node), "K");
    names_.emplace_back("thermal_load", "N");
  }
  const ModelParameters& p = model.parameters();
  const BearingSet set = BearingSetOf(p);
  // FindProblem refuses an invalid ball complement; without one the capacity metrics stay not applicable
  if (set.IsValid()) {
    capacity_on_ = true;
    capacity_ = std::make_unique<BearingCapacityModel>(set);
    capacity_first_ = static_cast<int>(names_.size());
    names_.emplace_back("ball_load_max", "N");
    names_.emplace_back("raceway_pressure_max", "Pa");
    names_.emplace_back("static_load_ratio", "-");
    warm_start_.status = LoadDistributionStatus::kInvalidInput;  // no warm start for the first sample
    thermal_hertz_constant_ = p.tdb.balls.hertz_constant.value_or(0.0);
  }
  if (settings_.multiscale_channels) {
    speedup_channel_ = static_cast<int>(names_.size());
    names_.emplace_back("speedup", "-");
    names_.emplace_back("whirl_state", "-");
  }
  for (const auto& [name, unit] : names_) {
    series_.channels.push_back(Channel{name, unit, {}});
    // the rows are known up front for a drop written sample by sample (growing them was a tenth of a drop's time)
    series_.channels.back().values.reserve(settings_.expected_rows);
  }
  max_temperature_.fill(kNotApplicable);
  max_temperature_time_.fill(kNotApplicable);
}

double DropRecorder::Sample(double t, const double* y, const double* work, const ContactModes& modes,
                            const AuditSegment& audit, int whirl_state) {
  const ModelParameters& p = model_.parameters();
  ForceEvaluation f;
  model_.Forces(y, modes, &f);
  double dissipated = 0;
  for (int k = 0; k < kDissipationSize; ++k) dissipated += work[k];
  const double energy = model_.MechanicalEnergy(y, modes);
  const double k = audit.speedup;
  const double residual =
      audit.offset + ((energy - audit.energy) - (1.0 - 1.0 / k) * (SlowEnergy(p, y) - audit.slow_energy) +
                      (dissipated - audit.work) / k) /
                         settings_.energy_reference;
  max_residual_ = std::max(max_residual_, std::abs(residual));
  const double r2 = y[kX] * y[kX] + y[kY] * y[kY];
  const double tiny = 1e-6 * p.tdb.radial_clearance;
  // whirl speed: rate of the orbit angle of the journal centre in the housing frame
  const double whirl = r2 > tiny * tiny ? (y[kX] * y[kVy] - y[kY] * y[kVx]) / r2 : 0.0;
  // the row is built in last_ (no allocation per sample once it has its size)
  std::vector<double>& values = last_;
  values.assign({t, y[kX], y[kY], y[kZ], y[kOmegaR], y[kOmegaB], whirl, f.radial_force, f.axial_force, y[kXi],
                 y[kYi], y[kZi], y[kXo], y[kYo], y[kZo], std::sqrt(r2), f.radial_penetration, f.axial_penetration,
                 f.slip_velocity, f.friction_force, f.end_face_torque, f.drag_torque, f.bearing_load, dissipated,
                 residual});
  if (thermal_) {
    for (int node = 0; node < kThermalNodes; ++node) {
      const double temperature = ambient_ + y[kFirstTemperature + node];
      values.push_back(temperature);
      const auto n = static_cast<std::size_t>(node);
      if (!(temperature <= max_temperature_[n])) max_temperature_[n] = temperature, max_temperature_time_[n] = t;
    }
    values.push_back(f.thermal_load);
  }

  // the ball bearings against their capacity (docs/MODEL.md §12): the quasi-static load distribution of the set
  // under the ball-set spring forces between the rings (the loads the drag sees), with the uniform interference
  // behind the thermally induced load, ISO 76's P0 and ISO 281's damage indicator
  if (capacity_on_) {
    const BallSetParameters& b = p.tdb.balls;
    BearingSetLoad load;
    const double ring_dx = y[kXi] - y[kXo], ring_dy = y[kYi] - y[kYo];
    load.radial = b.radial_stiffness * std::sqrt(ring_dx * ring_dx + ring_dy * ring_dy);
    load.axial = b.axial_stiffness * (y[kZi] - y[kZo]);
    if (thermal_ && p.thermal.expansion_load)
      load.thermal_interference = ThermalInterferenceFromLoad(f.thermal_load, thermal_hertz_constant_);
    // revolutions of the inner ring (the outer ring does not spin) since the previous sample, trapezoidal
    const double revolutions =
        has_last_ ? 0.5 * (std::abs(y[kOmegaB]) + std::abs(last_ring_speed_)) * (t - last_time_) / (2 * kPi) : 0.0;
    CapacityState state = EvaluateCapacity(*capacity_, load, revolutions, &warm_start_);
    values.push_back(state.distribution.max_ball_load);
    values.push_back(state.distribution.max_contact_pressure);
    values.push_back(state.static_load_ratio);
    peak_ball_load_ = std::max(peak_ball_load_, state.distribution.max_ball_load);
    peak_pressure_ = std::max(peak_pressure_, state.distribution.max_contact_pressure);
    peak_p0_ = std::max(peak_p0_, state.static_equivalent_load);
    damage_ += state.damage_increment;
    warm_start_ = std::move(state.distribution);
  }
  if (speedup_channel_ >= 0) {
    values.push_back(k);
    values.push_back(whirl_state);
  }

  // the excursion from the housing axis and the rub on the end face (docs/MODEL.md §13): mean pressure
  // p = F_a / A over the annulus R_1..R_2 and the area-mean sliding speed
  // v = |omega_r - omega_b| (2/3)(R_2^3 - R_1^3)/(R_2^2 - R_1^2), so that mu p v A is the friction power
  const double r1 = EndFaceInnerRadius(p.tdb), r2o = EndFaceOuterRadius(p.tdb);
  const double area = kPi * (r2o * r2o - r1 * r1);
  const double mean_radius = 2.0 / 3.0 * (r2o * r2o * r2o - r1 * r1 * r1) / (r2o * r2o - r1 * r1);
  const double excursion = std::sqrt(r2);
  if (excursion > peak_excursion_) peak_excursion_ = excursion, peak_excursion_time_ = t;
  const double bore_dx = y[kX] - y[kXi], bore_dy = y[kY] - y[kYi];
  peak_bore_excursion_ = std::max(peak_bore_excursion_, std::sqrt(bore_dx * bore_dx + bore_dy * bore_dy));
  const double pressure = std::max(0.0, f.axial_force) / area;
  const double sliding = std::abs(y[kOmegaR] - y[kOmegaB]) * mean_radius;
  peak_pv_ = std::max(peak_pv_, pressure * sliding);

  last_time_ = t;
  last_ring_speed_ = y[kOmegaB];
  has_last_ = true;
  if (settings_.decimate) {
    held_.push_back(HeldSample{values, -1});
    ++undecided_;
  } else {
    AppendRow(values, nullptr, nullptr, true);
  }
  return residual;
}

void DropRecorder::EndWindow(bool full_resolution) {
  for (std::size_t i = held_.size() - std::min(undecided_, held_.size()); i < held_.size(); ++i)
    held_[i].decision = full_resolution ? 1 : 0;
  undecided_ = 0;
  while (held_.size() > settings_.tail_samples && held_.front().decision >= 0) {
    Release(std::move(held_.front()));
    held_.pop_front();
  }
}

void DropRecorder::KeepFullResolutionSince(double since) {
  for (HeldSample& sample : held_)
    if (sample.values[kChT] >= since) sample.decision = 1;
}

void DropRecorder::Release(HeldSample&& sample) {
  if (sample.decision == 1 && full_resolution_rows_ < settings_.max_full_resolution_rows) {
    FlushEnvelope();
    AppendRow(sample.values, nullptr, nullptr, true);
    return;
  }
  const double t = sample.values[kChT];
  if (!envelope_open_) {
    envelope_open_ = true;
    envelope_start_ = series_.size() ? series_.channels[kChT].values.back() : t;
    envelope_min_ = sample.values;
    envelope_max_ = sample.values;
  } else {
    for (std::size_t c = 0; c < sample.values.size(); ++c) {
      envelope_min_[c] = std::min(envelope_min_[c], sample.values[c]);
      envelope_max_[c] = std::max(envelope_max_[c], sample.values[c]);
    }
  }
  envelope_last_ = std::move(sample.values);
  if (t - envelope_start_ >= settings_.envelope_interval) FlushEnvelope();
}

void DropRecorder::FlushEnvelope() {
  if (!envelope_open_) return;
  envelope_open_ = false;
  AppendRow(envelope_last_, &envelope_min_, &envelope_max_, false);
}

void DropRecorder::AppendRow(const std::vector<double>& values, const std::vector<double>* low,
                             const std::vector<double>* high, bool full_resolution) {
  const std::size_t channels = series_.channels.size();
  if (!full_resolution && !any_envelope_) {
    // the first envelope row: from here on every channel but t carries its envelope (equal to the value before)
    any_envelope_ = true;
    for (std::size_t c = 1; c < channels; ++c) {
      series_.channels[c].min = series_.channels[c].values;
      series_.channels[c].max = series_.channels[c].values;
    }
  }
  for (std::size_t c = 0; c < channels; ++c) {
    Channel& channel = series_.channels[c];
    channel.values.push_back(values[c]);
    if (any_envelope_ && c > 0) {
      channel.min.push_back(low ? (*low)[c] : values[c]);
      channel.max.push_back(high ? (*high)[c] : values[c]);
    }
  }
  full_rows_.push_back(full_resolution);
  if (full_resolution) ++full_resolution_rows_;
}

TimeSeries DropRecorder::Finish() {
  FlushEnvelope();
  for (HeldSample& sample : held_) AppendRow(sample.values, nullptr, nullptr, true);
  held_.clear();
  undecided_ = 0;
  if (any_envelope_) series_.full_resolution = full_rows_;
  TimeSeries out = std::move(series_);
  series_ = TimeSeries{};
  return out;
}

void DropRecorder::FillMetrics(DropMetrics* m) const {
  const ModelParameters& p = model_.parameters();
  if (capacity_on_) {
    m->peak_ball_load_N = peak_ball_load_;
    m->peak_raceway_pressure_Pa = peak_pressure_;
    m->peak_static_equivalent_load_N = peak_p0_;
    m->static_load_rating_N = capacity_->set_static_rating;
    m->min_static_safety = peak_p0_ > 0 ? capacity_->set_static_rating / peak_p0_ : kNotApplicable;
    m->rolling_damage = damage_;
  }
  m->peak_excursion_m = peak_excursion_;
  m->peak_excursion_time_s = peak_excursion_time_;
  m->peak_bore_excursion_m = peak_bore_excursion_;
  m->peak_end_face_pv_Pa_m_s = peak_pv_;
  m->peak_end_face_power_density_W_m2 = p.contact.friction * peak_pv_;
  if (thermal_) {
    for (int node = 0; node < kThermalNodes; ++node) {
      const auto n = static_cast<std::size_t>(node);
      m->max_temperature_K[n] = max_temperature_[n];
      m->temperature_rise_K[n] = max_temperature_[n] - p.thermal.ambient_temperature;
      m->max_temperature_time_s[n] = max_temperature_time_[n];
    }
  }
}

}  // namespace tdb
