#include "core/rigid_rotor_model.h"

#include <algorithm>
#include <cmath>

#include "core/smooth_sign.h"

namespace tdb {
namespace {

int PlaneOffset(int k) { return kRigidRotorStates + k * kPlaneStateSize; }

// A bearing plane's model: without the rotor's unbalance and braking, which the rigid rotor applies once, so that
// the plane's rotor rates are its contact loads over the mass and the polar inertia (what Jacobian reads from them)
ModelParameters PlaneModel(ModelParameters plane) {
  plane.rotor.eccentricity = 0;
  plane.braking = BrakingParameters{};
  return plane;
}

}  // namespace

RigidRotorModel::RigidRotorModel(const ModelParameters& model)
    : planes_{TouchdownModel(PlaneModel(model)), TouchdownModel(PlaneModel(LowerBearingModel(model)))},
      rotor_(model.rotor),
      braking_(model.braking) {}

RigidState RigidRotorModel::InitialState() const {
  RigidState y = RigidState::Zero();
  for (int k = 0; k < kPlanes; ++k) {
    const State plane = planes_[static_cast<std::size_t>(k)].InitialState();
    for (int i = 0; i < kPlaneStateSize; ++i) y[PlaneOffset(k) + i] = plane[kPlaneStates[static_cast<std::size_t>(i)]];
  }
  // the upper plane's shoulder starts c_a above its ring's end face, as in the single-plane model
  const State upper = planes_[0].InitialState();
  y[kRigidZ] = upper[kZ];
  const double omega = planes_[0].parameters().rotor.drop_speed;
  y[kRigidOmega] = omega;
  if (rotor_.release == RotorRelease::kOrbit) {
    // the journals on forward synchronous orbits at the planes, the upper one at angle 0 (the static unbalance's at
    // t = 0), the lower one release_orbit_phase ahead; the axis through both: theta_y = (x_u - x_l) / (h_u - h_l),
    // x = x_u - h_u theta_y, theta_x = -(y_u - y_l) / (h_u - h_l), y = y_u + h_u theta_x; the rates alike
    const double hu = rotor_.upper_tdb_height, hl = rotor_.lower_tdb_height;
    const double ru = rotor_.release_orbit_upper, rl = rotor_.release_orbit_lower, phase = rotor_.release_orbit_phase;
    const double xu = ru, yu = 0, vxu = 0, vyu = ru * omega;
    const double xl = rl * std::cos(phase), yl = rl * std::sin(phase);
    const double vxl = -rl * omega * std::sin(phase), vyl = rl * omega * std::cos(phase);
    y[kRigidTiltY] = (xu - xl) / (hu - hl);
    y[kRigidX] = xu - hu * y[kRigidTiltY];
    y[kRigidTiltX] = -(yu - yl) / (hu - hl);
    y[kRigidY] = yu + hu * y[kRigidTiltX];
    y[kRigidTiltRateY] = (vxu - vxl) / (hu - hl);
    y[kRigidVx] = vxu - hu * y[kRigidTiltRateY];
    y[kRigidTiltRateX] = -(vyu - vyl) / (hu - hl);
    y[kRigidVy] = vyu + hu * y[kRigidTiltRateX];
  }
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
  const RotorParameters& r = rotor_;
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
  const double braking = -BrakingTorqueMagnitude(braking_, omega) * SmoothSign(omega, p.tdb.drag.regularization_speed);
  f[0].dissipation[kBraking] = -braking * omega;
  f[1].dissipation[kBraking] = 0;

  // couple unbalance: the principal axis tilted by chi towards u = (-sin, cos)(theta + phase) in (theta_x,
  // theta_y) coordinates; its inertia moment on the geometric axis and the reaction on the spin
  const double ip = r.polar_inertia, it = rotor_.transverse_inertia;
  const double chi = rotor_.couple_unbalance;
  const double psi = y[kRigidTheta] + rotor_.couple_unbalance_phase;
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

void RigidRotorModel::Jacobian(const double* y, const RigidContactModes& modes, double* jacobian) const {
  using Row = Eigen::Matrix<double, 1, kRigidStateSize>;
  Eigen::Map<Eigen::Matrix<double, kRigidStateSize, kRigidStateSize>> jac(jacobian);
  jac.setZero();
  const RotorParameters& r = rotor_;
  const double m = r.mass, ip = r.polar_inertia, it = r.transverse_inertia;
  const ModelParameters& p = planes_[0].parameters();

  // the planes: their rings' rows, and the gradients of their loads on the rotor (the plane models carry no
  // unbalance and no braking: their rotor rates are F/m and M/I_p)
  Row d_fx = Row::Zero(), d_fy = Row::Zero(), d_fa = Row::Zero(), d_moment = Row::Zero();
  Row d_tilt_x = Row::Zero(), d_tilt_y = Row::Zero();
  double fx = 0, fy = 0, spin_moment = 0;
  for (int k = 0; k < kPlanes; ++k) {
    const std::size_t kk = static_cast<std::size_t>(k);
    const double h = plane_height(k);
    State plane_y;
    PlaneState(k, y, plane_y.data());
    Eigen::Matrix<double, kStateSize, kStateSize> plane_jac;
    planes_[kk].Jacobian(plane_y.data(), modes.plane[kk], plane_jac.data());
    // chained = plane_jac * d(plane_y)/dy, the sparse linear map of PlaneState applied column by column (the
    // other plane's columns stay zero)
    Eigen::Matrix<double, kStateSize, kRigidStateSize> chained = Eigen::Matrix<double, kStateSize, kRigidStateSize>::Zero();
    chained.col(kRigidX) = plane_jac.col(kX);
    chained.col(kRigidY) = plane_jac.col(kY);
    chained.col(kRigidTiltX) = -h * plane_jac.col(kY);
    chained.col(kRigidTiltY) = h * plane_jac.col(kX);
    chained.col(kRigidZ) = plane_jac.col(kZ);
    chained.col(kRigidTheta) = plane_jac.col(kThetaR);
    chained.col(kRigidVx) = plane_jac.col(kVx);
    chained.col(kRigidVy) = plane_jac.col(kVy);
    chained.col(kRigidTiltRateX) = -h * plane_jac.col(kVy);
    chained.col(kRigidTiltRateY) = h * plane_jac.col(kVx);
    chained.col(kRigidVz) = plane_jac.col(kVz);
    chained.col(kRigidOmega) = plane_jac.col(kOmegaR);
    for (int i = 0; i < kPlaneStateSize; ++i)
      chained.col(PlaneOffset(k) + i) = plane_jac.col(kPlaneStates[static_cast<std::size_t>(i)]);
    for (int i = 0; i < kPlaneStateSize; ++i)
      jac.row(PlaneOffset(k) + i) = chained.row(kPlaneStates[static_cast<std::size_t>(i)]);
    const Row dfx_k = m * chained.row(kVx), dfy_k = m * chained.row(kVy);
    d_fx += dfx_k;
    d_fy += dfy_k;
    d_fa += m * chained.row(kVz);
    d_moment += ip * chained.row(kOmegaR);
    d_tilt_x -= h * dfy_k;
    d_tilt_y += h * dfx_k;
    ForceEvaluation f;
    planes_[kk].Forces(plane_y.data(), modes.plane[kk], &f);
    fx += f.rotor_force_x;
    fy += f.rotor_force_y;
    spin_moment += f.rotor_moment;
  }

  const double omega = y[kRigidOmega];
  const double theta = y[kRigidTheta];
  const double e = r.eccentricity;
  const double cos_t = std::cos(theta), sin_t = std::sin(theta);
  // run-down braking -B(|w|) S(w): d/dw = -(B'(|w|) sgn(w) S + B S'), as the single-plane model's
  const double width = p.tdb.drag.regularization_speed;
  double slope = 0;
  const double magnitude = BrakingTorqueMagnitude(braking_, omega, &slope);
  const double braking = -magnitude * SmoothSign(omega, width);
  const double d_braking = -(slope * (omega >= 0 ? 1.0 : -1.0) * SmoothSign(omega, width) +
                             magnitude * SmoothSignDerivative(omega, width));
  // the couple unbalance
  const double chi = r.couple_unbalance, psi = theta + r.couple_unbalance_phase;
  const double ux = -std::sin(psi), uy = std::cos(psi);
  const double dux = -std::cos(psi), duy = -std::sin(psi);  // du/dpsi
  const double wx = y[kRigidTiltRateX], wy = y[kRigidTiltRateY];
  const double k_couple = (ip - it) * chi;

  // spin: I_p theta_dd = M + B - e (cos F_y - sin F_x) - k_couple Omega (u . w)
  const double couple_reaction = k_couple * omega * (ux * wx + uy * wy);
  const double theta_dd = (spin_moment + braking - e * (cos_t * fy - sin_t * fx) - couple_reaction) / ip;
  Row d_theta_dd = d_moment - e * (cos_t * d_fy - sin_t * d_fx);
  d_theta_dd[kRigidTheta] += e * (sin_t * fy + cos_t * fx) - k_couple * omega * (dux * wx + duy * wy);
  d_theta_dd[kRigidOmega] += d_braking - k_couple * (ux * wx + uy * wy);
  d_theta_dd[kRigidTiltRateX] -= k_couple * omega * ux;
  d_theta_dd[kRigidTiltRateY] -= k_couple * omega * uy;
  d_theta_dd /= ip;

  const double w2 = omega * omega;
  Row d_ax = d_fx / m + e * sin_t * d_theta_dd;
  d_ax[kRigidTheta] += e * (-sin_t * w2 + cos_t * theta_dd);
  d_ax[kRigidOmega] += e * 2 * cos_t * omega;
  Row d_ay = d_fy / m - e * cos_t * d_theta_dd;
  d_ay[kRigidTheta] += e * (cos_t * w2 + sin_t * theta_dd);
  d_ay[kRigidOmega] += e * 2 * sin_t * omega;

  // tilts: I_t theta_x_dd = M_x + M_c,x - I_p Omega w_y, I_t theta_y_dd = M_y + M_c,y + I_p Omega w_x, with
  // M_c = -k_couple Omega^2 u
  Row d_tx = d_tilt_x, d_ty = d_tilt_y;
  d_tx[kRigidOmega] += -k_couple * 2 * omega * ux - ip * wy;
  d_tx[kRigidTheta] += -k_couple * w2 * dux;
  d_tx[kRigidTiltRateY] -= ip * omega;
  d_ty[kRigidOmega] += -k_couple * 2 * omega * uy + ip * wx;
  d_ty[kRigidTheta] += -k_couple * w2 * duy;
  d_ty[kRigidTiltRateX] += ip * omega;

  jac(kRigidX, kRigidVx) = 1;
  jac(kRigidY, kRigidVy) = 1;
  jac(kRigidTiltX, kRigidTiltRateX) = 1;
  jac(kRigidTiltY, kRigidTiltRateY) = 1;
  jac(kRigidZ, kRigidVz) = 1;
  jac(kRigidTheta, kRigidOmega) = 1;
  jac.row(kRigidVx) = d_ax;
  jac.row(kRigidVy) = d_ay;
  jac.row(kRigidTiltRateX) = d_tx / it;
  jac.row(kRigidTiltRateY) = d_ty / it;
  jac.row(kRigidVz) = d_fa / m;
  jac.row(kRigidOmega) = d_theta_dd;
}

void RigidRotorModel::Dissipation(const double* y, const RigidContactModes& modes, double* q) const {
  for (int k = 0; k < kPlanes; ++k) {
    State plane_y;
    PlaneState(k, y, plane_y.data());
    ForceEvaluation f;
    planes_[static_cast<std::size_t>(k)].Forces(plane_y.data(), modes.plane[static_cast<std::size_t>(k)], &f);
    for (int m = 0; m < kDissipationSize; ++m) q[k * kDissipationSize + m] = f.dissipation[m];
  }
  const double omega = y[kRigidOmega];
  const double braking = -BrakingTorqueMagnitude(braking_, omega) *
                         SmoothSign(omega, planes_[0].parameters().tdb.drag.regularization_speed);
  q[kBraking] = -braking * omega;
  q[kDissipationSize + kBraking] = 0;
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
  const RotorParameters& r = rotor_;
  const double e = r.eccentricity, w = y[kRigidOmega];
  const double vgx = y[kRigidVx] - e * std::sin(y[kRigidTheta]) * w;
  const double vgy = y[kRigidVy] + e * std::cos(y[kRigidTheta]) * w;
  double energy = 0.5 * r.mass * (vgx * vgx + vgy * vgy + y[kRigidVz] * y[kRigidVz]) +
                  0.5 * rotor_.transverse_inertia *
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
  const double lever = std::max({std::abs(rotor_.upper_tdb_height), std::abs(rotor_.lower_tdb_height), 1e-3});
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

}  // namespace tdb
