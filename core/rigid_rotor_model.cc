#include "core/rigid_rotor_model.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/smooth_sign.h"

namespace tdb {
namespace {

int PlaneOffset(int k) { return kRigidRotorStates + k * kPlaneStateSize; }

}  // namespace

RigidRotorModel::RigidRotorModel(const ModelParameters& upper, const ModelParameters& lower,
                                 const RigidRotorGeometry& geometry)
    : planes_{TouchdownModel(upper), TouchdownModel(lower)}, geometry_(geometry) {}

RigidState RigidRotorModel::InitialState() const {
  RigidState y = RigidState::Zero();
  for (int k = 0; k < kPlanes; ++k) {
    const State plane = planes_[static_cast<std::size_t>(k)].InitialState();
    for (int i = 0; i < kPlaneStateSize; ++i) y[PlaneOffset(k) + i] = plane[kPlaneStates[static_cast<std::size_t>(i)]];
  }
  // the upper plane's shoulder starts c_a above its ring's end face, as in the single-plane model
  const State upper = planes_[0].InitialState();
  y[kRigidZ] = upper[kZ];
  y[kRigidOmega] = planes_[0].parameters().rotor.drop_speed;
  return y;
}

void RigidRotorModel::PlaneState(int k, const double* y, double* plane_y) const {
  const double h = plane_height(k);
  plane_y[kX] = y[kRigidX] + h * y[kRigidTiltY];
  plane_y[kY] = y[kRigidY] - h * y[kRigidTiltX];
  plane_y[kZ] = y[kRigidZ];
  plane_y[kThetaR] = y[kRigidTheta];
  plane_y[kVx] = y[kRigidVx] + h * y[kRigidTiltRateY];
  plane_y[kVy] = y[kRigidVy] - h * y[kRigidTiltRateX];
  plane_y[kVz] = y[kRigidVz];
  plane_y[kOmegaR] = y[kRigidOmega];
  const double* block = y + PlaneOffset(k);
  for (int i = 0; i < kPlaneStateSize; ++i) plane_y[kPlaneStates[static_cast<std::size_t>(i)]] = block[i];
}

void RigidRotorModel::Derivatives(const double* y, const RigidContactModes& modes, double* ydot,
                                  std::array<ForceEvaluation, kPlanes>* forces) const {
  const ModelParameters& p = planes_[0].parameters();
  const RotorParameters& r = p.rotor;
  std::array<ForceEvaluation, kPlanes> local;
  std::array<ForceEvaluation, kPlanes>& f = forces ? *forces : local;

  // the planes' contact loads on the rotor, and their rings' and heat networks' rates
  double fx = 0, fy = 0, fa = 0, spin_moment = 0, tilt_moment_x = 0, tilt_moment_y = 0;
  for (int k = 0; k < kPlanes; ++k) {
    State plane_y, plane_ydot;
    PlaneState(k, y, plane_y.data());
    const std::size_t kk = static_cast<std::size_t>(k);
    planes_[kk].Derivatives(plane_y.data(), modes.plane[kk], plane_ydot.data(), &f[kk]);
    double* block = ydot + PlaneOffset(k);
    for (int i = 0; i < kPlaneStateSize; ++i) block[i] = plane_ydot[kPlaneStates[static_cast<std::size_t>(i)]];
    const double h = plane_height(k);
    fx += f[kk].rotor_force_x;
    fy += f[kk].rotor_force_y;
    fa += f[kk].axial_force;
    spin_moment += f[kk].rotor_moment;
    // virtual work F_x d(x + h theta_y) + F_y d(y - h theta_x): the generalized forces of the tilts
    tilt_moment_x -= h * f[kk].rotor_force_y;
    tilt_moment_y += h * f[kk].rotor_force_x;
  }
  // each plane model added its braking to its own spin rate only; the rotor takes it once, here
  // (docs/MODEL.md §14: against the spin, its work leaves the system elsewhere)
  const double omega = y[kRigidOmega];
  const double braking = -BrakingTorqueMagnitude(p.braking, omega) * SmoothSign(omega, p.tdb.drag.regularization_speed);
  f[0].dissipation[kBraking] = -braking * omega;
  f[1].dissipation[kBraking] = 0;

  // couple unbalance: the principal axis tilted by chi towards u = (-sin, cos)(theta + phase) in (theta_x,
  // theta_y) coordinates; its inertia moment on the geometric axis and the reaction on the spin
  const double ip = r.polar_inertia, it = geometry_.transverse_inertia;
  const double chi = geometry_.couple_unbalance;
  const double psi = y[kRigidTheta] + geometry_.couple_unbalance_phase;
  const double ux = -std::sin(psi), uy = std::cos(psi);
  const double couple = -(ip - it) * chi * omega * omega;
  const double couple_x = couple * ux, couple_y = couple * uy;
  const double couple_reaction = (ip - it) * chi * omega * (ux * y[kRigidTiltRateX] + uy * y[kRigidTiltRateY]);

  const double e = r.eccentricity;
  const double cos_t = std::cos(y[kRigidTheta]), sin_t = std::sin(y[kRigidTheta]);
  const double theta_dd = (spin_moment + braking - e * (cos_t * fy - sin_t * fx) - couple_reaction) / ip;
  const double w2 = omega * omega;
  ydot[kRigidX] = y[kRigidVx];
  ydot[kRigidY] = y[kRigidVy];
  ydot[kRigidTiltX] = y[kRigidTiltRateX];
  ydot[kRigidTiltY] = y[kRigidTiltRateY];
  ydot[kRigidZ] = y[kRigidVz];
  ydot[kRigidTheta] = omega;
  ydot[kRigidVx] = fx / r.mass + e * (cos_t * w2 + sin_t * theta_dd);
  ydot[kRigidVy] = fy / r.mass + e * (sin_t * w2 - cos_t * theta_dd);
  ydot[kRigidTiltRateX] = (tilt_moment_x + couple_x - ip * omega * y[kRigidTiltRateY]) / it;
  ydot[kRigidTiltRateY] = (tilt_moment_y + couple_y + ip * omega * y[kRigidTiltRateX]) / it;
  ydot[kRigidVz] = fa / r.mass - p.environment.gravity;
  ydot[kRigidOmega] = theta_dd;
}

void RigidRotorModel::RootFunctions(const double* y, const RigidContactModes& modes, double* g) const {
  for (int k = 0; k < kPlanes; ++k) {
    State plane_y;
    PlaneState(k, y, plane_y.data());
    planes_[static_cast<std::size_t>(k)].RootFunctions(plane_y.data(), modes.plane[static_cast<std::size_t>(k)],
                                                       g + k * kRootSize);
  }
  // the lower plane carries no axial load: its axial gap never closes
  g[kRootSize + kRootAxialGap] = -1.0;
  g[kRootSize + kRootAxialClip] = 1.0;
}

double RigidRotorModel::MechanicalEnergy(const double* y, const RigidContactModes& modes) const {
  const ModelParameters& p = planes_[0].parameters();
  const RotorParameters& r = p.rotor;
  const double e = r.eccentricity, w = y[kRigidOmega];
  const double vgx = y[kRigidVx] - e * std::sin(y[kRigidTheta]) * w;
  const double vgy = y[kRigidVy] + e * std::cos(y[kRigidTheta]) * w;
  double energy = 0.5 * r.mass * (vgx * vgx + vgy * vgy + y[kRigidVz] * y[kRigidVz]) +
                  0.5 * geometry_.transverse_inertia *
                      (y[kRigidTiltRateX] * y[kRigidTiltRateX] + y[kRigidTiltRateY] * y[kRigidTiltRateY]) +
                  0.5 * r.polar_inertia * w * w + p.environment.gravity * r.mass * y[kRigidZ];
  for (int k = 0; k < kPlanes; ++k) {
    State plane_y;
    PlaneState(k, y, plane_y.data());
    energy += planes_[static_cast<std::size_t>(k)].BearingEnergy(plane_y.data(), modes.plane[static_cast<std::size_t>(k)]);
  }
  return energy;
}

double RigidRotorModel::TiltAngle(const double* y) { return std::hypot(y[kRigidTiltX], y[kRigidTiltY]); }

RigidContactModes RigidRotorModel::ModesAt(const double* y) const {
  RigidContactModes modes;
  for (int k = 0; k < kPlanes; ++k) {
    State plane_y;
    PlaneState(k, y, plane_y.data());
    modes.plane[static_cast<std::size_t>(k)] = planes_[static_cast<std::size_t>(k)].ModesAt(plane_y.data());
  }
  modes.plane[1].axial = false;
  return modes;
}

RigidState RigidRotorModel::StateScales() const {
  RigidState scale;
  const State upper = planes_[0].StateScales();
  for (int k = 0; k < kPlanes; ++k) {
    const State plane = planes_[static_cast<std::size_t>(k)].StateScales();
    for (int i = 0; i < kPlaneStateSize; ++i) scale[PlaneOffset(k) + i] = plane[kPlaneStates[static_cast<std::size_t>(i)]];
  }
  // the tilt on the scale that moves a plane by the clearance
  const double lever = std::max({std::abs(geometry_.upper_tdb_height), std::abs(geometry_.lower_tdb_height), 1e-3});
  scale[kRigidX] = upper[kX];
  scale[kRigidY] = upper[kY];
  scale[kRigidZ] = upper[kZ];
  scale[kRigidTiltX] = scale[kRigidTiltY] = upper[kX] / lever;
  scale[kRigidTheta] = upper[kThetaR];
  scale[kRigidVx] = upper[kVx];
  scale[kRigidVy] = upper[kVy];
  scale[kRigidVz] = upper[kVz];
  scale[kRigidTiltRateX] = scale[kRigidTiltRateY] = upper[kVx] / lever;
  scale[kRigidOmega] = upper[kOmegaR];
  return scale;
}

std::optional<ParameterProblem> FindProblem(const RigidRotorGeometry& g) {
  auto problem = [](const std::string& name, const std::string& message) {
    return ParameterProblem{"model.rigid_rotor." + name, message};
  };
  if (!(g.transverse_inertia > 0) || !std::isfinite(g.transverse_inertia))
    return problem("transverse_inertia", "must be > 0");
  if (!std::isfinite(g.upper_tdb_height)) return problem("upper_tdb_height", "must be finite");
  if (!std::isfinite(g.lower_tdb_height)) return problem("lower_tdb_height", "must be finite");
  if (!(g.upper_tdb_height > g.lower_tdb_height))
    return problem("lower_tdb_height", "must lie below upper_tdb_height");
  if (!(g.couple_unbalance >= 0 && g.couple_unbalance < 0.1))
    return problem("couple_unbalance", "must lie in [0, 0.1) rad (a small tilt of the principal axis)");
  if (!std::isfinite(g.couple_unbalance_phase)) return problem("couple_unbalance_phase", "must be finite");
  return std::nullopt;
}

}  // namespace tdb
