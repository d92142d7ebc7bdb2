// Drag torque of the TDB ball bearing on its inner ring (docs/MODEL.md §4): constant friction or Palmgren.
#ifndef TDB_CORE_BEARING_DRAG_H_
#define TDB_CORE_BEARING_DRAG_H_

#include "core/parameters.h"

namespace tdb {

// Loads carried through the ball set [N], magnitudes (the thermally induced load is added to `radial`
// and `axial` by the caller as the thermal model says).
struct BearingLoad {
  double radial = 0;
  double axial = 0;
};

// Magnitude of the drag torque [N*m] >= 0 at inner-ring speed |omega| [rad/s] relative to the outer ring.
//   constant_friction: M = mu_b P d_m / 2, P = F_r + F_a.
//   palmgren:          M = M0 + M1, M0 = 36008 f0 r_m^3 (nu w)^(2/3) for nu w >= 2e-4, else 128 f0 r_m^3
//                      (SI form of 1e-7 f0 (nu n)^(2/3) d_m^3 N*mm); M1 = f1 P1 d_m with
//                      f1 = 0.001 (P0/C0)^0.33, P1 = max(1.4 F_a - 0.1 F_r, F_r) for a pair and
//                      P0 = F_r + 0.76 F_a (static equivalent load of a 25 deg pair).
// The caller applies the sign: torque on the ring = -M SmoothSign(omega, drag.regularization_speed).
// [m^2/s^2] nu * omega where Palmgren's M0 switches from its constant to its (nu w)^(2/3) branch (a 4 % step:
// the integrator stops there, TouchdownModel's root functions).
inline constexpr double kPalmgrenSwitchViscositySpeed = 2e-4;

double DragTorqueMagnitude(const DragParameters& drag, double pitch_diameter, double static_load_rating,
                           double omega_abs, const BearingLoad& load);

}  // namespace tdb

#endif  // TDB_CORE_BEARING_DRAG_H_
