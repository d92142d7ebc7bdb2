// End-face friction (paper §2.2, docs/MODEL.md §3, core/end_face_friction.h): the quadrature, the paper's closed-form
// torque in pure spin, pure translation, dissipation, symmetries, and agreement with an independent brute-force
// integration (housing frame, composite Gauss-Legendre graded toward the slip centre) in every slip regime.
#include "core/end_face_friction.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "core/parameters.h"
#include "core/smooth_sign.h"

namespace tdb {
namespace {

constexpr double kR1 = 0.095, kR2 = 0.105;  // [m] docs/MODEL.md §9 annulus
constexpr double kV = 1e-3;                 // [m/s] default regularization half-width
constexpr double kLoad = 3e4, kMu = 0.15;   // [N], [-]
const double kArea = kPi * (kR2 * kR2 - kR1 * kR1);
const double kForceScale = kMu * kLoad;                    // [N]
const double kTorqueScale = kMu * kLoad * 0.5 * (kR1 + kR2);  // [N*m]

EndFaceFriction Evaluate(const Eigen::Vector2d& u, double dw, bool in_plane = true) {
  static const EndFaceQuadrature quadrature = EndFaceQuadrature::Default(kR1, kR2);
  return EvaluateEndFaceFriction(quadrature, kLoad, kMu, u, dw, kV, in_plane);
}

// ---- an independent reference -------------------------------------------------------------------------

void GaussLegendreUnit(int n, std::vector<double>* x, std::vector<double>* w) {
  x->resize(n);
  w->resize(n);
  for (int i = 0; i < n; ++i) {
    double z = std::cos(kPi * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; ++it) {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * z * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
      const double dz = p1 / dp;
      z -= dz;
      if (std::abs(dz) < 1e-16) break;
    }
    (*x)[i] = z;
    (*w)[i] = 2 / ((1 - z * z) * dp * dp);
  }
}

// panel ends on [lo, hi], graded geometrically (ratio 1/2) toward `at` if it lies inside
std::vector<double> GradedPanels(double lo, double hi, double at, int levels) {
  std::vector<double> e = {lo, hi};
  if (at > lo && at < hi) {
    e.push_back(at);
    for (int k = 1; k <= levels; ++k) {
      e.push_back(at - (at - lo) * std::pow(0.5, k));
      e.push_back(at + (hi - at) * std::pow(0.5, k));
    }
  } else {
    for (int k = 1; k < 8; ++k) e.push_back(lo + (hi - lo) * k / 8);
  }
  std::sort(e.begin(), e.end());
  return e;
}

struct Reference {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();
  double torque = 0;
  double dissipation = 0;  // int mu P s(|w|) |w| dA >= 0
};

// One patch of the annulus at radius r and angle (cos c, sin s) with its area: the smoothed Coulomb traction
// -mu p sign(slip) integrated into the force, the torque about the centre and the dissipation.
void AddPatch(const Eigen::Vector2d& u, double dw, double mu_p, double r, double c, double s, double area,
              Reference* ref) {
  const Eigen::Vector2d slip = u + dw * r * Eigen::Vector2d(-s, c);
  const double speed = slip.norm();
  const double g = speed > 0 ? SmoothSign(speed, kV) / speed : 1.5 / kV;
  const Eigen::Vector2d df = -mu_p * g * slip * area;
  ref->force += df;
  ref->torque += r * (c * df.y() - s * df.x());
  ref->dissipation += mu_p * g * speed * speed * area;
}

// Direct sums of -mu P s(|w|) w/|w| dA over the annulus in the housing frame, w = U + dw r e_phi, with panels
// graded toward the slip centre c = z x U / dw in both r and phi (the friction direction has a vortex there).
Reference BruteForce(const Eigen::Vector2d& u, double dw, int order = 12, int levels = 24) {
  std::vector<double> x, w;
  GaussLegendreUnit(order, &x, &w);
  const double cx = dw != 0 ? -u.y() / dw : 0, cy = dw != 0 ? u.x() / dw : 0;
  const double d = std::hypot(cx, cy), phi_c = std::atan2(cy, cx);
  const std::vector<double> re = GradedPanels(kR1, kR2, d, levels);
  const std::vector<double> pe = GradedPanels(phi_c - kPi, phi_c + kPi, d > 0 ? phi_c : 1e9, levels);
  const double mu_p = kMu * kLoad / kArea;
  Reference ref;
  for (size_t i = 0; i + 1 < re.size(); ++i) {
    for (int ii = 0; ii < order; ++ii) {
      const double r = 0.5 * (re[i] + re[i + 1]) + 0.5 * (re[i + 1] - re[i]) * x[ii];
      const double wr = 0.5 * (re[i + 1] - re[i]) * w[ii] * r;
      for (size_t j = 0; j + 1 < pe.size(); ++j) {
        for (int jj = 0; jj < order; ++jj) {
          const double phi = 0.5 * (pe[j] + pe[j + 1]) + 0.5 * (pe[j + 1] - pe[j]) * x[jj];
          const double area = wr * 0.5 * (pe[j + 1] - pe[j]) * w[jj];
          AddPatch(u, dw, mu_p, r, std::cos(phi), std::sin(phi), area, &ref);
        }
      }
    }
  }
  return ref;
}

// the worst of |dF|/(mu F_a) and |dT|/(mu F_a R_m)
double Error(const EndFaceFriction& f, const Reference& ref) {
  return std::max((f.force_on_rotor - ref.force).norm() / kForceScale,
                  std::abs(f.torque_on_rotor - ref.torque) / kTorqueScale);
}

Eigen::Vector2d Polar(double magnitude, double angle) {
  return magnitude * Eigen::Vector2d(std::cos(angle), std::sin(angle));
}

// A second, sharper reference for the states where the band straddles an edge: in the housing frame the
// integrand is smooth on either side of the band circle |p - c| = eps (a polynomial inside, where the slip
// direction's vortex at c does not matter, and Coulomb outside, where |p - c| >= eps), so each ray's r-integral is
// split where it crosses that circle, and the phi panels are graded toward the angles where the splits are not
// smooth: the band circle's tangent rays (if the tangent point is in the annulus) and its crossings of the edges.
// Good to ~1e-12 (order 16, 20 levels; 3e-10 for eps = 1 mm).
Reference SplitReference(const Eigen::Vector2d& u, double dw, int order = 16, int levels = 20) {
  std::vector<double> x, w;
  GaussLegendreUnit(order, &x, &w);
  const double cx = -u.y() / dw, cy = u.x() / dw, d = std::hypot(cx, cy), phi_c = std::atan2(cy, cx);
  const double eps = kV / std::abs(dw);
  std::vector<double> cuts = {0.0, kPi};  // angles from the slip centre's direction, mirrored
  if (d > eps) {
    const double tangent = std::sqrt(d * d - eps * eps);
    if (tangent > kR1 && tangent < kR2) cuts.push_back(std::asin(eps / d));
  }
  for (double r : {kR1, kR2}) {
    const double c = (r * r + d * d - eps * eps) / (2 * r * d);
    if (std::abs(c) < 1) cuts.push_back(std::acos(c));
  }
  std::sort(cuts.begin(), cuts.end());
  std::vector<double> edges;
  for (size_t i = 0; i + 1 < cuts.size(); ++i) {
    const double a = cuts[i], b = cuts[i + 1], m = 0.5 * (a + b);
    if (b <= a) continue;
    edges.push_back(a);
    for (int k = levels; k >= 1; --k) edges.push_back(a + (m - a) * std::pow(0.5, k));
    edges.push_back(m);
    for (int k = 1; k <= levels; ++k) edges.push_back(b - (b - m) * std::pow(0.5, k));
  }
  edges.push_back(kPi);
  const double mu_p = kMu * kLoad / kArea;
  Reference ref;
  for (int mirror : {1, -1}) {
    for (size_t i = 0; i + 1 < edges.size(); ++i) {
      for (int ii = 0; ii < order; ++ii) {
        const double rel = 0.5 * (edges[i] + edges[i + 1]) + 0.5 * (edges[i + 1] - edges[i]) * x[ii];
        const double w_phi = 0.5 * (edges[i + 1] - edges[i]) * w[ii];
        // |r e_phi - c| = eps: r^2 - 2 r d cos(rel) + d^2 - eps^2 = 0
        std::vector<double> splits = {kR1, kR2};
        const double beta = d * std::cos(rel), disc = beta * beta - (d * d - eps * eps);
        if (disc > 0) {
          for (double r : {beta - std::sqrt(disc), beta + std::sqrt(disc)})
            if (r > kR1 && r < kR2) splits.push_back(r);
        }
        std::sort(splits.begin(), splits.end());
        const double phi = phi_c + mirror * rel, c = std::cos(phi), s = std::sin(phi);
        for (size_t k = 0; k + 1 < splits.size(); ++k) {
          for (int jj = 0; jj < order; ++jj) {
            const double r = 0.5 * (splits[k] + splits[k + 1]) + 0.5 * (splits[k + 1] - splits[k]) * x[jj];
            const double area = 0.5 * (splits[k + 1] - splits[k]) * w[jj] * r * w_phi;
            AddPatch(u, dw, mu_p, r, c, s, area, &ref);
          }
        }
      }
    }
  }
  return ref;
}

// the band straddles an edge of the annulus (and no other branch of end_face_friction.cc applies)
bool Straddles(double u, double dw) {
  const double w = std::abs(dw);
  if (u + w * kR2 <= kV || (u >= w * 2000 * kR2 && kV > u - w * kR2)) return false;  // tensor rule
  if (u - kV >= w * kR1 && u + kV <= w * kR2) return false;                           // band inside
  return !(u + kV <= w * kR1 || u - kV >= w * kR2);                                   // else band outside
}

// the Jacobian of (F_x, F_y, T/R_m) in (U_x, U_y, dw R_m) [N s/m], analytic and by central differences
Eigen::Matrix3d Jacobian(const EndFaceFrictionDerivatives& f) {
  const double r_m = 0.5 * (kR1 + kR2);
  Eigen::Matrix3d j;
  j.block<2, 2>(0, 0) = f.force_by_slip;
  j.block<2, 1>(0, 2) = f.force_by_spin / r_m;
  j.block<1, 2>(2, 0) = f.torque_by_slip / r_m;
  j(2, 2) = f.torque_by_spin / (r_m * r_m);
  return j;
}

Eigen::Matrix3d CentralDifferences(const Eigen::Vector2d& u, double dw, bool in_plane = true) {
  const double r_m = 0.5 * (kR1 + kR2);
  auto value = [&](const Eigen::Vector2d& slip, double spin) {
    const EndFaceFriction f = Evaluate(slip, spin, in_plane);
    return Eigen::Vector3d(f.force_on_rotor.x(), f.force_on_rotor.y(), f.torque_on_rotor / r_m);
  };
  const double hu = 1e-6 * std::max(u.norm(), kV), hw = 1e-6 * std::max(std::abs(dw), kV / kR2);
  Eigen::Matrix3d j;
  j.col(0) = (value(u + Eigen::Vector2d(hu, 0), dw) - value(u - Eigen::Vector2d(hu, 0), dw)) / (2 * hu);
  j.col(1) = (value(u + Eigen::Vector2d(0, hu), dw) - value(u - Eigen::Vector2d(0, hu), dw)) / (2 * hu);
  j.col(2) = (value(u, dw + hw) - value(u, dw - hw)) / (2 * hw) / r_m;
  return j;
}

EndFaceFrictionDerivatives EvaluateDerivatives(const Eigen::Vector2d& u, double dw, bool in_plane = true) {
  static const EndFaceQuadrature quadrature = EndFaceQuadrature::Default(kR1, kR2);
  return EvaluateEndFaceFrictionDerivatives(quadrature, kLoad, kMu, u, dw, kV, in_plane);
}

// ---- the quadrature -------------------------------------------------------------------------------------

TEST(EndFaceQuadrature, WeightsIntegrateTheAnnulus) {
  const EndFaceQuadrature q(kR1, kR2, 5, 12);
  double area = 0, second = 0, cos2 = 0;
  for (size_t k = 0; k < q.weight().size(); ++k) {
    area += q.weight()[k];
    second += q.weight()[k] * q.radius()[k] * q.radius()[k];
    cos2 += q.weight()[k] * q.cos_phi()[k] * q.cos_phi()[k];
    EXPECT_NEAR(q.cos_phi()[k] * q.cos_phi()[k] + q.sin_phi()[k] * q.sin_phi()[k], 1.0, 1e-15);
  }
  EXPECT_NEAR(area, kArea, 1e-14 * kArea);
  EXPECT_NEAR(second, kPi * (std::pow(kR2, 4) - std::pow(kR1, 4)) / 2, 1e-14 * second);
  EXPECT_NEAR(cos2, kArea / 2, 1e-14 * kArea);
  double half = 0;
  for (double w : q.half_circle_weight()) half += w;
  EXPECT_NEAR(half, 2 * kPi, 1e-14);
  // odd angular counts are rounded up to even (the evaluation mirrors the half circle)
  EXPECT_EQ(EndFaceQuadrature(kR1, kR2, 2, 7).weight().size(), 2u * 8u);
  EXPECT_EQ(EndFaceQuadrature::Default(kR1, kR2).ring_radius().size(),
            static_cast<size_t>(EndFaceQuadrature::kDefaultRadialPoints));
}

TEST(EndFaceQuadrature, RadialNodesAreGaussLegendre) {
  // exact for polynomials of degree <= 2N - 1 on [R1, R2] (shifted to the mid radius: no cancellation), and
  // visibly not for degree 2N
  for (int n : {1, 2, 3, 5, 8, 13}) {
    const EndFaceQuadrature q(kR1, kR2, n, 4);
    const double h = 0.5 * (kR2 - kR1), mid = 0.5 * (kR1 + kR2);
    for (int degree = 0; degree <= 2 * n; ++degree) {
      double sum = 0;
      for (size_t i = 0; i < q.ring_radius().size(); ++i) {
        const double r = q.ring_radius()[i];
        EXPECT_GT(r, kR1);
        EXPECT_LT(r, kR2);
        sum += q.ring_weight()[i] / r * std::pow((r - mid) / h, degree);
      }
      const double exact = degree % 2 ? 0.0 : 2.0 * h / (degree + 1);
      if (degree < 2 * n) {
        EXPECT_NEAR(sum, exact, 1e-14 * h) << n << " " << degree;
      } else if (n <= 5) {
        EXPECT_GT(std::abs(sum - exact), 1e-4 * exact) << n << " " << degree;
      }
    }
  }
}

// ---- closed forms -----------------------------------------------------------------------------------------

TEST(EndFaceFriction, SpinTorqueClosedFormAtAHandValue) {
  // T_a = 2 * 0.15 * 3e4 * (0.105^3 - 0.095^3) / (3 (0.105^2 - 0.095^2)) = 9000 * 3.0025e-4 / 0.006 = 450.375 N*m
  EXPECT_NEAR(EndFaceSpinTorque(kLoad, kMu, kR1, kR2), 450.375, 1e-12 * 450.375);
}

TEST(EndFaceFriction, PureSpinGivesThePapersTorqueExactly) {
  const double t_a = EndFaceSpinTorque(kLoad, kMu, kR1, kR2);
  for (double dw : {300.0, 2.0, 0.011, -0.011, -300.0}) {  // |dw| R_1 >= v_eps down to 0.0105 rad/s
    const EndFaceFriction f = Evaluate(Eigen::Vector2d::Zero(), dw);
    EXPECT_NEAR(f.torque_on_rotor, dw > 0 ? -t_a : t_a, 1e-12 * t_a) << dw;
    EXPECT_EQ(f.force_on_rotor.norm(), 0.0);
    EXPECT_NEAR(f.power, -t_a * std::abs(dw), 1e-12 * t_a * std::abs(dw));
  }
}

TEST(EndFaceFriction, PureSpinInsideTheBandIsTheRegularizedIntegral) {
  // |dw| = 0.01 rad/s: the band radius v/|dw| = 0.1 m lies inside the annulus; T = -mu P 2 pi int r^2 s dr
  const double dw = 0.01;
  const int panels = 20000;
  double integral = 0;
  for (int i = 0; i <= panels; ++i) {
    const double r = kR1 + (kR2 - kR1) * i / panels;
    integral += ((i == 0 || i == panels) ? 1 : (i % 2 ? 4 : 2)) * r * r * SmoothSign(dw * r, kV);
  }
  integral *= (kR2 - kR1) / panels / 3;
  const double expected = -kMu * kLoad / kArea * 2 * kPi * integral;
  EXPECT_NEAR(Evaluate(Eigen::Vector2d::Zero(), dw).torque_on_rotor, expected, 1e-10 * std::abs(expected));
}

TEST(EndFaceFriction, PureTranslationIsUniformCoulomb) {
  const Eigen::Vector2d u = Polar(0.2, 0.7);
  const EndFaceFriction f = Evaluate(u, 0.0);
  EXPECT_NEAR((f.force_on_rotor + kForceScale * u.normalized()).norm(), 0.0, 1e-12 * kForceScale);
  EXPECT_EQ(f.torque_on_rotor, 0.0);
  // inside the band: s(v/2) = 11/16
  const EndFaceFriction slow = Evaluate(Polar(0.5 * kV, 0.7), 0.0);
  EXPECT_NEAR((slow.force_on_rotor + 11.0 / 16.0 * kForceScale * u.normalized()).norm(), 0.0, 1e-12 * kForceScale);
  // and the limit dw -> 0 is continuous
  const EndFaceFriction near = Evaluate(u, 1e-9);
  EXPECT_NEAR((near.force_on_rotor - f.force_on_rotor).norm(), 0.0, 1e-9 * kForceScale);
  EXPECT_NEAR(near.torque_on_rotor, 0.0, 1e-8 * kTorqueScale);
}

TEST(EndFaceFriction, InPlaneOffIsThePapersModel) {
  const double t_a = EndFaceSpinTorque(kLoad, kMu, kR1, kR2);
  for (double dw : {50.0, 0.005, -3.0}) {
    const EndFaceFriction f = Evaluate(Polar(0.3, 1.0), dw, false);
    EXPECT_EQ(f.force_on_rotor.norm(), 0.0);
    EXPECT_NEAR(f.torque_on_rotor, -t_a * SmoothSign(dw * 0.1, kV), 1e-12 * t_a);
    EXPECT_DOUBLE_EQ(f.power, f.torque_on_rotor * dw);
  }
}

TEST(EndFaceFriction, NoLoadNoFrictionNoSlipGiveNothing) {
  const EndFaceQuadrature q = EndFaceQuadrature::Default(kR1, kR2);
  const EndFaceFriction none[] = {EvaluateEndFaceFriction(q, 0.0, kMu, Polar(0.3, 1), 10, kV, true),
                                  EvaluateEndFaceFriction(q, kLoad, 0.0, Polar(0.3, 1), 10, kV, true),
                                  EvaluateEndFaceFriction(q, kLoad, kMu, Eigen::Vector2d::Zero(), 0, kV, true)};
  for (const EndFaceFriction& f : none) {
    EXPECT_EQ(f.force_on_rotor.norm(), 0.0);
    EXPECT_EQ(f.torque_on_rotor, 0.0);
    EXPECT_EQ(f.power, 0.0);
  }
}

// ---- against the brute-force reference ------------------------------------------------------------------

struct SlipState {
  const char* name;
  double u, dw;  // |U| [m/s] (along x), dw [rad/s]
  // [-] agreement with BruteForce: 2e-9 where the reference converges to ~1e-10; where the band's edge (a
  // C1 kink of the integrand) is a curve across the annulus the reference's panels do not follow it and the
  // reference itself is good to ~1e-8 only (a 24 x 16384 trapezoid/Gauss rule on 128 panels puts this code's
  // error there at <= 1e-9)
  double tolerance = 2e-9;
};

// the representative states of the convergence study; d = |U|/|dw| is the slip centre's distance
const SlipState kStates[] = {
    {"spin-up U=0.01 dw=300", 0.01, 300},      {"spin-up U=1 dw=300", 1.0, 300},
    {"d=10mm", 3.0, 300},                      {"d=50mm", 0.5, 10},
    {"hard d=97mm", 0.97, 10},                 {"hard d=100mm", 0.3, 3},
    {"hard d=104mm", 0.104, 1},                {"near d=90mm", 0.9, 10},
    {"near d=110mm", 1.1, 10},                 {"d=150mm", 0.3, 2},
    {"whip d=0.9m", 0.2, 0.2 / 0.9},           {"whip d=20m", 0.2, 0.01},
    {"stick, all in band", 3e-4, 2e-3},        {"stick, band edge in annulus", 5e-4, 5e-3, 3e-8},
    {"band straddles R1 (eps=1mm)", 0.0955, 1.0}, {"band straddles R2 (eps=1mm)", 0.1045, 1.0},
    {"band over both edges (eps=20mm)", 0.005, 0.05, 3e-8}, {"tiny U=2e-3 dw=0.01", 2e-3, 0.01, 3e-8},
    {"far, band edge crossing (d=1m)", 1e-3, 1e-3, 3e-8},
    // the simulator's near-stick whirl (d = 97 mm, eps = 29 mm over both edges) and the slip centre just outside
    // an edge: the band's edge is a curve across the annulus, so the reference is good to ~2e-9 here (the split
    // reference below puts this code's error at <= 3e-13)
    {"near-stick whirl (d=97mm, eps=29mm)", 0.0034, 0.035, 5e-9}, {"centre 2mm out of R2 (eps=5mm)", 0.0214, 0.2},
    {"centre 2mm into the hole (eps=5mm)", 0.0186, 0.2}};

TEST(EndFaceFriction, MatchesBruteForceInEverySlipRegime) {
  // errors in units of mu F_a (force) and mu F_a R_m (torque); measured <= 1.4e-12 in the hard cases (slip
  // centre in or near the annulus), where a tensor rule of the same cost is wrong by 1e-2; where the band
  // straddles an edge see MatchesTheSplitReferenceWhereTheBandStraddlesAnEdge
  // (U turned and dw's sign alternated from state to state: the reference works in the housing frame)
  int index = 0;
  for (const SlipState& s : kStates) {
    const Eigen::Vector2d u = Polar(s.u, 0.9 * index);
    const double dw = index++ % 2 ? -s.dw : s.dw;
    const Reference ref = BruteForce(u, dw, 16, 30);
    EXPECT_LT(Error(Evaluate(u, dw), ref), s.tolerance) << s.name;
  }
}

TEST(EndFaceFriction, MatchesTheSplitReferenceWhereTheBandStraddlesAnEdge) {
  // the band's edge crossing R_1 only, R_2 only, both, with the slip centre in the annulus, in the hole, just
  // outside, in the simulator's near-stick whirl, and nearly or wholly enclosing an edge circle: required 1e-7
  // (the band is a numerical device), measured <= 4.1e-9 over 3000 random straddling states (<= 3e-13 in the
  // near-stick whirl; the worst are long arcs with the slip centre ~R_1/2 from an edge)
  struct Straddle {
    const char* name;
    double u, dw;
  };
  const Straddle states[] = {{"near-stick whirl d=97.1mm eps=28.6mm", 0.0034, 0.035},
                             {"near-stick whirl d=97.1mm eps=29.4mm", 0.0033, 0.034},
                             {"only R1, d=95.5mm eps=1mm", 0.0955, 1.0},
                             {"only R1, d=96mm eps=3mm", 0.032, 1.0 / 3},
                             {"only R2, d=104.5mm eps=1mm", 0.1045, 1.0},
                             {"only R2, d=103mm eps=4mm", 0.02575, 0.25},
                             {"both, d=100mm eps=20mm", 0.005, 0.05},
                             {"centre 2mm out of R2, eps=5mm", 0.0214, 0.2},
                             {"centre 2mm into the hole, eps=5mm", 0.0186, 0.2},
                             {"centre 5mm out of R2, eps=20mm (both)", 0.0055, 0.05},
                             {"centre 5mm into the hole, eps=12mm (both)", 0.0075, 1.0 / 12},
                             {"R1 wholly in the band, R2 crossed near its far side", 1e-3 * 0.1085 / 0.2111,
                              1e-3 / 0.2111},
                             {"the band nearly encloses R2", 1e-3 * 0.1 / 0.2049, 1e-3 / 0.2049},
                             {"slip centre near the ring centre, R1 enclosed", 1e-3 * 0.002 / 0.1, 1e-3 / 0.1},
                             {"stick, band edge in the annulus", 5e-4, 5e-3},
                             {"far, d=1m", 1e-3, 1e-3}};
  int index = 0;
  for (const Straddle& s : states) {
    const Eigen::Vector2d u = Polar(s.u, 0.7 * index);
    const double dw = index++ % 2 ? -s.dw : s.dw;
    ASSERT_TRUE(Straddles(s.u, s.dw)) << s.name;
    const Reference ref = SplitReference(u, dw, 24, 30);
    const EndFaceFriction f = Evaluate(u, dw);
    EXPECT_LT(Error(f, ref), 1e-8) << s.name;
    EXPECT_LE(f.power, 0.0) << s.name;
    EXPECT_NEAR(-f.power, ref.dissipation, 1e-8 * ref.dissipation) << s.name;
  }
  // and random straddling states
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  int count = 0;
  while (count < 150) {
    const double d = unit(rng) < 0.7 ? 0.3 * unit(rng) : std::pow(10.0, -4 + 4 * unit(rng));
    const double low = std::max(std::min(std::abs(kR1 - d), std::abs(kR2 - d)), 1e-6), high = d + kR2;
    const double eps = low * std::pow(high / low, unit(rng)), w = kV / eps;
    if (!Straddles(d * w, w)) continue;
    ++count;
    const Eigen::Vector2d u = Polar(d * w, 6.283 * unit(rng));
    const EndFaceFriction f = Evaluate(u, w);
    EXPECT_LT(Error(f, SplitReference(u, w)), 1e-8) << "d = " << d << ", eps = " << eps;
    EXPECT_LE(f.power, 0.0);
  }
}

TEST(EndFaceFriction, PowerIsTheDissipationAndNeverPositive) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 40; ++i) {
    const Eigen::Vector2d u = Polar(std::pow(10.0, -4 + 4.5 * unit(rng)), 2 * kPi * unit(rng));
    const double dw = std::pow(10.0, -3 + 5.5 * unit(rng)) * (unit(rng) < 0.5 ? -1 : 1);
    const EndFaceFriction f = Evaluate(u, dw);
    EXPECT_LE(f.power, 0.0);
    EXPECT_DOUBLE_EQ(f.power, f.force_on_rotor.dot(u) + f.torque_on_rotor * dw);
    // -power = int mu P s(|w|) |w| dA: the reference's error is up to ~1e-8 where the band's edge crosses
    // the annulus (see kStates); tolerance 1e-7
    const Reference ref = BruteForce(u, dw, 12, 24);
    EXPECT_NEAR(-f.power, ref.dissipation, 1e-7 * ref.dissipation + 1e-12) << u.transpose() << " " << dw;
  }
}

TEST(EndFaceFriction, RotatingTheSlipRotatesTheForceAndKeepsTheTorque) {
  for (const SlipState& s : kStates) {
    const EndFaceFriction base = Evaluate(Eigen::Vector2d(s.u, 0.0), s.dw);
    for (double angle : {0.3, 2.0, -2.9}) {
      const EndFaceFriction turned = Evaluate(Polar(s.u, angle), s.dw);
      const Eigen::Vector2d expected = Eigen::Rotation2Dd(angle) * base.force_on_rotor;
      EXPECT_NEAR((turned.force_on_rotor - expected).norm(), 0.0, 1e-10 * kForceScale) << s.name;
      EXPECT_NEAR(turned.torque_on_rotor, base.torque_on_rotor, 1e-10 * kTorqueScale) << s.name;
    }
  }
}

TEST(EndFaceFriction, ReversingTheSpinSlipKeepsTheForceAndReversesTheTorque) {
  // the mirror image about U: the force (along U by symmetry) is unchanged, the torque changes sign
  for (const SlipState& s : kStates) {
    const Eigen::Vector2d u = Polar(s.u, 0.4);
    const EndFaceFriction forward = Evaluate(u, s.dw), backward = Evaluate(u, -s.dw);
    EXPECT_NEAR((forward.force_on_rotor - backward.force_on_rotor).norm(), 0.0, 1e-12 * kForceScale) << s.name;
    EXPECT_NEAR(forward.torque_on_rotor, -backward.torque_on_rotor, 1e-12 * kTorqueScale) << s.name;
    // and the force opposes U
    EXPECT_NEAR(forward.force_on_rotor.normalized().dot(u.normalized()), -1.0, 1e-12) << s.name;
  }
}

TEST(EndFaceFriction, IsContinuousWhereTheMethodChanges) {
  // each pair straddles one switch of end_face_friction.cc by a relative 1e-12 of the state
  auto jump = [](double u, double dw) {
    const EndFaceFriction a = Evaluate(Eigen::Vector2d(u * (1 - 1e-12), 0), dw);
    const EndFaceFriction b = Evaluate(Eigen::Vector2d(u * (1 + 1e-12), 0), dw);
    return std::max((a.force_on_rotor - b.force_on_rotor).norm() / kForceScale,
                    std::abs(a.torque_on_rotor - b.torque_on_rotor) / kTorqueScale);
  };
  const double dw = 0.004;
  EXPECT_LT(jump(kV - dw * kR2, dw), 1e-9) << "whole annulus in the band";
  const double eps = 1e-3, omega = kV / eps;
  EXPECT_LT(jump(omega * (kR1 + eps), omega), 1e-9) << "band touches R1 from inside";
  EXPECT_LT(jump(omega * (kR1 - eps), omega), 1e-9) << "band touches R1 from the hole";
  EXPECT_LT(jump(omega * (kR2 - eps), omega), 1e-9) << "band touches R2 from inside";
  EXPECT_LT(jump(omega * (kR2 + eps), omega), 1e-9) << "band touches R2 from outside";
  EXPECT_LT(jump(10 * std::sqrt(0.1) * kR1, 10), 1e-12) << "series / AGM at k^2 = 0.1";
  EXPECT_LT(jump(10 * kR2 / std::sqrt(0.1), 10), 1e-12) << "series / AGM outside";
  const double far = kV / (2000 * kR2 + 0.5 * kR2);  // band edge across the annulus, slip centre at 2000 R2
  EXPECT_LT(jump(2000 * kR2 * far, far), 1e-9) << "closed form / tensor rule beyond 2000 R2";
  // the same for wider bands (eps = 29 mm is the simulator's near-stick whirl), and the whole annulus entering
  // the band with the slip centre near the ring centre, between the edges and beyond (all measured <= 1e-13)
  for (double wide : {5e-3, 0.0286, 0.06}) {
    const double spin = kV / wide;
    EXPECT_LT(jump(spin * (kR1 + wide), spin), 1e-9) << "band touches R1 from inside, eps = " << wide;
    if (wide < kR1) {
      EXPECT_LT(jump(spin * (kR1 - wide), spin), 1e-9) << "band touches R1 from the hole, eps = " << wide;
    }
    if (wide < kR2) {
      EXPECT_LT(jump(spin * (kR2 - wide), spin), 1e-9) << "band touches R2 from inside, eps = " << wide;
    }
    EXPECT_LT(jump(spin * (kR2 + wide), spin), 1e-9) << "band touches R2 from outside, eps = " << wide;
  }
  for (double spin : {0.0095, 0.006, 0.001}) {
    EXPECT_LT(jump(kV - spin * kR2, spin), 1e-9) << "whole annulus in the band, dw = " << spin;
  }
  // inside the straddling branch: an edge circle wholly entering the band (eps = R + d), and the method's own
  // blends (subtraction at |Delta|/(b u0) = 1, 2; arc/disk forms at tau0 = 0.4, 0.6; one/two panels at 0.25;
  // the band-edge constant at d = 10, 30 R2), all C2 or continuous by construction
  for (double d : {0.01, 0.05, 0.0975, 0.15}) {
    const double spin = kV / (kR1 + d);
    EXPECT_LT(jump(spin * d, spin), 1e-9) << "R1 circle enters the band, d = " << d;
  }
  for (double d : {10 * kR2, 30 * kR2}) {
    const double spin = kV / (d + 0.5 * (kR1 + kR2));  // the band's edge through the annulus
    EXPECT_LT(jump(spin * d, spin), 1e-9) << "band-edge constant blend, d = " << d;
  }
}

TEST(EndFaceFriction, IsSmoothAcrossTheStraddlingRegime) {
  // sweeping |U| through the near-stick whirl (the band over both edges, then over R2 only, then clear of the
  // annulus): the third differences of a C2 function on a fine grid are O(h^3); a jump of the size of the
  // method's error (~1e-9) would stand out as a spike
  const double dw = 0.035, eps = kV / dw;
  const double lo = dw * (kR1 - eps) * 1.01, hi = dw * (kR2 + eps) * 0.99;
  const int n = 4000;
  std::vector<double> torque(n), force(n);
  for (int i = 0; i < n; ++i) {
    const EndFaceFriction f = Evaluate(Eigen::Vector2d(lo + (hi - lo) * i / (n - 1), 0), dw);
    torque[i] = f.torque_on_rotor / kTorqueScale;
    force[i] = f.force_on_rotor.x() / kForceScale;
  }
  double worst = 0;
  for (int i = 0; i + 3 < n; ++i) {
    worst = std::max(worst, std::abs(torque[i + 3] - 3 * torque[i + 2] + 3 * torque[i + 1] - torque[i]));
    worst = std::max(worst, std::abs(force[i + 3] - 3 * force[i + 2] + 3 * force[i + 1] - force[i]));
  }
  EXPECT_LT(worst, 1e-10);
}

// ---- the derivatives ------------------------------------------------------------------------------------

TEST(EndFaceFrictionDerivatives, MatchCentralDifferencesInEveryRegime) {
  // relative (Frobenius) error of the 3x3 Jacobian in (U_x, U_y, dw R_m) against central differences with
  // relative steps 1e-6 (their own error ~1e-8..1e-6): measured <= 3e-7; the Newton iteration needs ~1e-4
  auto check = [](const Eigen::Vector2d& u, double dw, const std::string& name, double tolerance = 1e-5) {
    const EndFaceFrictionDerivatives f = EvaluateDerivatives(u, dw);
    const Eigen::Matrix3d j = Jacobian(f), fd = CentralDifferences(u, dw);
    EXPECT_LT((j - fd).norm(), tolerance * fd.norm()) << name << " " << u.transpose() << " " << dw;
    // minus the Hessian of the dissipation: symmetric, negative semidefinite
    EXPECT_LT((j - j.transpose()).norm(), 1e-7 * j.norm()) << name;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> symmetric(0.5 * (j + j.transpose()));
    const double top = symmetric.eigenvalues().maxCoeff();
    EXPECT_LT(top, 1e-12 * j.norm()) << name;
    // and the value is EvaluateEndFaceFriction's
    const EndFaceFriction value = Evaluate(u, dw);
    EXPECT_EQ(f.value.force_on_rotor, value.force_on_rotor) << name;
    EXPECT_EQ(f.value.torque_on_rotor, value.torque_on_rotor) << name;
    EXPECT_EQ(f.value.power, value.power) << name;
  };
  int index = 0;
  for (const SlipState& s : kStates) {
    check(Polar(s.u, 0.9 * index), index % 2 ? -s.dw : s.dw, s.name);
    ++index;
  }
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 300; ++i) {
    // half near the annulus (all the branches of the band), half anywhere
    double u, dw;
    if (i % 2 == 0) {
      const double d = 0.3 * unit(rng), eps = std::pow(10.0, -3.5 + 3.5 * unit(rng));
      dw = kV / eps, u = d * dw;
    } else {
      u = std::pow(10.0, -6 + 6 * unit(rng)), dw = std::pow(10.0, -5 + 7 * unit(rng));
    }
    check(Polar(u, 6.283 * unit(rng)), unit(rng) < 0.5 ? -dw : dw, "random");
  }
}

TEST(EndFaceFrictionDerivatives, SpecialPointsAndThePapersModel) {
  const double t_a = EndFaceSpinTorque(kLoad, kMu, kR1, kR2), r_m = 0.5 * (kR1 + kR2);
  // no slip: -mu F_a 1.5/v_eps in U, -mu F_a (R_1^2 + R_2^2)/4 3/v_eps in dw
  const EndFaceFrictionDerivatives zero = EvaluateDerivatives(Eigen::Vector2d::Zero(), 0.0);
  EXPECT_NEAR((zero.force_by_slip + kForceScale * 1.5 / kV * Eigen::Matrix2d::Identity()).norm(), 0,
              1e-9 * kForceScale / kV);
  EXPECT_NEAR(zero.torque_by_spin, -kForceScale * 0.75 * (kR1 * kR1 + kR2 * kR2) / kV, 1e-9 * kForceScale / kV);
  EXPECT_EQ(zero.force_by_spin.norm() + zero.torque_by_slip.norm(), 0.0);
  // pure translation (dw = 0), pure spin (U = 0, the band inside and outside R_1) and their neighbourhoods
  for (double u : {0.2, 0.5 * kV, 2 * kV}) {
    const Eigen::Vector2d slip = Polar(u, 0.4);
    const Eigen::Matrix3d fd = CentralDifferences(slip, 0.0);
    EXPECT_LT((Jacobian(EvaluateDerivatives(slip, 0.0)) - fd).norm(), 1e-5 * fd.norm()) << "dw = 0, |U| = " << u;
  }
  for (double dw : {300.0, 0.011, 0.0099, 0.005, -2.0}) {
    const Eigen::Matrix3d fd = CentralDifferences(Eigen::Vector2d::Zero(), dw);
    EXPECT_LT((Jacobian(EvaluateDerivatives(Eigen::Vector2d::Zero(), dw)) - fd).norm(), 1e-5 * fd.norm())
        << "U = 0, dw = " << dw;
  }
  // the paper's model: only the torque, through the smooth sign at R_m
  for (double dw : {50.0, 0.005, -0.003}) {
    const EndFaceFrictionDerivatives f = EvaluateDerivatives(Polar(0.3, 1.0), dw, false);
    EXPECT_EQ(f.force_by_slip.norm() + f.force_by_spin.norm() + f.torque_by_slip.norm(), 0.0);
    EXPECT_NEAR(f.torque_by_spin, -t_a * r_m * SmoothSignDerivative(dw * r_m, kV), 1e-12 * t_a * r_m / kV);
  }
  // no load or no friction: nothing
  static const EndFaceQuadrature quadrature = EndFaceQuadrature::Default(kR1, kR2);
  const EndFaceFrictionDerivatives none =
      EvaluateEndFaceFrictionDerivatives(quadrature, 0.0, kMu, Polar(0.3, 1), 10, kV, true);
  EXPECT_EQ(none.force_by_slip.norm() + none.torque_by_spin, 0.0);
}

TEST(EndFaceFrictionDerivatives, AreContinuousWhereTheMethodChanges) {
  // the same switches as IsContinuousWhereTheMethodChanges, for the Jacobian (relative to its norm)
  auto jump = [](double u, double dw) {
    const Eigen::Matrix3d a = Jacobian(EvaluateDerivatives(Eigen::Vector2d(u * (1 - 1e-12), 0), dw));
    const Eigen::Matrix3d b = Jacobian(EvaluateDerivatives(Eigen::Vector2d(u * (1 + 1e-12), 0), dw));
    return (a - b).norm() / a.norm();
  };
  for (double spin : {0.004, 0.0095, 0.001}) {
    EXPECT_LT(jump(kV - spin * kR2, spin), 1e-8) << "whole annulus in the band, dw = " << spin;
  }
  for (double wide : {1e-3, 0.0286}) {
    const double spin = kV / wide;
    EXPECT_LT(jump(spin * (kR1 + wide), spin), 1e-8) << "band touches R1 from inside, eps = " << wide;
    EXPECT_LT(jump(spin * (kR1 - wide), spin), 1e-8) << "band touches R1 from the hole, eps = " << wide;
    EXPECT_LT(jump(spin * (kR2 - wide), spin), 1e-8) << "band touches R2 from inside, eps = " << wide;
    EXPECT_LT(jump(spin * (kR2 + wide), spin), 1e-8) << "band touches R2 from outside, eps = " << wide;
  }
  EXPECT_LT(jump(10 * std::sqrt(0.1) * kR1, 10), 1e-10) << "series / AGM at k^2 = 0.1";
  EXPECT_LT(jump(10 * kR2 / std::sqrt(0.1), 10), 1e-10) << "series / AGM outside";
  // beyond 2000 R2 the tensor rule's derivatives are good to ~1e-5 only (the band's edge, a kink of ds/dw, crosses
  // the annulus): measured 5.6e-6, ample for Newton's method
  const double far = kV / (2000 * kR2 + 0.5 * kR2);
  EXPECT_LT(jump(2000 * kR2 * far, far), 2e-5) << "closed form / tensor rule beyond 2000 R2";
}

TEST(EndFaceFriction, TinySlipsStayFinite) {
  for (double u : {0.0, 1e-300, 1e-12, 1e-6, 0.5e-3, 1e-3}) {
    for (double dw : {0.0, 1e-300, 1e-9, 1e-3, 0.0105, 1.0}) {
      for (const Eigen::Vector2d& slip : {Eigen::Vector2d(u, 0), Eigen::Vector2d(0, -u)}) {
        const EndFaceFriction f = Evaluate(slip, dw);
        EXPECT_TRUE(std::isfinite(f.force_on_rotor.x()) && std::isfinite(f.force_on_rotor.y()) &&
                    std::isfinite(f.torque_on_rotor) && std::isfinite(f.power))
            << u << " " << dw;
        EXPECT_LE(f.power, 0.0);
        EXPECT_LE(f.force_on_rotor.norm(), kForceScale * (1 + 1e-12));
      }
    }
  }
}

}  // namespace
}  // namespace tdb
