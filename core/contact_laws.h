// Normal contact laws (docs/MODEL.md §2): Hunt-Crossley (the paper's), Lankarani-Nikravesh, Flores, linear.
// Pure functions of penetration and its rate; the caller decides when a contact is active (root functions).
#ifndef TDB_CORE_CONTACT_LAWS_H_
#define TDB_CORE_CONTACT_LAWS_H_

#include "core/parameters.h"

namespace tdb {

// The coefficients of one contact, resolved from ContactParameters (kappa per contact filled in).
struct ContactLawCoefficients {
  ContactLaw law = ContactLaw::kHuntCrossley;
  double stiffness = 0;     // [N/m^n] K
  double exponent = 1;      // [-] n
  double kappa = 0;         // [s/m] Hunt-Crossley kappa
  double restitution = 1;   // [-] e, for Lankarani-Nikravesh and Flores
  double damping = 0;       // [N*s/m] c, for linear
};

ContactLawCoefficients RadialContactCoefficients(const ContactParameters& contact);  // kappa resolved
ContactLawCoefficients AxialContactCoefficients(const ContactParameters& contact);

struct ContactForce {
  double total = 0;    // [N] >= 0: the law's force clipped at zero (no sticky tension)
  double elastic = 0;  // [N] K sgn(delta)|delta|^n (linear: K delta): the conservative part
  // [N/(m/s)] d total / d delta_dot and [N/m] d total / d delta, for analytic Jacobians
  double d_total_d_rate = 0;
  double d_total_d_delta = 0;
};

// Force for penetration delta [m] and rate delta_dot [m/s]. impact_speed [m/s] > 0 is the approach speed at
// contact onset (used by Lankarani-Nikravesh and Flores). For delta < 0 (a contact still active just before its
// separation root is located) the law is continued smoothly as K sgn(delta)|delta|^n.
//   Hunt-Crossley:        F = K d^n (1 + 1.5 kappa d')                       (paper §2.2)
//   Lankarani-Nikravesh:  F = K d^n (1 + 3(1 - e^2)/4 * d'/v0)
//   Flores:               F = K d^n (1 + 8(1 - e)/(5 e) * d'/v0)
//   linear:               F = K d + c d'
// and F = max(F, 0).
ContactForce EvaluateContact(const ContactLawCoefficients& c, double delta, double delta_dot, double impact_speed);

// Elastic energy stored at penetration delta: K |delta|^(n+1) / (n+1) (linear: K delta^2 / 2) [J].
double ContactElasticEnergy(const ContactLawCoefficients& c, double delta);

// A function whose sign change marks where the law's clip at zero force engages: the damping factor
// (1 + 1.5 kappa d', etc.) for the hysteresis laws, K d + c d' for linear. Used as a root function.
double ContactClipSwitch(const ContactLawCoefficients& c, double delta, double delta_dot, double impact_speed);

// Coefficient of restitution of a Hunt-Crossley impact with approach speed v, exact: with a = 1.5 kappa,
// m v dv/d(delta) = -K delta^n (1 + a v) integrates to g(a v_in) = g(-a v_out), g(x) = x - ln(1 + x),
// independent of K, n and m. Returns e = v_out / v_in in (0, 1].
double HuntCrossleyRestitution(double kappa, double impact_speed);

// Peak Hertz pressure of a line contact [Pa] (force [N] over length [m]) between a convex cylinder of radius
// r_convex inside a concave bore of radius r_concave > r_convex (conformal): p = sqrt(F E* / (pi L R')),
// 1/R' = 1/r_convex - 1/r_concave, 1/E* = (1 - nu1^2)/E1 + (1 - nu2^2)/E2.
double HertzLineContactPressure(double force, double length, double r_convex, double r_concave,
                                const MaterialParameters& a, const MaterialParameters& b);

}  // namespace tdb

#endif  // TDB_CORE_CONTACT_LAWS_H_
