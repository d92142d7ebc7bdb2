#include "core/bearing_drag.h"

#include <algorithm>
#include <cmath>

namespace tdb {
namespace {

// Palmgren's load-independent (viscous) torque M0 [N*m] (docs/MODEL.md §4), the catalogue formula
// 1e-7 f0 (nu n)^(2/3) d_m^3 [N*mm] with nu in mm^2/s, n in r/min, d_m in mm, in SI: 36008 f0 r_m^3 (nu w)^(2/3).
// Below nu w = 2e-4 m^2/s^2 (docs/MODEL.md §4; the catalogue's nu n = 2000 is nu w = 2.09e-4) the torque is the
// constant 128 f0 r_m^3. The two branches do not meet: 36008 (2e-4)^(2/3) = 123.1 against 128, a 4 % step at
// the switch, kept because it is docs/MODEL.md §4's (and, within 1 %, the catalogue's) formula. The step is in the
// load-independent part only and the drag's sign is smoothed by the caller at zero speed, far below the
// switch (nu w = 2e-4 is w = 10 rad/s at nu = 20 mm^2/s).
double ViscousTorque(const DragParameters& drag, double r_m, double omega_abs) {
  const double r_m3 = r_m * r_m * r_m;
  const double nu_omega = drag.viscosity * omega_abs;
  if (nu_omega < kPalmgrenSwitchViscositySpeed) return 128.0 * drag.f0 * r_m3;
  return 36008.0 * drag.f0 * r_m3 * std::cbrt(nu_omega * nu_omega);
}

// Palmgren's load-dependent torque M1 = f1 P1 d_m [N*m] for an angular-contact pair (docs/MODEL.md §4).
double LoadTorque(double pitch_diameter, double static_load_rating, const BearingLoad& load) {
  const double f_r = std::max(load.radial, 0.0);
  const double f_a = std::max(load.axial, 0.0);
  // static equivalent load of a 25 deg pair, and f1 = 0.001 (P0/C0)^0.33 (0 at P0 = 0, never 0^negative)
  const double p0 = f_r + 0.76 * f_a;
  if (p0 <= 0 || static_load_rating <= 0) return 0.0;
  const double f1 = 0.001 * std::pow(p0 / static_load_rating, 0.33);
  const double p1 = std::max(1.4 * f_a - 0.1 * f_r, f_r);
  return f1 * p1 * pitch_diameter;
}

}  // namespace

double DragTorqueMagnitude(const DragParameters& drag, double pitch_diameter, double static_load_rating,
                           double omega_abs, const BearingLoad& load) {
  const double omega = std::abs(omega_abs);
  switch (drag.model) {
    case DragModel::kConstantFriction:
      // M = mu_b P d_m / 2, P the radial plus the axial load (docs/MODEL.md §4, paper Table 1)
      return drag.friction * (std::max(load.radial, 0.0) + std::max(load.axial, 0.0)) * 0.5 * pitch_diameter;
    case DragModel::kPalmgren:
      break;
  }
  return ViscousTorque(drag, 0.5 * pitch_diameter, omega) + LoadTorque(pitch_diameter, static_load_rating, load);
}

}  // namespace tdb
