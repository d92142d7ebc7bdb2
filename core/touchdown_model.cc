#include "core/touchdown_model.h"

#include <algorithm>
#include <cmath>

#include "core/bearing_drag.h"
#include "core/smooth_sign.h"

namespace tdb {

TouchdownModel::TouchdownModel(const ModelParameters& model)
    : p_(model),
      radial_law_(RadialContactCoefficients(model.contact)),
      axial_law_(AxialContactCoefficients(model.contact)),
      end_face_(EndFaceQuadrature::Default(EndFaceInnerRadius(model.tdb), EndFaceOuterRadius(model.tdb))),
      thermal_(model),
      journal_radius_(JournalRadius(model.tdb)),
      ring_inertia_(model.tdb.inner_ring_inertia.value()),
      static_load_rating_(model.tdb.balls.static_load_rating.value()) {}

State TouchdownModel::InitialState() const {
  const TdbParameters& t = p_.tdb;
  const double g = p_.environment.gravity;
  State y = State::Zero();
  // rings hang at rest on their springs: the support carries both rings, the ball set the inner ring
  y[kZo] = -(t.inner_ring_mass + t.outer_ring_mass) * g / t.support.axial_stiffness;
  y[kZi] = y[kZo] - t.inner_ring_mass * g / t.balls.axial_stiffness;
  // the rotor shoulder starts c_a above the ring's end face (delta_a = z_i - z - c_a = -c_a)
  y[kZ] = y[kZi];
  y[kOmegaR] = p_.rotor.drop_speed;
  return y;  // temperatures start at ambient: zero rise
}

void TouchdownModel::Penetrations(const double* y, double* radial, double* axial) const {
  const double rho_x = y[kX] - y[kXi];
  const double rho_y = y[kY] - y[kYi];
  *radial = std::hypot(rho_x, rho_y) - p_.tdb.radial_clearance;
  *axial = y[kZi] - y[kZ] - p_.tdb.axial_clearance;
}

void TouchdownModel::ContactForces(const double* y, const ContactModes& modes, double* radial,
                                   double* axial) const {
  *radial = 0;
  *axial = 0;
  const double rho_x = y[kX] - y[kXi];
  const double rho_y = y[kY] - y[kYi];
  const double rho = std::hypot(rho_x, rho_y);
  if (modes.radial && rho > 0) {
    const double rate = (rho_x * (y[kVx] - y[kVxi]) + rho_y * (y[kVy] - y[kVyi])) / rho;
    *radial = EvaluateContact(radial_law_, rho - p_.tdb.radial_clearance, rate, modes.radial_impact_speed).total;
  }
  if (modes.axial) {
    const double delta = y[kZi] - y[kZ] - p_.tdb.axial_clearance;
    *axial = EvaluateContact(axial_law_, delta, y[kVzi] - y[kVz], modes.axial_impact_speed).total;
  }
}

void TouchdownModel::Derivatives(const double* y, const ContactModes& modes, double* ydot,
                                 ForceEvaluation* forces) const {
  Evaluate(y, modes, ydot, forces, true);
}

void TouchdownModel::Forces(const double* y, const ContactModes& modes, ForceEvaluation* forces) const {
  State unused;
  Evaluate(y, modes, unused.data(), forces, false);
}

void TouchdownModel::Evaluate(const double* y, const ContactModes& modes, double* ydot, ForceEvaluation* forces,
                              bool temperature_rates) const {
  const RotorParameters& r = p_.rotor;
  const TdbParameters& t = p_.tdb;
  const ContactParameters& c = p_.contact;
  const double g = p_.environment.gravity;
  ForceEvaluation local;
  ForceEvaluation& f = forces ? *forces : local;
  f = ForceEvaluation{};

  // kinematics of the journal relative to the inner ring: rho = journal - ring centre, n = rho/|rho|
  const double rho_x = y[kX] - y[kXi];
  const double rho_y = y[kY] - y[kYi];
  // a plain square root, not std::hypot (~20 ns): lengths of the order of the clearance neither overflow nor,
  // where it matters, underflow when squared (a rho whose square underflows is 0 and takes the rho > 0 guards)
  const double rho = std::sqrt(rho_x * rho_x + rho_y * rho_y);
  const double dvx = y[kVx] - y[kVxi];
  const double dvy = y[kVy] - y[kVyi];
  const double omega_r = y[kOmegaR];
  const double omega_b = y[kOmegaB];

  // forces and moments on the rotor (at the journal centre) from both contacts
  double fx = 0, fy = 0, rotor_moment = 0;
  // forces and moment on the inner ring from both contacts
  double ring_fx = 0, ring_fy = 0, ring_fz = 0, ring_moment = 0;

  // radial contact (docs/MODEL.md §2) with Coulomb friction at the contact point (docs/MODEL.md §3)
  f.radial_penetration = rho - t.radial_clearance;
  if (modes.radial && rho > 0) {
    const double nx = rho_x / rho, ny = rho_y / rho;
    const double tx = -ny, ty = nx;  // t = z x n, the forward tangent
    const double rate = nx * dvx + ny * dvy;
    const ContactForce normal = EvaluateContact(radial_law_, f.radial_penetration, rate, modes.radial_impact_speed);
    f.radial_force = normal.total;
    f.dissipation[kContactDampingRadial] = (normal.total - normal.elastic) * rate;

    // surface speeds at the contact point P: rotor v_J + omega_r R_r t, ring v_i + omega_b (|rho| + R_r) t
    const double ring_lever = rho + journal_radius_;
    const double true_slip = tx * dvx + ty * dvy + omega_r * journal_radius_ - omega_b * ring_lever;
    double slip = true_slip;
    if (c.slip_velocity == SlipVelocityModel::kPaperLiteral) {
      // paper §4: V_r = rho alpha_dot + R_r theta_dot_r, V_b = R_1 theta_dot_b, with rho and alpha of the
      // journal in the housing frame (the ring centre assumed fixed on the axis)
      const double rj = std::hypot(y[kX], y[kY]);
      const double tangential = rj > 0 ? (y[kX] * y[kVy] - y[kY] * y[kVx]) / rj : 0.0;
      slip = tangential + journal_radius_ * omega_r - EndFaceInnerRadius(t) * omega_b;
    }
    f.slip_velocity = slip;
    f.friction_force = -c.friction * f.radial_force * SmoothSign(slip, c.regularization_velocity);
    // the power is taken on the true slip, so the audit closes for either slip model
    f.dissipation[kFrictionRadial] = -f.friction_force * true_slip;

    fx += -f.radial_force * nx + f.friction_force * tx;
    fy += -f.radial_force * ny + f.friction_force * ty;
    // docs/MODEL.md §3: the friction moment R_r F_t about the journal centre, missing from the paper's printed equation
    rotor_moment += journal_radius_ * f.friction_force;
    ring_fx -= -f.radial_force * nx + f.friction_force * tx;
    ring_fy -= -f.radial_force * ny + f.friction_force * ty;
    ring_moment -= ring_lever * f.friction_force;
  }

  // axial contact on the end face, with its friction integral (paper §2.2)
  f.axial_penetration = y[kZi] - y[kZ] - t.axial_clearance;
  if (modes.axial) {
    const double rate = y[kVzi] - y[kVz];
    const ContactForce normal = EvaluateContact(axial_law_, f.axial_penetration, rate, modes.axial_impact_speed);
    f.axial_force = normal.total;
    f.dissipation[kContactDampingAxial] = (normal.total - normal.elastic) * rate;
    ring_fz -= f.axial_force;

    if (f.axial_force > 0 && c.friction > 0) {
      // translational slip of the rotor material point above the ring centre: U = v_J - v_i - omega_r z x rho
      const Eigen::Vector2d slip(dvx + omega_r * rho_y, dvy - omega_r * rho_x);
      const EndFaceFriction face = EvaluateEndFaceFriction(end_face_, f.axial_force, c.friction, slip,
                                                           omega_r - omega_b, c.regularization_velocity,
                                                           c.end_face_in_plane_friction);
      f.end_face_torque = face.torque_on_rotor;
      f.dissipation[kFrictionEndFace] = -face.power;
      fx += face.force_on_rotor.x();
      fy += face.force_on_rotor.y();
      // moment about the journal centre = moment about the ring centre - rho x F
      rotor_moment += face.torque_on_rotor - (rho_x * face.force_on_rotor.y() - rho_y * face.force_on_rotor.x());
      ring_fx -= face.force_on_rotor.x();
      ring_fy -= face.force_on_rotor.y();
      ring_moment -= face.torque_on_rotor;
    }
  }

  // ball set between the rings and support to the housing (linear springs and dampers, Figure 2)
  const BallSetParameters& b = t.balls;
  const SupportParameters& s = t.support;
  const double ball_dx = y[kXi] - y[kXo], ball_dy = y[kYi] - y[kYo], ball_dz = y[kZi] - y[kZo];
  const double ball_vx = y[kVxi] - y[kVxo], ball_vy = y[kVyi] - y[kVyo], ball_vz = y[kVzi] - y[kVzo];
  const double ball_fx = -b.radial_stiffness * ball_dx - b.radial_damping * ball_vx;  // on the inner ring
  const double ball_fy = -b.radial_stiffness * ball_dy - b.radial_damping * ball_vy;
  const double ball_fz = -b.axial_stiffness * ball_dz - b.axial_damping * ball_vz;
  const double support_fx = -s.radial_stiffness * y[kXo] - s.radial_damping * y[kVxo];  // on the outer ring
  const double support_fy = -s.radial_stiffness * y[kYo] - s.radial_damping * y[kVyo];
  const double support_fz = -s.axial_stiffness * y[kZo] - s.axial_damping * y[kVzo];
  f.dissipation[kBallDamping] =
      b.radial_damping * (ball_vx * ball_vx + ball_vy * ball_vy) + b.axial_damping * ball_vz * ball_vz;
  f.dissipation[kSupportDamping] = s.radial_damping * (y[kVxo] * y[kVxo] + y[kVyo] * y[kVyo]) +
                                   s.axial_damping * y[kVzo] * y[kVzo];

  // bearing drag on the inner ring (docs/MODEL.md §4) from the spring loads through the ball set, with the thermally
  // induced load F_th as an extra axial preload of the pair (paper §2.3)
  const bool thermal_on = p_.thermal.enabled;
  BearingLoad load;
  load.radial = b.radial_stiffness * std::sqrt(ball_dx * ball_dx + ball_dy * ball_dy);
  load.axial = b.axial_stiffness * std::abs(ball_dz);
  double temperature[kThermalNodes];
  for (int node = 0; node < kThermalNodes; ++node)
    temperature[node] = p_.thermal.ambient_temperature + y[kFirstTemperature + node];
  if (thermal_on && p_.thermal.expansion_load) {
    f.thermal_load = thermal_.ThermalLoad(temperature);
    load.axial += f.thermal_load;
  }
  f.bearing_load = load.radial + load.axial;
  const double drag = DragTorqueMagnitude(t.drag, t.pitch_diameter, static_load_rating_, std::abs(omega_b), load);
  f.drag_torque = -drag * SmoothSign(omega_b, t.drag.regularization_speed);
  f.dissipation[kBearingDrag] = -f.drag_torque * omega_b;
  ring_moment += f.drag_torque;

  // rotor (paper §2.2 with journal coordinates): with M the moment about the journal centre,
  //   J theta_dd = M - e (cos(theta) F_y - sin(theta) F_x)      (the mass-centre moment of the journal forces)
  //   x_dd = F_x/m + e cos(theta) theta_d^2 + e sin(theta) theta_dd
  //   y_dd = F_y/m + e sin(theta) theta_d^2 - e cos(theta) theta_dd
  // which is the paper's Lagrange system m[x_dd - e sin theta_dd - e cos theta_d^2] = F_x, ..., solved for
  // the accelerations; the paper's printed spin equation lacks R_r F_t (docs/MODEL.md §3), included in M here.
  // run-down braking on the rotor (docs/MODEL.md §14): against the spin, its work leaves the system elsewhere
  f.rotor_force_x = fx;
  f.rotor_force_y = fy;
  f.rotor_moment = rotor_moment;
  const double braking = -BrakingTorqueMagnitude(p_.braking, omega_r) * SmoothSign(omega_r, t.drag.regularization_speed);
  rotor_moment += braking;
  f.dissipation[kBraking] = -braking * omega_r;
  const double e = r.eccentricity;
  const double cos_t = std::cos(y[kThetaR]), sin_t = std::sin(y[kThetaR]);
  const double theta_dd = (rotor_moment - e * (cos_t * fy - sin_t * fx)) / r.polar_inertia;
  const double w2 = omega_r * omega_r;
  ydot[kX] = y[kVx];
  ydot[kY] = y[kVy];
  ydot[kZ] = y[kVz];
  ydot[kThetaR] = omega_r;
  ydot[kVx] = fx / r.mass + e * (cos_t * w2 + sin_t * theta_dd);
  ydot[kVy] = fy / r.mass + e * (sin_t * w2 - cos_t * theta_dd);
  ydot[kVz] = f.axial_force / r.mass - g;
  ydot[kOmegaR] = theta_dd;

  // inner ring
  const double mi = t.inner_ring_mass;
  ydot[kXi] = y[kVxi];
  ydot[kYi] = y[kVyi];
  ydot[kZi] = y[kVzi];
  ydot[kVxi] = (ring_fx + ball_fx) / mi;
  ydot[kVyi] = (ring_fy + ball_fy) / mi;
  ydot[kVzi] = (ring_fz + ball_fz) / mi - g;
  ydot[kOmegaB] = ring_moment / ring_inertia_;

  // outer ring
  const double mo = t.outer_ring_mass;
  ydot[kXo] = y[kVxo];
  ydot[kYo] = y[kVyo];
  ydot[kZo] = y[kVzo];
  ydot[kVxo] = (support_fx - ball_fx) / mo;
  ydot[kVyo] = (support_fy - ball_fy) / mo;
  ydot[kVzo] = (support_fz - ball_fz) / mo - g;

  // heat network fed by the dissipation (docs/MODEL.md §5)
  if (!temperature_rates) return;
  if (thermal_on) {
    HeatSources heat;
    heat.rubbing = f.dissipation[kFrictionRadial] + f.dissipation[kFrictionEndFace] +
                   f.dissipation[kContactDampingRadial] + f.dissipation[kContactDampingAxial];
    heat.bearing_drag = f.dissipation[kBearingDrag];
    heat.ball_damping = f.dissipation[kBallDamping];
    heat.support_damping = f.dissipation[kSupportDamping];
    thermal_.TemperatureRates(temperature, heat, omega_r, omega_b, ydot + kFirstTemperature);
  } else {
    for (int node = 0; node < kThermalNodes; ++node) ydot[kFirstTemperature + node] = 0;
  }
}

void TouchdownModel::RootFunctions(const double* y, const ContactModes& modes, double* g) const {
  Penetrations(y, &g[kRootRadialGap], &g[kRootAxialGap]);
  // the clip switch only matters inside a contact; elsewhere a constant keeps it silent
  g[kRootRadialClip] = 1.0;
  g[kRootAxialClip] = 1.0;
  if (modes.radial) {
    const double rho_x = y[kX] - y[kXi], rho_y = y[kY] - y[kYi];
    const double rho = std::hypot(rho_x, rho_y);
    if (rho > 0) {
      const double rate = (rho_x * (y[kVx] - y[kVxi]) + rho_y * (y[kVy] - y[kVyi])) / rho;
      g[kRootRadialClip] = ContactClipSwitch(radial_law_, g[kRootRadialGap], rate, modes.radial_impact_speed);
    }
  }
  if (modes.axial) {
    g[kRootAxialClip] =
        ContactClipSwitch(axial_law_, g[kRootAxialGap], y[kVzi] - y[kVz], modes.axial_impact_speed);
  }
  const DragParameters& drag = p_.tdb.drag;
  g[kRootDragLaw] = drag.model == DragModel::kPalmgren && drag.viscosity > 0
                        ? drag.viscosity * std::abs(y[kOmegaB]) - kPalmgrenSwitchViscositySpeed
                        : 1.0;
}

double TouchdownModel::MechanicalEnergy(const double* y, const ContactModes& modes) const {
  const RotorParameters& r = p_.rotor;
  const double e = r.eccentricity;
  const double w = y[kOmegaR];
  // rotor: mass centre velocity v_G = v_J + e w (-sin, cos)
  const double vgx = y[kVx] - e * std::sin(y[kThetaR]) * w;
  const double vgy = y[kVy] + e * std::cos(y[kThetaR]) * w;
  const double kinetic = 0.5 * r.mass * (vgx * vgx + vgy * vgy + y[kVz] * y[kVz]) + 0.5 * r.polar_inertia * w * w;
  return kinetic + p_.environment.gravity * r.mass * y[kZ] + BearingEnergy(y, modes);
}

double TouchdownModel::BearingEnergy(const double* y, const ContactModes& modes) const {
  const TdbParameters& t = p_.tdb;
  const double kinetic =
      0.5 * t.inner_ring_mass * (y[kVxi] * y[kVxi] + y[kVyi] * y[kVyi] + y[kVzi] * y[kVzi]) +
      0.5 * ring_inertia_ * y[kOmegaB] * y[kOmegaB] +
      0.5 * t.outer_ring_mass * (y[kVxo] * y[kVxo] + y[kVyo] * y[kVyo] + y[kVzo] * y[kVzo]);
  const double potential = p_.environment.gravity * (t.inner_ring_mass * y[kZi] + t.outer_ring_mass * y[kZo]);

  const BallSetParameters& b = t.balls;
  const SupportParameters& s = t.support;
  const double bdx = y[kXi] - y[kXo], bdy = y[kYi] - y[kYo], bdz = y[kZi] - y[kZo];
  double elastic = 0.5 * b.radial_stiffness * (bdx * bdx + bdy * bdy) + 0.5 * b.axial_stiffness * bdz * bdz +
                   0.5 * s.radial_stiffness * (y[kXo] * y[kXo] + y[kYo] * y[kYo]) +
                   0.5 * s.axial_stiffness * y[kZo] * y[kZo];
  double radial = 0, axial = 0;
  Penetrations(y, &radial, &axial);
  if (modes.radial) elastic += ContactElasticEnergy(radial_law_, radial);
  if (modes.axial) elastic += ContactElasticEnergy(axial_law_, axial);
  return kinetic + potential + elastic;
}

ContactModes TouchdownModel::ModesAt(const double* y) const {
  ContactModes modes;
  double radial = 0, axial = 0;
  Penetrations(y, &radial, &axial);
  modes.radial = radial > 0;
  modes.axial = axial > 0;
  return modes;
}

State TouchdownModel::StateScales() const {
  const TdbParameters& t = p_.tdb;
  // positions on the scale of the clearances, rates on the scale of an orbit at the clearance at the drop
  // speed (or at 100 rad/s for a drop without spin), spins on the drop speed
  const double length = std::min(t.radial_clearance, t.axial_clearance);
  const double spin = std::max(p_.rotor.drop_speed, 100.0);
  const double speed = length * spin;
  State scale;
  for (int i : {kX, kY, kZ, kXi, kYi, kZi, kXo, kYo, kZo}) scale[i] = length;
  for (int i : {kVx, kVy, kVz, kVxi, kVyi, kVzi, kVxo, kVyo, kVzo}) scale[i] = speed;
  scale[kThetaR] = 1.0;
  scale[kOmegaR] = spin;
  scale[kOmegaB] = spin;
  for (int node = 0; node < kThermalNodes; ++node) scale[kFirstTemperature + node] = 1.0;  // kelvin
  return scale;
}

}  // namespace tdb

namespace tdb {
namespace {

// Row vector of partial derivatives. The contact loads, the drag and the braking depend only on the states
// kX .. kOmegaB (the rotor's and both rings' positions, the rotor's and the inner ring's rates and spins), the
// first 18 of the state: their gradients are kept on those (a third less arithmetic than on all 26, in the
// Jacobian's hottest part) and copied into the head of the full rows at the end.
constexpr int kGradientSize = kOmegaB + 1;
static_assert(kGradientSize == 18 && kVxo == kGradientSize, "the gradients cover the states before kVxo");
using Gradient = Eigen::Matrix<double, 1, kGradientSize>;

}  // namespace

void TouchdownModel::Jacobian(const double* y, const ContactModes& modes, double* jacobian) const {
  const RotorParameters& r = p_.rotor;
  const TdbParameters& t = p_.tdb;
  const ContactParameters& c = p_.contact;
  Eigen::Map<Eigen::Matrix<double, kStateSize, kStateSize>> jac(jacobian);
  jac.setZero();

  // the contact loads G: force on the rotor (fx, fy, fa), moment on the rotor about the journal centre (mr),
  // moment on the inner ring (mb); the ring takes -fx, -fy, -fa. Their values and gradients:
  double fx = 0, fy = 0, fa = 0, mr = 0, mb = 0;
  Gradient dfx = Gradient::Zero(), dfy = Gradient::Zero(), dfa = Gradient::Zero();
  Gradient dmr = Gradient::Zero(), dmb = Gradient::Zero();

  const double rho_x = y[kX] - y[kXi], rho_y = y[kY] - y[kYi];
  // plain square roots rather than std::hypot (~20 ns each): lengths of the order of the clearance cannot
  // overflow or underflow, and a last-bit difference from Derivatives' value is nothing to a Newton matrix
  const double rho = std::sqrt(rho_x * rho_x + rho_y * rho_y);
  const double dvx = y[kVx] - y[kVxi], dvy = y[kVy] - y[kVyi];
  const double omega_r = y[kOmegaR], omega_b = y[kOmegaB];
  // gradients of the relative coordinates
  Gradient d_rho_x = Gradient::Zero(), d_rho_y = Gradient::Zero(), d_dvx = Gradient::Zero(),
           d_dvy = Gradient::Zero();
  d_rho_x[kX] = 1, d_rho_x[kXi] = -1;
  d_rho_y[kY] = 1, d_rho_y[kYi] = -1;
  d_dvx[kVx] = 1, d_dvx[kVxi] = -1;
  d_dvy[kVy] = 1, d_dvy[kVyi] = -1;

  if (modes.radial && rho > 0) {
    const double nx = rho_x / rho, ny = rho_y / rho;
    const double tx = -ny, ty = nx;
    // dn = (I - n n^T) d(rho) / |rho|; dt = R dn with R the quarter turn
    const Gradient d_r = nx * d_rho_x + ny * d_rho_y;
    const Gradient d_nx = ((1 - nx * nx) * d_rho_x - nx * ny * d_rho_y) / rho;
    const Gradient d_ny = (-nx * ny * d_rho_x + (1 - ny * ny) * d_rho_y) / rho;
    const Gradient d_tx = -d_ny, d_ty = d_nx;
    const double rate = nx * dvx + ny * dvy;
    const Gradient d_rate = dvx * d_nx + dvy * d_ny + nx * d_dvx + ny * d_dvy;
    const ContactForce normal = EvaluateContact(radial_law_, rho - t.radial_clearance, rate, modes.radial_impact_speed);
    const Gradient d_fr = normal.d_total_d_delta * d_r + normal.d_total_d_rate * d_rate;

    const double ring_lever = rho + journal_radius_;
    double slip;
    Gradient d_slip;
    if (c.slip_velocity == SlipVelocityModel::kPaperLiteral) {
      const double rj = std::sqrt(y[kX] * y[kX] + y[kY] * y[kY]);
      const double r1 = EndFaceInnerRadius(t);
      const double tangential = rj > 0 ? (y[kX] * y[kVy] - y[kY] * y[kVx]) / rj : 0.0;
      slip = tangential + journal_radius_ * omega_r - r1 * omega_b;
      d_slip.setZero();
      if (rj > 0) {
        d_slip[kX] = y[kVy] / rj - tangential * y[kX] / (rj * rj);
        d_slip[kY] = -y[kVx] / rj - tangential * y[kY] / (rj * rj);
        d_slip[kVx] = -y[kY] / rj;
        d_slip[kVy] = y[kX] / rj;
      }
      d_slip[kOmegaR] += journal_radius_;
      d_slip[kOmegaB] -= r1;
    } else {
      slip = tx * dvx + ty * dvy + omega_r * journal_radius_ - omega_b * ring_lever;
      d_slip = dvx * d_tx + dvy * d_ty + tx * d_dvx + ty * d_dvy - omega_b * d_r;
      d_slip[kOmegaR] += journal_radius_;
      d_slip[kOmegaB] -= ring_lever;
    }
    const double sign = SmoothSign(slip, c.regularization_velocity);
    const double ft = -c.friction * normal.total * sign;
    const Gradient d_ft = -c.friction * (sign * d_fr +
                                         normal.total * SmoothSignDerivative(slip, c.regularization_velocity) * d_slip);

    fx += -normal.total * nx + ft * tx;
    fy += -normal.total * ny + ft * ty;
    dfx += -nx * d_fr - normal.total * d_nx + tx * d_ft + ft * d_tx;
    dfy += -ny * d_fr - normal.total * d_ny + ty * d_ft + ft * d_ty;
    mr += journal_radius_ * ft;
    dmr += journal_radius_ * d_ft;
    mb -= ring_lever * ft;
    dmb -= ring_lever * d_ft + ft * d_r;
  }

  if (modes.axial) {
    const double delta = y[kZi] - y[kZ] - t.axial_clearance;
    const double rate = y[kVzi] - y[kVz];
    const ContactForce normal = EvaluateContact(axial_law_, delta, rate, modes.axial_impact_speed);
    fa = normal.total;
    dfa[kZi] += normal.d_total_d_delta, dfa[kZ] -= normal.d_total_d_delta;
    dfa[kVzi] += normal.d_total_d_rate, dfa[kVz] -= normal.d_total_d_rate;

    if (fa > 0 && c.friction > 0) {
      // the end-face friction is F_a times a function of (U, dw); its derivatives in those three arguments are
      // analytic (EvaluateEndFaceFrictionDerivatives, checked against central differences in its tests)
      const Eigen::Vector2d slip(dvx + omega_r * rho_y, dvy - omega_r * rho_x);
      const double spin = omega_r - omega_b;
      const EndFaceFrictionDerivatives face = EvaluateEndFaceFrictionDerivatives(
          end_face_, 1.0, c.friction, slip, spin, c.regularization_velocity, c.end_face_in_plane_friction);
      const EndFaceFriction& base = face.value;
      // d(per-unit-load force, torque)/d(Ux, Uy, dw)
      const Eigen::Vector2d dF_dux = face.force_by_slip.col(0);
      const Eigen::Vector2d dF_duy = face.force_by_slip.col(1);
      const Eigen::Vector2d dF_dw = face.force_by_spin;
      const double dT_dux = face.torque_by_slip(0);
      const double dT_duy = face.torque_by_slip(1);
      const double dT_dw = face.torque_by_spin;
      // gradients of U = (dvx + w_r rho_y, dvy - w_r rho_x) and dw = w_r - w_b
      Gradient d_ux = d_dvx + omega_r * d_rho_y, d_uy = d_dvy - omega_r * d_rho_x;
      d_ux[kOmegaR] += rho_y;
      d_uy[kOmegaR] -= rho_x;
      Gradient d_w = Gradient::Zero();
      d_w[kOmegaR] = 1, d_w[kOmegaB] = -1;

      const double ex = fa * base.force_on_rotor.x(), ey = fa * base.force_on_rotor.y();
      const double torque = fa * base.torque_on_rotor;
      const Gradient d_ex = base.force_on_rotor.x() * dfa + fa * (dF_dux.x() * d_ux + dF_duy.x() * d_uy + dF_dw.x() * d_w);
      const Gradient d_ey = base.force_on_rotor.y() * dfa + fa * (dF_dux.y() * d_ux + dF_duy.y() * d_uy + dF_dw.y() * d_w);
      const Gradient d_torque = base.torque_on_rotor * dfa + fa * (dT_dux * d_ux + dT_duy * d_uy + dT_dw * d_w);
      fx += ex, fy += ey;
      dfx += d_ex, dfy += d_ey;
      // moment about the journal centre: T - (rho_x ey - rho_y ex)
      mr += torque - (rho_x * ey - rho_y * ex);
      dmr += d_torque - (ey * d_rho_x + rho_x * d_ey - ex * d_rho_y - rho_y * d_ex);
      mb -= torque;
      dmb -= d_torque;
    }
  }

  // drag torque: its speed dependence (the smooth sign and the M0 law, by a difference quotient in |omega|)
  {
    const BallSetParameters& b = t.balls;
    BearingLoad load;
    const double ball_dx = y[kXi] - y[kXo], ball_dy = y[kYi] - y[kYo];
    load.radial = b.radial_stiffness * std::hypot(ball_dx, ball_dy);
    load.axial = b.axial_stiffness * std::abs(y[kZi] - y[kZo]);
    if (p_.thermal.enabled && p_.thermal.expansion_load) {
      double temperature[kThermalNodes];
      for (int node = 0; node < kThermalNodes; ++node)
        temperature[node] = p_.thermal.ambient_temperature + y[kFirstTemperature + node];
      load.axial += thermal_.ThermalLoad(temperature);
    }
    const double w = std::abs(omega_b);
    const double hw = 1e-7 * std::max(w, 1.0);
    const double drag = DragTorqueMagnitude(t.drag, t.pitch_diameter, static_load_rating_, w, load);
    // difference on the side of Palmgren's branch switch where w lies (never across its 4 % step)
    const bool step_would_cross = t.drag.viscosity * (w + hw) >= kPalmgrenSwitchViscositySpeed &&
                              t.drag.viscosity * w < kPalmgrenSwitchViscositySpeed;
    const double step = step_would_cross ? -std::min(hw, w) : hw;
    const double drag_up =
        step != 0 ? DragTorqueMagnitude(t.drag, t.pitch_diameter, static_load_rating_, w + step, load) : drag;
    const double width = t.drag.regularization_speed;
    const double sign = SmoothSign(omega_b, width);
    // d(-D(|w|) S(w))/dw = -(dD/d|w| sgn(w) S + D S')
    mb += -drag * sign;
    const double slope = step != 0 ? (drag_up - drag) / step : 0.0;
    dmb[kOmegaB] += -(slope * (omega_b < 0 ? -1.0 : 1.0) * sign +
                      drag * SmoothSignDerivative(omega_b, width));
  }

  // run-down braking on the rotor: -B(|w|) S(w), d/dw = -(B'(|w|) sgn(w) S + B S')
  {
    const double omega_r = y[kOmegaR];
    double slope = 0;
    const double torque = BrakingTorqueMagnitude(p_.braking, omega_r, &slope);
    if (torque > 0 || slope > 0) {
      const double width = t.drag.regularization_speed;
      const double sign = SmoothSign(omega_r, width);
      mr += -torque * sign;
      dmr[kOmegaR] += -(slope * (omega_r < 0 ? -1.0 : 1.0) * sign + torque * SmoothSignDerivative(omega_r, width));
    }
  }

  // kinematic rows: d(position)/dt = rate
  for (int i : {kX, kY, kZ, kThetaR, kXi, kYi, kZi, kXo, kYo, kZo}) {
    static const int kRateOf[kStateSize] = {kVx, kVy, kVz, kOmegaR, kVxi, kVyi, kVzi, kVxo, kVyo, kVzo};
    jac(i, kRateOf[i]) = 1.0;
  }

  // rotor rows through the spin equation (see Derivatives)
  const double e = r.eccentricity, m = r.mass, jr = r.polar_inertia;
  const double cos_t = std::cos(y[kThetaR]), sin_t = std::sin(y[kThetaR]);
  const double theta_dd = (mr - e * (cos_t * fy - sin_t * fx)) / jr;
  Gradient d_theta_dd = (dmr - e * (cos_t * dfy - sin_t * dfx)) / jr;
  d_theta_dd[kThetaR] += e * (sin_t * fy + cos_t * fx) / jr;
  const double w2 = omega_r * omega_r;
  Gradient d_ax = dfx / m + e * sin_t * d_theta_dd;
  d_ax[kThetaR] += e * (-sin_t * w2 + cos_t * theta_dd);
  d_ax[kOmegaR] += 2 * e * cos_t * omega_r;
  Gradient d_ay = dfy / m - e * cos_t * d_theta_dd;
  d_ay[kThetaR] += e * (cos_t * w2 + sin_t * theta_dd);
  d_ay[kOmegaR] += 2 * e * sin_t * omega_r;
  jac.row(kVx).head<kGradientSize>() = d_ax;
  jac.row(kVy).head<kGradientSize>() = d_ay;
  jac.row(kVz).head<kGradientSize>() = dfa / m;
  jac.row(kOmegaR).head<kGradientSize>() = d_theta_dd;

  // rings: contact reactions plus the linear ball-set and support terms
  const double mi = t.inner_ring_mass, mo = t.outer_ring_mass;
  const BallSetParameters& b = t.balls;
  const SupportParameters& s = t.support;
  jac.row(kVxi).head<kGradientSize>() = -dfx / mi;
  jac.row(kVyi).head<kGradientSize>() = -dfy / mi;
  jac.row(kVzi).head<kGradientSize>() = -dfa / mi;
  jac.row(kOmegaB).head<kGradientSize>() = dmb / ring_inertia_;
  struct Axis { int pi, vi, po, vo; double kb, cb, ks, cs; };
  const Axis axes[3] = {{kXi, kVxi, kXo, kVxo, b.radial_stiffness, b.radial_damping, s.radial_stiffness, s.radial_damping},
                        {kYi, kVyi, kYo, kVyo, b.radial_stiffness, b.radial_damping, s.radial_stiffness, s.radial_damping},
                        {kZi, kVzi, kZo, kVzo, b.axial_stiffness, b.axial_damping, s.axial_stiffness, s.axial_damping}};
  for (const Axis& a : axes) {
    jac(a.vi, a.pi) += -a.kb / mi, jac(a.vi, a.po) += a.kb / mi;
    jac(a.vi, a.vi) += -a.cb / mi, jac(a.vi, a.vo) += a.cb / mi;
    jac(a.vo, a.pi) += a.kb / mo, jac(a.vo, a.po) += -(a.kb + a.ks) / mo;
    jac(a.vo, a.vi) += a.cb / mo, jac(a.vo, a.vo) += -(a.cb + a.cs) / mo;
  }

  // the heat network's own (linear) rows
  if (p_.thermal.enabled) {
    double network[kThermalNodes * kThermalNodes];
    thermal_.TemperatureJacobian(omega_r, omega_b, network);
    for (int i = 0; i < kThermalNodes; ++i)
      for (int j = 0; j < kThermalNodes; ++j)
        jac(kFirstTemperature + i, kFirstTemperature + j) = network[i * kThermalNodes + j];
  }
}

}  // namespace tdb
