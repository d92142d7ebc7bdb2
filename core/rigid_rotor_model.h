// A rigid rotor with tilt on two touchdown bearings (rotor.configuration = rigid_rotor; docs/MODEL.md §17): the paper's test rig (its §2,
// Figure 1) with the upper TDB taking the axial and the radial load and the lower one the radial load only.
//
// The rotor (Friswell et al., Dynamics of Rotating Machines, ch. 3, small tilt angles): the geometric axis passes
// through (x, y) at the height of the mass centre and is tilted by theta_x, theta_y, so that at a plane z_k above
// the mass centre it lies at x_k = x + z_k theta_y, y_k = y - z_k theta_x; axial position z, spin angle theta,
// spin rate Omega. The mass centre sits e off the axis at angle theta (static unbalance); the principal axis is
// tilted from the geometric axis by chi at angle theta + phase (couple unbalance).
//   m (x_dd - e sin(theta) theta_dd - e cos(theta) Omega^2) = sum F_x,k          (and y alike: the paper's
//   m (y_dd + e cos(theta) theta_dd - e sin(theta) Omega^2) = sum F_y,k           single-plane Lagrange system)
//   m z_dd = sum F_a,k - m g
//   I_t theta_x_dd + I_p Omega theta_y_d = -sum z_k F_y,k + M_c,x
//   I_t theta_y_dd - I_p Omega theta_x_d =  sum z_k F_x,k + M_c,y
//   I_p theta_dd = sum M_k + M_brake - e (cos(theta) F_y - sin(theta) F_x) - (I_p - I_t) chi Omega (u . theta_d)
// M_c = -(I_p - I_t) Omega^2 chi u, u = (-sin, cos)(theta + phase): the couple unbalance's rotating moment
// (magnitude (I_p - I_t) chi Omega^2), and the last term of the spin equation its reaction on the spin, so that
// the work it does on the tilt comes out of the spin's energy and the energy audit closes.
//
// Each bearing plane k is the paper's single-plane mechanism (core/touchdown_model.h) seen at the journal's
// position there: its rings, ball set, support, contacts, drag and heat network are those of the single-plane
// model evaluated on the plane's view of the state (PlaneState), so that both share every force law. The lower
// plane has no axial contact (its axial gap is never closed).
#ifndef TDB_CORE_RIGID_ROTOR_MODEL_H_
#define TDB_CORE_RIGID_ROTOR_MODEL_H_

#include <array>

#include <Eigen/Core>

#include "core/parameters.h"
#include "core/touchdown_model.h"

namespace tdb {

// Rotor states; each bearing plane's states follow (kPlaneStateSize each, upper plane first).
enum RigidRotorStateIndex : int {
  kRigidX, kRigidY, kRigidTiltX, kRigidTiltY, kRigidZ, kRigidTheta,  // [m] axis at the mass-centre height, [rad]
  kRigidVx, kRigidVy, kRigidTiltRateX, kRigidTiltRateY, kRigidVz, kRigidOmega,  // [m/s], [rad/s]
  kRigidRotorStates
};
// A plane's states, in this order: the single-plane model's ring and temperature states.
inline constexpr std::array<int, 18> kPlaneStates = {kXi,  kYi,  kZi,    kXo,  kYo,  kZo,
                                                     kVxi, kVyi, kVzi,   kOmegaB, kVxo, kVyo, kVzo,
                                                     kTRotor, kTInnerRing, kTBalls, kTOuterRing, kTHousing};
inline constexpr int kPlaneStateSize = static_cast<int>(kPlaneStates.size());
inline constexpr int kPlanes = 2;  // 0: upper, 1: lower
inline constexpr int kRigidStateSize = kRigidRotorStates + kPlanes * kPlaneStateSize;
inline constexpr int kRigidRootSize = kPlanes * kRootSize;
using RigidState = Eigen::Matrix<double, kRigidStateSize, 1>;

// The contact modes of both planes (the lower plane's axial mode stays off).
struct RigidContactModes {
  std::array<ContactModes, kPlanes> plane{};
};

class RigidRotorModel {
 public:
  // `model` must be resolved (ResolveDerivedDefaults) and valid (FindProblem): the rotor with its geometry
  // (rotor.transverse_inertia, the plane heights, the couple unbalance), the upper bearing (tdb) and the lower one
  // (lower_tdb; LowerBearingModel), each plane with the shared contact, materials and heat-network settings.
  explicit RigidRotorModel(const ModelParameters& model);

  const TouchdownModel& plane(int k) const { return planes_[static_cast<std::size_t>(k)]; }
  const RotorParameters& rotor() const { return rotor_; }
  double plane_height(int k) const { return k == 0 ? rotor_.upper_tdb_height : rotor_.lower_tdb_height; }

  // Spinning at the drop speed, centred at rest on the axis and untilted (rotor.release = at_rest) or with the
  // journals on their release orbits (orbit); each plane's rings at their static rest positions; temperatures at
  // ambient.
  RigidState InitialState() const;

  // Plane k's view of the state in the single-plane model's layout (kStateSize): the journal where the axis
  // crosses the plane, the rotor's axial position and spin, the plane's rings and temperatures.
  void PlaneState(int k, const double* y, double* plane_y) const;

  // dy/dt; `forces` (kPlanes entries) may be null.
  void Derivatives(const double* y, const RigidContactModes& modes, double* ydot,
                   std::array<ForceEvaluation, kPlanes>* forces) const;

  // df/dy, dense column-major (element (i, j) at jacobian[i + j * kRigidStateSize]): the planes' analytic
  // Jacobians (TouchdownModel::Jacobian, with what they leave out) through the linear map of PlaneState, and the
  // rotor's rows by the chain rule.
  void Jacobian(const double* y, const RigidContactModes& modes, double* jacobian) const;

  // The dissipation powers [W] of both planes (kPlanes * kDissipationSize, upper plane first; the braking's in
  // the upper plane's entry), as Derivatives' forces give them, without the rates.
  void Dissipation(const double* y, const RigidContactModes& modes, double* q) const;

  // g[kRigidRootSize]: each plane's root functions (TouchdownModel::RootFunctions), upper plane first; the lower
  // plane's axial ones constant.
  void RootFunctions(const double* y, const RigidContactModes& modes, double* g) const;

  // Kinetic + potential + elastic energy [J] (docs/MODEL.md §6): the rotor's (translation, tilt, spin, height)
  // and each plane's TouchdownModel::BearingEnergy.
  double MechanicalEnergy(const double* y, const RigidContactModes& modes) const;

  // The rotor's tilt angle [rad]: |theta| of the axis from the vertical.
  static double TiltAngle(const double* y);

  RigidContactModes ModesAt(const double* y) const;

  // Reference scales of each state, for absolute tolerances.
  RigidState StateScales() const;

 private:
  std::array<TouchdownModel, kPlanes> planes_;
  RotorParameters rotor_;
  BrakingParameters braking_;
};

}  // namespace tdb

#endif  // TDB_CORE_RIGID_ROTOR_MODEL_H_
