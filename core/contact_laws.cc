#include "core/contact_laws.h"

#include <algorithm>
#include <cmath>

namespace tdb {
namespace {

// Below this approach speed an onset is a resting contact rather than an impact: the velocity-scaled damping
// of Lankarani-Nikravesh and Flores (~(1 - e)/v0) would grow without bound, so v0 is floored here [m/s].
constexpr double kMinimumImpactSpeed = 1e-4;

ContactLawCoefficients Resolve(const ContactParameters& contact, const ContactSurfaceParameters& surface) {
  ContactLawCoefficients c;
  c.law = contact.law;
  c.stiffness = surface.stiffness;
  // the linear law is K delta + c delta_dot whatever exponent the surface carries
  c.exponent = contact.law == ContactLaw::kLinear ? 1.0 : surface.exponent;
  c.kappa = surface.kappa.value_or(contact.kappa);
  c.restitution = contact.restitution;
  c.damping = surface.damping;
  return c;
}

// |delta|^n with the exponents the model uses taken without std::pow (the right-hand side's hot path).
double PowAbs(double x, double n) {
  if (n == 1.0) return x;
  if (n == 1.5) return x * std::sqrt(x);
  if (n == 2.0) return x * x;
  return std::pow(x, n);
}

// The hysteresis laws share F = K d^n (1 + a d'); a [s/m] per law (docs/MODEL.md §2, contact_laws.h).
double DampingSlope(const ContactLawCoefficients& c, double impact_speed) {
  const double v0 = std::max(impact_speed, kMinimumImpactSpeed);
  switch (c.law) {
    case ContactLaw::kHuntCrossley:
      return 1.5 * c.kappa;
    case ContactLaw::kLankaraniNikravesh:
      return 0.75 * (1.0 - c.restitution * c.restitution) / v0;
    case ContactLaw::kFlores:
      return 1.6 * (1.0 - c.restitution) / (c.restitution * v0);
    case ContactLaw::kLinear:
      break;
  }
  return 0.0;
}

}  // namespace

ContactLawCoefficients RadialContactCoefficients(const ContactParameters& contact) {
  return Resolve(contact, contact.radial);
}

ContactLawCoefficients AxialContactCoefficients(const ContactParameters& contact) {
  return Resolve(contact, contact.axial);
}

ContactForce EvaluateContact(const ContactLawCoefficients& c, double delta, double delta_dot,
                             double impact_speed) {
  ContactForce f;
  const double abs_delta = std::abs(delta);
  const double power = PowAbs(abs_delta, c.exponent);  // |delta|^n
  // the conservative part, continued smoothly (odd in delta) past the separation root
  f.elastic = c.stiffness * (delta < 0 ? -power : power);
  // no penetration, no force (paper §2.2: F = 0 for delta <= 0): for delta < 0 the product of the negative
  // elastic part with a negative damping factor would otherwise push separating bodies apart
  if (delta <= 0) return f;

  if (c.law == ContactLaw::kLinear) {
    const double force = c.stiffness * delta + c.damping * delta_dot;
    if (force <= 0) return f;  // clipped: no sticky tension
    f.total = force;
    f.d_total_d_rate = c.damping;
    f.d_total_d_delta = c.stiffness;
    return f;
  }

  const double a = DampingSlope(c, impact_speed);
  const double factor = 1.0 + a * delta_dot;
  if (factor <= 0) return f;  // clipped: no sticky tension
  f.total = f.elastic * factor;
  f.d_total_d_rate = f.elastic * a;
  // d(K d^n)/d(delta) = n K d^(n-1), without dividing by delta
  const double slope = c.exponent == 1.0   ? c.stiffness
                       : c.exponent == 1.5 ? 1.5 * c.stiffness * std::sqrt(delta)
                       : c.exponent == 2.0 ? 2.0 * c.stiffness * delta
                                           : c.exponent * c.stiffness * std::pow(delta, c.exponent - 1.0);
  f.d_total_d_delta = slope * factor;
  return f;
}

double ContactElasticEnergy(const ContactLawCoefficients& c, double delta) {
  // the integral of `elastic` from 0 to delta, for either sign (the continuation is odd, its energy even)
  const double abs_delta = std::abs(delta);
  return c.stiffness * PowAbs(abs_delta, c.exponent) * abs_delta / (c.exponent + 1.0);
}

double ContactClipSwitch(const ContactLawCoefficients& c, double delta, double delta_dot, double impact_speed) {
  if (c.law == ContactLaw::kLinear) return c.stiffness * delta + c.damping * delta_dot;
  return 1.0 + DampingSlope(c, impact_speed) * delta_dot;
}

namespace {

// g(x) = x - ln(1 + x) for x > -1, and h(y) = g(-y) = -y - ln(1 - y) for y < 1.
// The Hunt-Crossley impact (docs/MODEL.md §2): g(x_in) = h(x_out), x = 1.5 kappa v.

// Small x: solve R(e) = [h(e x) - g(x)] / x^2 = sum_{k>=2} (e^k - (-1)^k) x^(k-2) / k = 0 for e, where the
// series is summed term by term so that no O(1) quantities cancel (e -> 1 as x -> 0).
double RestitutionSeries(double x) {
  // initial guess: the asymptote e = 1 - (2/3) x + (4/9) x^2 - (44/135) x^3, i.e. with x = 1.5 kappa v,
  // e = 1 - kappa v + (kappa v)^2 - 1.1 (kappa v)^3 + O((kappa v)^4)
  double e = 1.0 - x * (2.0 / 3.0 - x * (4.0 / 9.0 - x * 44.0 / 135.0));
  double lo = 0.0, hi = 1.0;
  for (int iteration = 0; iteration < 60; ++iteration) {
    // R(e) and R'(e) = sum_{k>=2} e^(k-1) x^(k-2)
    double residual = 0.0, slope = 0.0;
    double e_power = e;       // e^(k-1)
    double x_power = 1.0;     // x^(k-2)
    double sign = 1.0;        // (-1)^k
    for (int k = 2; k < 200; ++k) {
      const double term = (e_power * e - sign) * x_power / k;
      residual += term;
      slope += e_power * x_power;
      if (x_power < 1e-18) break;  // |term| <= 2 x^(k-2) / k: the rest is below the rounding of R
      e_power *= e;
      x_power *= x;
      sign = -sign;
    }
    if (residual > 0) hi = e; else lo = e;
    double next = e - residual / slope;
    // safeguard: stay inside the bracket, else bisect
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - e) < 1e-15;
    e = next;
    if (done || hi - lo < 1e-15) break;
  }
  return e;
}

// Larger x: with y = 1 - exp(-s), h(y) = s - 1 + exp(-s); solve s - 1 + exp(-s) = G for s > 0 by Newton
// (increasing, convex: from the right of the root the iteration is monotone), bracketed by bisection.
double RestitutionDirect(double x) {
  const double target = x - std::log1p(x);  // G = g(x_in) > 0
  double lo = 0.0, hi = target + 1.0;       // f(G + 1) = exp(-(G + 1)) > 0
  double s = hi;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const double decay = std::exp(-s);
    const double residual = s - 1.0 + decay - target;
    if (residual > 0) hi = s; else lo = s;
    double next = s - residual / (1.0 - decay);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const bool done = std::abs(next - s) <= 1e-15 * s;
    s = next;
    if (done || hi - lo <= 1e-15 * hi) break;
  }
  return -std::expm1(-s) / x;  // y / x
}

}  // namespace

double HuntCrossleyRestitution(double kappa, double impact_speed) {
  const double x = 1.5 * kappa * impact_speed;
  if (!(x > 0)) return 1.0;      // no damping or no impact
  if (std::isinf(x)) return 0.0;  // e ~ 1/x
  // the series form avoids the cancellation in x - ln(1 + x) for small x; it converges fast for x <= 0.25
  return x <= 0.25 ? RestitutionSeries(x) : RestitutionDirect(x);
}

double HertzLineContactPressure(double force, double length, double r_convex, double r_concave,
                                const MaterialParameters& a, const MaterialParameters& b) {
  if (force <= 0 || length <= 0 || r_convex <= 0) return 0.0;
  const double inverse_modulus = (1.0 - a.poisson_ratio * a.poisson_ratio) / a.elastic_modulus +
                                 (1.0 - b.poisson_ratio * b.poisson_ratio) / b.elastic_modulus;
  // conformal contact: relative curvature 1/R' = 1/r_convex - 1/r_concave (0 for equal radii: p -> 0)
  const double curvature = std::max(1.0 / r_convex - (r_concave > 0 ? 1.0 / r_concave : 0.0), 0.0);
  return std::sqrt(force * curvature / (kPi * length * inverse_modulus));
}

}  // namespace tdb
