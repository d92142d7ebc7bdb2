// The rotor-TDB mechanics of the paper's §2.2 (Figure 2) as an ODE right-hand side: an immutable model built
// once from resolved parameters, evaluated on plain arrays so that tests can call it without SUNDIALS.
//
// Bodies (docs/MODEL.md §1), housing-fixed frame, z up:
//   rotor      journal centre x, y; axial z; spin angle theta_r (mass centre = journal + e (cos, sin) theta_r)
//   inner ring x_i, y_i, z_i; spin rate omega_b (its angle enters no force, so it is not a state)
//   outer ring x_o, y_o, z_o (no spin)
// Chain: rotor -contact- inner ring -ball set (K_b, C_b)- outer ring -support (K_r, C_r; K_a, C_a)- housing.
#ifndef TDB_CORE_TOUCHDOWN_MODEL_H_
#define TDB_CORE_TOUCHDOWN_MODEL_H_

#include <array>

#include <Eigen/Core>

#include "core/contact_laws.h"
#include "core/end_face_friction.h"
#include "core/parameters.h"
#include "core/thermal_network.h"

namespace tdb {

// State vector layout: positions first, then rates.
enum StateIndex : int {
  kX, kY, kZ, kThetaR,          // rotor journal centre [m], spin angle [rad]
  kXi, kYi, kZi,                // inner ring centre [m]
  kXo, kYo, kZo,                // outer ring centre [m]
  kVx, kVy, kVz, kOmegaR,       // rotor rates [m/s], spin [rad/s]
  kVxi, kVyi, kVzi, kOmegaB,    // inner ring rates [m/s], spin [rad/s]
  kVxo, kVyo, kVzo,             // outer ring rates [m/s]
  // temperature rise above ambient of the heat network's nodes [K] (docs/MODEL.md §5): the rise, not the absolute
  // temperature, so that relative tolerances act on what the drop changes
  kTRotor, kTInnerRing, kTBalls, kTOuterRing, kTHousing,
  kStateSize
};
inline constexpr int kFirstTemperature = kTRotor;
using State = Eigen::Matrix<double, kStateSize, 1>;

// Dissipative mechanisms, in the order of DissipatedEnergy::Named().
enum DissipationIndex : int {
  kContactDampingRadial, kContactDampingAxial, kFrictionRadial, kFrictionEndFace, kBearingDrag,
  kBallDamping, kSupportDamping, kBraking, kDissipationSize
};

// Discrete contact modes, switched only at roots of the integrator (docs/MODEL.md §7): inside a mode the right-hand
// side is smooth, so BDF steps never straddle a contact onset or separation.
struct ContactModes {
  bool radial = false;
  bool axial = false;
  double radial_impact_speed = 0;  // [m/s] penetration rate at the last radial onset (Lankarani-Nikravesh, Flores)
  double axial_impact_speed = 0;   // [m/s]
};

// Root functions g[k] watched by the integrator.
enum RootIndex : int {
  kRootRadialGap,   // radial penetration delta_r: onset (- to +) and separation (+ to -)
  kRootAxialGap,    // axial penetration delta_a
  kRootRadialClip,  // the radial law's clip at zero force engages or releases
  kRootAxialClip,
  kRootDragLaw,     // Palmgren's M0 changes branch at nu |omega_b| = 2e-4 (a 4 % step in the drag)
  kRootSize
};

// Everything the right-hand side computes on the way, for outputs, peaks and the energy audit.
struct ForceEvaluation {
  double radial_penetration = 0;   // [m] delta_r = |rho| - c_r
  double radial_force = 0;         // [N] normal force F_r >= 0
  double friction_force = 0;       // [N] tangential force on the rotor along t = z x n (signed)
  double slip_velocity = 0;        // [m/s] rotor minus ring surface speed at the contact point (the model's)
  double axial_penetration = 0;    // [m] delta_a
  double axial_force = 0;          // [N] F_a >= 0
  double end_face_torque = 0;      // [N*m] on the rotor about the ring centre
  double drag_torque = 0;          // [N*m] on the inner ring (signed)
  double bearing_load = 0;         // [N] radial + axial ball-set load used by the drag law, with F_th
  double thermal_load = 0;         // [N] the thermally induced load F_th (paper §2.3)
  // the contacts' load on the rotor at the journal (both contacts, without the run-down braking): what a rotor
  // model with several TDB planes (core/rigid_rotor_model.h) sums over its planes
  double rotor_force_x = 0;        // [N]
  double rotor_force_y = 0;        // [N]
  double rotor_moment = 0;         // [N*m] about the journal centre, along +z
  std::array<double, kDissipationSize> dissipation{};  // [W] >= 0 (friction power on the true slip)
};

class TouchdownModel {
 public:
  // `model` must be resolved (ResolveDerivedDefaults) and valid (FindProblem).
  explicit TouchdownModel(const ModelParameters& model);

  const ModelParameters& parameters() const { return p_; }

  // Initial state (docs/MODEL.md §1): journal at rest on the axis with both gaps open, spin = drop speed, rings at
  // rest and centred at their static rest positions under their own weight.
  State InitialState() const;

  // dy/dt; `forces` may be null. The hot path of the whole tool.
  void Derivatives(const double* y, const ContactModes& modes, double* ydot, ForceEvaluation* forces) const;

  // The forces, loads and dissipation powers of Derivatives alone (its rates are not kept and the heat network's
  // are not computed): what the dissipation quadrature and the recorder need at every step and output time.
  void Forces(const double* y, const ContactModes& modes, ForceEvaluation* forces) const;

  // df/dy, dense column-major (element (i, j) at jacobian[i + j * kStateSize]), analytic throughout (the
  // end-face friction's slip derivatives by EvaluateEndFaceFrictionDerivatives).
  // Left out, as small terms Newton's method does without: the drag's load dependence (and so the thermal
  // load's), and the heat sources' dependence on the mechanics; the temperature rows are the network's own.
  void Jacobian(const double* y, const ContactModes& modes, double* jacobian) const;

  // The contact penetrations only (cheap), for peak tracking at every internal step.
  void Penetrations(const double* y, double* radial, double* axial) const;
  // Radial and axial contact forces at a state under given modes (cheap).
  void ContactForces(const double* y, const ContactModes& modes, double* radial, double* axial) const;

  // g[kRootSize] for the integrator's root finding.
  void RootFunctions(const double* y, const ContactModes& modes, double* g) const;

  // Kinetic + potential + elastic energy [J] (docs/MODEL.md §6): the rotor's and BearingEnergy.
  double MechanicalEnergy(const double* y, const ContactModes& modes) const;
  // The part of it that is not the rotor's: the rings' kinetic and potential energy, the ball set's, the
  // support's and the contacts' elastic energy [J].
  double BearingEnergy(const double* y, const ContactModes& modes) const;

  // Contact modes consistent with the state (used at t = 0).
  ContactModes ModesAt(const double* y) const;

  // Reference scales of each state, for absolute tolerances: atol_i = rtol * scale_i.
  State StateScales() const;

  double journal_radius() const { return journal_radius_; }
  const ContactLawCoefficients& radial_law() const { return radial_law_; }
  const ContactLawCoefficients& axial_law() const { return axial_law_; }
  const ThermalNetwork& thermal() const { return thermal_; }

 private:
  void Evaluate(const double* y, const ContactModes& modes, double* ydot, ForceEvaluation* forces,
                bool temperature_rates) const;
  ModelParameters p_;
  ContactLawCoefficients radial_law_, axial_law_;
  EndFaceQuadrature end_face_;
  ThermalNetwork thermal_;
  double journal_radius_;     // [m] R_r
  double ring_inertia_;       // [kg*m^2] J_b
  double static_load_rating_; // [N] C0
};

}  // namespace tdb

#endif  // TDB_CORE_TOUCHDOWN_MODEL_H_
