// Normal contact laws (docs/MODEL.md §2, core/contact_laws.h): hand-computed forces, the clip at zero, analytic
// derivatives, elastic energy, the exact Hunt-Crossley restitution and the restitution of the other laws
// from a numerically integrated impact, and the Hertz line-contact pressure.
#include "core/contact_laws.h"

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

namespace tdb {
namespace {

ContactLawCoefficients Law(ContactLaw law, double stiffness, double exponent, double kappa = 0.1,
                           double restitution = 0.9, double damping = 0.0) {
  ContactLawCoefficients c;
  c.law = law;
  c.stiffness = stiffness;
  c.exponent = exponent;
  c.kappa = kappa;
  c.restitution = restitution;
  c.damping = damping;
  return c;
}

// ---- coefficients ---------------------------------------------------------------------------------------

TEST(ContactCoefficients, KappaDefaultsToTheContactWideValueAndCanBeSetPerSurface) {
  ContactParameters p;
  p.kappa = 0.12;
  EXPECT_EQ(RadialContactCoefficients(p).kappa, 0.12);
  EXPECT_EQ(AxialContactCoefficients(p).kappa, 0.12);
  p.axial.kappa = 0.2;
  EXPECT_EQ(RadialContactCoefficients(p).kappa, 0.12);
  EXPECT_EQ(AxialContactCoefficients(p).kappa, 0.2);
  // the per-surface stiffness and exponent (docs/MODEL.md §9 defaults)
  EXPECT_EQ(RadialContactCoefficients(p).stiffness, 5e9);
  EXPECT_EQ(RadialContactCoefficients(p).exponent, 1.0);
  EXPECT_EQ(AxialContactCoefficients(p).stiffness, 2.5e12);
  EXPECT_EQ(AxialContactCoefficients(p).exponent, 1.5);
  EXPECT_EQ(AxialContactCoefficients(p).restitution, p.restitution);
}

TEST(ContactCoefficients, LinearLawIsLinearWhateverTheExponent) {
  ContactParameters p;
  p.law = ContactLaw::kLinear;
  p.axial.damping = 2e5;
  const ContactLawCoefficients c = AxialContactCoefficients(p);
  EXPECT_EQ(c.exponent, 1.0);
  EXPECT_EQ(c.damping, 2e5);
}

// ---- forces at hand-computed points ---------------------------------------------------------------------

TEST(EvaluateContact, HuntCrossleyAtHandComputedPoints) {
  // radial: K = 5e9 N/m, n = 1, kappa = 0.1 s/m, delta = 10 um, rate 0.05 m/s:
  // F = 5e9 * 1e-5 * (1 + 1.5 * 0.1 * 0.05) = 5e4 * 1.0075 = 50375 N
  const ContactForce radial = EvaluateContact(Law(ContactLaw::kHuntCrossley, 5e9, 1.0), 1e-5, 0.05, 0.0);
  EXPECT_NEAR(radial.total, 50375.0, 1e-9 * 50375.0);
  EXPECT_NEAR(radial.elastic, 5e4, 1e-10);
  // axial: K = 2.5e12 N/m^1.5, n = 1.5, delta = 4 um (delta^1.5 = 8e-9), separating at 0.2 m/s:
  // F = 2e4 * (1 - 0.03) = 19400 N
  const ContactForce axial = EvaluateContact(Law(ContactLaw::kHuntCrossley, 2.5e12, 1.5), 4e-6, -0.2, 0.0);
  EXPECT_NEAR(axial.total, 19400.0, 1e-9 * 19400.0);
  EXPECT_NEAR(axial.elastic, 2e4, 1e-9 * 2e4);
  // a general exponent goes through pow: n = 2.2 at delta = 1e-3 m: K * 1e-6.6
  const ContactForce general = EvaluateContact(Law(ContactLaw::kHuntCrossley, 1e9, 2.2, 0.0), 1e-3, 0.0, 0.0);
  EXPECT_NEAR(general.elastic, 1e9 * std::pow(10.0, -6.6), 1e-12 * general.elastic);
}

TEST(EvaluateContact, OtherLawsAtHandComputedPoints) {
  // Lankarani-Nikravesh, e = 0.8, v0 = 0.5 m/s: F = K d (1 + 3 (1 - 0.64)/4 * 0.25 / 0.5) = K d * 1.135
  const ContactForce ln =
      EvaluateContact(Law(ContactLaw::kLankaraniNikravesh, 1e8, 1.0, 0.0, 0.8), 2e-5, 0.25, 0.5);
  EXPECT_NEAR(ln.total, 2000.0 * 1.135, 1e-9 * 2270.0);
  // Flores, e = 0.5, v0 = 0.5: F = K d (1 + 8 * 0.5 / 2.5 * 0.25 / 0.5) = K d * 1.8
  const ContactForce flores = EvaluateContact(Law(ContactLaw::kFlores, 1e8, 1.0, 0.0, 0.5), 2e-5, 0.25, 0.5);
  EXPECT_NEAR(flores.total, 2000.0 * 1.8, 1e-9 * 3600.0);
  // linear: F = K d + c d' = 1e8 * 2e-5 + 4e3 * 0.25 = 3000 N
  const ContactForce linear = EvaluateContact(Law(ContactLaw::kLinear, 1e8, 1.0, 0.0, 0.9, 4e3), 2e-5, 0.25, 0.0);
  EXPECT_NEAR(linear.total, 3000.0, 1e-9 * 3000.0);
  EXPECT_NEAR(linear.elastic, 2000.0, 1e-9 * 2000.0);
}

TEST(EvaluateContact, NoForceWithoutPenetrationButTheElasticPartContinuesOddly) {
  const ContactLawCoefficients c = Law(ContactLaw::kHuntCrossley, 2.5e12, 1.5);
  for (double rate : {-10.0, -1.0, 0.0, 1.0}) {
    const ContactForce f = EvaluateContact(c, -4e-6, rate, 0.1);
    EXPECT_EQ(f.total, 0.0);
    EXPECT_EQ(f.d_total_d_rate, 0.0);
    EXPECT_EQ(f.d_total_d_delta, 0.0);
    EXPECT_NEAR(f.elastic, -2e4, 1e-9 * 2e4);  // -K |delta|^n
  }
  EXPECT_EQ(EvaluateContact(c, 0.0, 1.0, 0.1).total, 0.0);
}

TEST(EvaluateContact, ClipEngagesExactlyWhenTheDampingFactorTurnsNegative) {
  // Hunt-Crossley: 1 + 1.5 kappa d' < 0 for d' < -1/(1.5 kappa) = -6.667 m/s at kappa = 0.1
  const ContactLawCoefficients c = Law(ContactLaw::kHuntCrossley, 5e9, 1.0, 0.1);
  const double threshold = -1.0 / (1.5 * 0.1);
  const ContactForce above = EvaluateContact(c, 1e-5, threshold * (1 - 1e-9), 0.0);
  const ContactForce below = EvaluateContact(c, 1e-5, threshold * (1 + 1e-9), 0.0);
  EXPECT_NEAR(above.total, 5e4 * 1e-9, 1e-3 * 5e-5);  // K d (1 + a d') -> 0 continuously at the clip
  EXPECT_EQ(below.total, 0.0);
  EXPECT_EQ(below.d_total_d_rate, 0.0);
  EXPECT_EQ(below.d_total_d_delta, 0.0);
  EXPECT_GT(ContactClipSwitch(c, 1e-5, threshold * (1 - 1e-9), 0.0), 0.0);
  EXPECT_LT(ContactClipSwitch(c, 1e-5, threshold * (1 + 1e-9), 0.0), 0.0);
  // linear: the switch is K d + c d' itself
  const ContactLawCoefficients lin = Law(ContactLaw::kLinear, 1e8, 1.0, 0.0, 0.9, 4e3);
  EXPECT_EQ(EvaluateContact(lin, 2e-5, -0.5000001, 0.0).total, 0.0);  // 2000 - 2000.0004 < 0
  EXPECT_GT(EvaluateContact(lin, 2e-5, -0.4999999, 0.0).total, 0.0);
  EXPECT_NEAR(ContactClipSwitch(lin, 2e-5, -0.25, 0.0), 1000.0, 1e-9);
}

TEST(EvaluateContact, ImpactSpeedIsFlooredSoRestingContactsStayFinite) {
  const ContactLawCoefficients c = Law(ContactLaw::kLankaraniNikravesh, 1e8, 1.0, 0.0, 0.8);
  const ContactForce f = EvaluateContact(c, 1e-5, 1e-3, 0.0);
  EXPECT_TRUE(std::isfinite(f.total));
  EXPECT_TRUE(std::isfinite(f.d_total_d_rate));
}

// ---- analytic derivatives against central differences ---------------------------------------------------

TEST(EvaluateContact, DerivativesMatchCentralDifferences) {
  const ContactLawCoefficients laws[] = {
      Law(ContactLaw::kHuntCrossley, 5e9, 1.0, 0.1), Law(ContactLaw::kHuntCrossley, 2.5e12, 1.5, 0.2),
      Law(ContactLaw::kHuntCrossley, 1e10, 2.0, 0.1), Law(ContactLaw::kHuntCrossley, 1e11, 1.3, 0.15),
      Law(ContactLaw::kLankaraniNikravesh, 2.5e12, 1.5, 0.0, 0.7),
      Law(ContactLaw::kFlores, 2.5e12, 1.5, 0.0, 0.6), Law(ContactLaw::kLinear, 5e9, 1.0, 0.0, 0.9, 3e4)};
  const double deltas[] = {3e-7, 2e-6, 1e-5};
  const double rates[] = {-0.5, -0.01, 0.0, 0.02, 0.3};
  for (const ContactLawCoefficients& c : laws) {
    for (double delta : deltas) {
      for (double rate : rates) {
        const ContactForce f = EvaluateContact(c, delta, rate, 0.08);
        if (f.total <= 0) continue;
        // relative steps h; central differences err by ~h^2 (smooth law) + rounding / h: tol ~ h^(2/3)
        const double h = 1e-5;
        const double hd = h * delta, hr = h * std::max(std::abs(rate), 0.01);
        const double dd = (EvaluateContact(c, delta + hd, rate, 0.08).total -
                           EvaluateContact(c, delta - hd, rate, 0.08).total) / (2 * hd);
        const double dr = (EvaluateContact(c, delta, rate + hr, 0.08).total -
                           EvaluateContact(c, delta, rate - hr, 0.08).total) / (2 * hr);
        const double tol = std::pow(h, 2.0 / 3.0);
        EXPECT_NEAR(f.d_total_d_delta, dd, tol * std::abs(dd) + 1e-12) << static_cast<int>(c.law) << " " << delta << " " << rate;
        EXPECT_NEAR(f.d_total_d_rate, dr, tol * std::abs(dr) + 1e-9) << static_cast<int>(c.law) << " " << delta << " " << rate;
      }
    }
  }
}

// ---- elastic energy -------------------------------------------------------------------------------------

TEST(ContactElasticEnergy, IsTheIntegralOfTheElasticForce) {
  for (double n : {1.0, 1.5, 2.0, 2.7}) {
    const ContactLawCoefficients c = Law(ContactLaw::kHuntCrossley, 1e10, n);
    for (double delta : {5e-6, -5e-6}) {
      // composite Simpson of the elastic force from 0 to delta (h < 0 for delta < 0); d^n is not smooth at 0
      // for n < 2, but 2000 panels put the error far below the tolerance
      const int panels = 2000;
      const double h = delta / panels;
      double sum = 0;
      for (int i = 0; i <= panels; ++i) {
        const double weight = (i == 0 || i == panels) ? 1 : (i % 2 ? 4 : 2);
        sum += weight * EvaluateContact(c, i * h, 0.0, 0.0).elastic;
      }
      const double work = sum * h / 3.0;
      EXPECT_NEAR(ContactElasticEnergy(c, delta), work, 1e-7 * std::abs(work)) << n << " " << delta;
    }
  }
  // linear: K d^2 / 2
  EXPECT_NEAR(ContactElasticEnergy(Law(ContactLaw::kLinear, 4e9, 1.0), 1e-5), 0.2, 1e-15);
}

// ---- Hunt-Crossley restitution --------------------------------------------------------------------------

// Restitution of one impact from a numerical integration of m delta'' = -F(delta, delta') (RK4) from
// delta = 0, delta' = v0 until delta returns to 0; the last step is shortened by bisection to land on it.
double ImpactRestitution(const ContactLawCoefficients& c, double mass, double v0) {
  auto force = [&](double d, double rate) { return d > 0 ? EvaluateContact(c, d, rate, v0).total : 0.0; };
  auto step = [&](double d, double v, double h, double* d_out, double* v_out) {
    const double k1d = v, k1v = -force(d, v) / mass;
    const double k2d = v + 0.5 * h * k1v, k2v = -force(d + 0.5 * h * k1d, v + 0.5 * h * k1v) / mass;
    const double k3d = v + 0.5 * h * k2v, k3v = -force(d + 0.5 * h * k2d, v + 0.5 * h * k2v) / mass;
    const double k4d = v + h * k3v, k4v = -force(d + h * k3d, v + h * k3v) / mass;
    *d_out = d + h / 6 * (k1d + 2 * k2d + 2 * k3d + k4d);
    *v_out = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
  };
  // time scale of the contact: sqrt(m / K) for n = 1 at unit penetration scale
  const double h = 2e-4;
  double d = 0, v = v0;
  for (int i = 0; i < 10000000; ++i) {
    double dn, vn;
    step(d, v, h, &dn, &vn);
    if (dn < 0 && vn < 0) {
      double lo = 0, hi = h;
      for (int k = 0; k < 60; ++k) {
        const double mid = 0.5 * (lo + hi);
        step(d, v, mid, &dn, &vn);
        (dn > 0 ? lo : hi) = mid;
      }
      step(d, v, hi, &dn, &vn);
      return -vn / v0;
    }
    d = dn;
    v = vn;
  }
  return -1;
}

TEST(HuntCrossleyRestitution, PaperDropHeightGivesAboutPoint992) {
  // docs/MODEL.md §2: v = sqrt(2 g c_a) = 0.0767 m/s, kappa = 0.1 s/m: e ~ 1 - kappa v + (kappa v)^2 = 0.99239
  EXPECT_NEAR(HuntCrossleyRestitution(0.1, 0.0767), 0.99239, 5e-5);
}

TEST(HuntCrossleyRestitution, MatchesANumericallyIntegratedImpact) {
  // e depends on kappa v only (not on K, n, m): three kappa v values, two exponents
  for (double kappa_v : {0.01, 0.3, 2.0}) {
    for (double n : {1.0, 1.5}) {
      const ContactLawCoefficients c = Law(ContactLaw::kHuntCrossley, 1.0, n, kappa_v / 1.0);
      const double integrated = ImpactRestitution(c, 1.0, 1.0);
      EXPECT_NEAR(HuntCrossleyRestitution(kappa_v, 1.0), integrated, 1e-6) << kappa_v << " " << n;
    }
  }
}

TEST(HuntCrossleyRestitution, SmallDampingAsymptote) {
  // g(x_in) = g(-x_out) expanded in x = 1.5 kappa v: e = 1 - kappa v + (kappa v)^2 - 1.1 (kappa v)^3 + O(4)
  for (double kv : {1e-2, 3e-3, 1e-3}) {
    const double asymptote = 1 - kv + kv * kv - 1.1 * kv * kv * kv;
    EXPECT_NEAR(HuntCrossleyRestitution(kv, 1.0), asymptote, 2.0 * kv * kv * kv * kv + 2e-16) << kv;
  }
  // e -> 1 without cancellation: 1 - e = kappa v to first order even at kappa v = 1e-9
  EXPECT_NEAR(1.0 - HuntCrossleyRestitution(1e-9, 1.0), 1e-9, 1e-6 * 1e-9 + 3e-16);
  EXPECT_EQ(HuntCrossleyRestitution(0.0, 0.5), 1.0);
  EXPECT_EQ(HuntCrossleyRestitution(0.1, 0.0), 1.0);
}

TEST(HuntCrossleyRestitution, IsDecreasingAndBehavesAsOneOverXForLargeDamping) {
  double previous = 1.0;
  for (double kv = 1e-4; kv < 1e4; kv *= 1.3) {
    const double e = HuntCrossleyRestitution(kv, 1.0);
    EXPECT_LT(e, previous) << kv;
    EXPECT_GT(e, 0.0);
    previous = e;
  }
  // x_out -> 1 as x_in -> infinity: e = x_out / x_in -> 1/(1.5 kappa v)
  EXPECT_NEAR(HuntCrossleyRestitution(1e3, 1.0) * 1.5e3, 1.0, 1e-12);
  // the series (x <= 0.25) and the direct solution (x > 0.25) meet without a step (de/dx = -0.49 there)
  const double kv = 0.25 / 1.5;
  EXPECT_NEAR(HuntCrossleyRestitution(kv * (1 - 1e-15), 1.0), 0.85685101751526660, 2e-15);
  EXPECT_NEAR(HuntCrossleyRestitution(kv * (1 + 1e-15), 1.0), 0.85685101751526660, 2e-15);
}

TEST(HuntCrossleyRestitution, IsExactTo1e14) {
  // g(x_in) = g(-x_out) solved in 50-digit decimal arithmetic by bisection (Python's decimal module)
  const struct { double kappa_v, e; } exact[] = {
      {1e-3, 0.99900099890129839}, {1e-2, 0.99009891284130793}, {0.1, 0.90901574134920231},
      {0.3, 0.76799978907847570}, {1.0, 0.48774125601534853}, {2.0, 0.30689679829096211},
      {10.0, 0.066666546628930830}};
  for (const auto& point : exact)
    EXPECT_NEAR(HuntCrossleyRestitution(point.kappa_v, 1.0), point.e, 1e-14) << point.kappa_v;
  // kappa and v enter only as their product
  EXPECT_NEAR(HuntCrossleyRestitution(0.2, 1.5), HuntCrossleyRestitution(0.3, 1.0), 1e-15);
}

// ---- restitution of the other hysteresis laws -----------------------------------------------------------

TEST(ContactRestitution, LankaraniNikravesh) {
  // the law's e relation is accurate only for e near 1 (its derivation expands in 1 - e): an impact with
  // nominal e = 0.95 rebounds at 0.95351 (exact, see below), 3.5e-3 high; tolerance 5e-3
  const ContactLawCoefficients c = Law(ContactLaw::kLankaraniNikravesh, 1.0, 1.5, 0.0, 0.95);
  EXPECT_NEAR(ImpactRestitution(c, 1.0, 1.0), 0.95, 5e-3);
}

TEST(ContactRestitution, Flores) {
  // Flores et al. (2011) approximate their e relation too: nominal 0.5 rebounds at 0.47044 (-3.0e-2) and
  // nominal 0.9 at 0.89392 (-6.1e-3); tolerances 3.5e-2 and 1e-2 (a property of the published law, not of
  // this code: the next test pins the integration to the exact relation at 1e-6)
  EXPECT_NEAR(ImpactRestitution(Law(ContactLaw::kFlores, 1.0, 1.5, 0.0, 0.5), 1.0, 1.0), 0.5, 3.5e-2);
  EXPECT_NEAR(ImpactRestitution(Law(ContactLaw::kFlores, 1.0, 1.5, 0.0, 0.9), 1.0, 1.0), 0.9, 1e-2);
}

TEST(ContactRestitution, VelocityScaledLawsAreHuntCrossleyWithAnEquivalentKappa) {
  // F = K d^n (1 + a d') with a v0 = 3(1 - e^2)/4 (LN) or 8(1 - e)/(5e) (Flores): the exact relation applies
  // with kappa v0 = a v0 / 1.5, which pins the integration above to 1e-6
  for (double e : {0.5, 0.9}) {
    const double flores_kv = 1.6 * (1 - e) / e / 1.5;
    EXPECT_NEAR(ImpactRestitution(Law(ContactLaw::kFlores, 1.0, 1.5, 0.0, e), 1.0, 1.0),
                HuntCrossleyRestitution(flores_kv, 1.0), 1e-6);
  }
  const double ln_kv = 0.75 * (1 - 0.95 * 0.95) / 1.5;
  EXPECT_NEAR(ImpactRestitution(Law(ContactLaw::kLankaraniNikravesh, 1.0, 1.5, 0.0, 0.95), 1.0, 1.0),
              HuntCrossleyRestitution(ln_kv, 1.0), 1e-6);
}

// ---- Hertz line contact ---------------------------------------------------------------------------------

TEST(HertzLineContactPressure, MatchesAHandComputation) {
  // journal R = 94.7 mm in the 95 mm bore, L = 33 mm, F = 1e5 N, steel (210 GPa, 0.31) on GCr15 (219 GPa, 0.30):
  // 1/E* = 0.9039/210e9 + 0.91/219e9 -> E* = 1.182098e11 Pa; R' = 1/(1/0.0947 - 1/0.095) = 29.98833 m;
  // p = sqrt(1e5 * 1.182098e11 / (pi * 0.033 * 29.98833)) = 6.166215e7 Pa
  MaterialParameters rotor{210e9, 0.31, 50, 480, 7850, 11.7e-6};
  MaterialParameters ring{219e9, 0.30, 40, 450, 7830, 11.5e-6};
  EXPECT_NEAR(HertzLineContactPressure(1e5, 0.033, 0.0947, 0.095, rotor, ring), 6.166215e7, 1e-6 * 6.166215e7);
  // p ~ sqrt(F): four times the force, twice the pressure
  EXPECT_NEAR(HertzLineContactPressure(4e5, 0.033, 0.0947, 0.095, rotor, ring), 2 * 6.166215e7, 1e-6 * 1.2e8);
  EXPECT_EQ(HertzLineContactPressure(0.0, 0.033, 0.0947, 0.095, rotor, ring), 0.0);
}

}  // namespace
}  // namespace tdb
