// End-face friction (paper §2.2, MODEL §3): the friction of a uniform pressure P_a over the annulus R_1..R_2
// under the planar rigid slip w(p) = U + dw z x p.
//
// How it is computed, and why. For dw != 0 the slip is a rotation about the instantaneous slip centre
// c = z x U / dw at distance d = |U|/|dw| from the ring centre: w = dw z x (p - c). Outside the regularization
// band |p - c| < eps = v_eps/|dw| the friction direction is that of z x (p - c), so with the potential
// Phi(c) = int_annulus |p - c| dA (a function of d only)
//     F = -mu P_a Phi'(d) U/|U|,        T = -sgn(dw) mu P_a (Phi(d) - d Phi'(d))
// and Phi of a disk is a closed form in complete elliptic integrals (derived for this code; see Potential()).
// The band changes this only where it overlaps the annulus; that correction is exact when the band lies wholly
// inside or outside the annulus and is a small 1-D quadrature in polar coordinates about c when it straddles
// an edge. A tensor quadrature (Gauss-Legendre in r, trapezoid in phi) cannot resolve the vortex of the slip
// direction at c when c is in or near the annulus (errors ~1e-2 at 50 nodes, 1e-3 at 400), which is why the
// closed form is used there; the tensor rule is kept where it is spectrally accurate with few nodes: the slip
// centre far away (nearly uniform translation) and the whole annulus inside the band (polynomial integrand).
// Pure spin (U = 0) and pure translation (dw = 0) are exact closed forms; pure spin gives the paper's T_a.
//
// Convergence study (R = 95..105 mm, v_eps = 1e-3 m/s; error = max(|dF|/(mu F_a), |dT|/(mu F_a R_m)) against
// brute-force quadrature graded toward the slip centre; tests/unit/test_end_face_friction.cc pins it):
//   state (|U| m/s, dw rad/s)           slip centre d   plain tensor rule (N x M points)  this code (default)
//                                                         4x32     8x64     16x256
//   spin-up (0.01..1, 300)              0.03..3 mm      1e-13    1e-13    1e-13             <= 1e-14 (series)
//   hard: centre in the annulus         97..104 mm      7e-3     2e-3     2e-4              <= 1.4e-12 (AGM)
//   near: centre 5 mm outside           90, 110 mm      3e-3     2e-4     3e-9              <= 2e-14
//   whip, spun-up ring (0.2, 0.01..0.2)  1..20 m         3e-15    3e-15    3e-15             <= 1e-14
//   band straddles an edge (eps = 1 mm) ~R_1, R_2       8e-3     2e-3     3e-5              <= 1e-10 (1-D panels)
//   stick, whole annulus in the band    -               2e-14    2e-14    2e-14             2e-15 (tensor, exact)
//   stick, band edge in the annulus     -               2e-7     3e-8     -                 3e-14 (1-D panels)
// (splitting the radial rule at r = d does not help: the angular direction is the bottleneck.) The default
// order (3 radial, 8 angular points) matters only where the tensor rule is used; 3 radial points are needed
// for the exact stick case (2 give 1e-8), and beyond 2000 R_2 it is within 1e-9.
// Cost (this machine, -O3): 25 ns pure translation, 45-55 ns spin-up, ~105 ns hard case (two AGMs),
// 55 ns stick; 1-3 us in the rare states where the band straddles an edge (|U| within v_eps of |dw| R_1,2).
#include "core/end_face_friction.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/parameters.h"
#include "core/smooth_sign.h"

namespace tdb {
namespace {

// Below this relative size a neglected term is under double rounding: the target of every error bound here.
constexpr double kNegligible = 5e-16;

// Gauss-Legendre nodes and weights on [-1, 1] by Newton's method on the three-term recurrence of P_n.
void GaussLegendre(int n, std::vector<double>* nodes, std::vector<double>* weights) {
  nodes->assign(n, 0.0);
  weights->assign(n, 0.0);
  for (int i = 0; i < (n + 1) / 2; ++i) {
    // Tricomi's initial guess for the i-th largest root, then Newton to machine precision
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    double derivative = 1.0;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1.0, p1 = x;
      for (int k = 2; k <= n; ++k) {
        const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
        p0 = p1;
        p1 = p2;
      }
      derivative = n * (x * p1 - p0) / (x * x - 1.0);
      const double step = p1 / derivative;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    // recompute P_n' at the converged root for the weight 2 / ((1 - x^2) P_n'(x)^2)
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    derivative = n * (x * p1 - p0) / (x * x - 1.0);
    const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
    (*nodes)[i] = -x;  // ascending
    (*nodes)[n - 1 - i] = x;
    (*weights)[i] = (*weights)[n - 1 - i] = weight;
  }
  if (n % 2 == 1) (*nodes)[n / 2] = 0.0;
}

// ---- regularized radial moments about the slip centre --------------------------------------------------
// With u = rho/eps and the smooth sign s = u (3 - u^2)/2 (u < 1), s = 1 beyond (smooth_sign.h):
//   P2(L) = int_0^L s rho^2 drho (taking 1/eps),
//   Q1(L) = int_0^L (s - 1) rho drho,  Q2(L) = int_0^L (s - 1) rho^2 drho  (the band's deviation from Coulomb;
//   constant for L >= eps).
double RegularizedSecondMoment(double length, double inverse_eps) {
  // in terms of 1/eps = |dw|/v_eps, which stays finite as dw -> 0
  const double u = length * inverse_eps;
  if (u >= 1.0) {
    const double eps = 1.0 / inverse_eps;
    return length * length * length / 3.0 - eps * eps * eps / 24.0;
  }
  const double l2 = length * length;
  return l2 * l2 * inverse_eps * (0.375 - u * u / 12.0);
}

double BandFirstDeviation(double length, double eps) {
  if (length >= eps) return -0.1 * eps * eps;
  const double u = length / eps;
  return eps * eps * u * u * (0.5 * u - 0.1 * u * u * u - 0.5);
}

double BandSecondDeviation(double length, double eps) {
  if (length >= eps) return -eps * eps * eps / 24.0;
  const double u = length / eps, u3 = u * u * u;
  return eps * eps * eps * u3 * (0.375 * u - u3 / 12.0 - 1.0 / 3.0);
}

// ---- complete elliptic integrals: power series at small modulus, the AGM (in Potential) above -----------
// Power-series coefficients (in m = k^2) of the three combinations of E and K the disk potential needs,
// from K = pi/2 sum a_n m^n, E = pi/2 sum a_n m^n / (1 - 2n), a_n = ((1/2)_n / n!)^2. Summed term by term they
// avoid the cancellation of the closed forms at small k (the leading terms of E and K cancel):
//   (1 + m) E - (1 - m) K           = pi/2 sum_{j>=1} c_j m^j      (c_1 = 3/2)
//   (4 - 2m) E - (1 - m) K          = pi/2 sum_{j>=0} d_j m^j      (d_0 = 3)
//   (4m - 2) E + (2 - 3m)(1 - m) K  = pi/2 sum_{j>=2} g_j m^j      (g_2 = 9/8)
constexpr int kSeriesTerms = 24;
struct SeriesCoefficients {
  std::array<double, kSeriesTerms + 1> c{}, d{}, g{};
};

constexpr SeriesCoefficients MakeSeriesCoefficients() {
  SeriesCoefficients s;
  std::array<double, kSeriesTerms + 1> a{};
  a[0] = 1.0;
  for (int n = 1; n <= kSeriesTerms; ++n) {
    const double ratio = (2.0 * n - 1.0) / (2.0 * n);
    a[n] = a[n - 1] * ratio * ratio;
  }
  for (int j = 0; j <= kSeriesTerms; ++j) {
    const double previous = j >= 1 ? a[j - 1] : 0.0;
    const double before = j >= 2 ? a[j - 2] : 0.0;
    s.c[j] = a[j] * (2.0 * j) / (1.0 - 2.0 * j) + previous * (4.0 - 2.0 * j) / (3.0 - 2.0 * j);
    s.d[j] = a[j] * (3.0 + 2.0 * j) / (1.0 - 2.0 * j) + previous * (1.0 - 2.0 * j) / (3.0 - 2.0 * j);
    s.g[j] = a[j] * (2.0 - 2.0 / (1.0 - 2.0 * j)) + previous * (4.0 / (3.0 - 2.0 * j) - 5.0) + 3.0 * before;
  }
  return s;
}
constexpr SeriesCoefficients kSeries = MakeSeriesCoefficients();

// The series are used up to m = 0.1 (terms fall like m^j / j), the AGM above it (cancellation there is at
// most a factor 1/m^2 = 100 in the outside torque combination).
constexpr double kSeriesLimit = 0.1;

// sum_{j>=first} coefficient_j m^(j - first), upward until the terms are below rounding
double SeriesSum(const std::array<double, kSeriesTerms + 1>& coefficient, int first, double m) {
  double sum = 0.0, power = 1.0;
  for (int j = first; j <= kSeriesTerms; ++j) {
    const double term = coefficient[j] * power;
    sum += term;
    if (std::abs(term) <= kNegligible * std::abs(sum) * 0.01) break;
    power *= m;
  }
  return sum;
}

// Phi(d) = int_{|p| <= R} |p - c| dA for |c| = d, through Phi'(d) and Psi(d) = Phi - d Phi' (derived from
// Laplacian(|p - c|) = 1/|p - c| in the plane and the potential of a uniform disk; checked against brute-force
// quadrature in the tests). With k = d/R inside (d <= R) and k = R/d outside:
//   inside:  Phi' = 4 R^2 / (3k) [(1 + k^2) E - k'^2 K],   Psi = 4 R^3/9 [(4 - 2k^2) E - k'^2 K]
//   outside: Phi' = 4 d^2/3 [(1 + k^2) E - k'^2 K],          Psi = 4 d^3/9 [(4k^2 - 2) E + (2 - 3k^2) k'^2 K]
// (limits: Phi'(0) = 0, Psi(0) = 2 pi R^3/3; Phi' -> pi R^2, Psi -> pi R^4 / (4d) as d -> infinity).
// Both edge circles are done together, their AGMs interleaved (independent square roots overlap), and the
// outside branch is written with d = R/k so that d = |U|/|dw| never has to be formed (dw -> 0).
struct AnnulusPotential {
  double gradient = 0;  // [m^2] Phi_2'(d) - Phi_1'(d)
  double psi = 0;       // [m^3] Psi_2(d) - Psi_1(d)
};

AnnulusPotential Potential(double r1, double r2, double a, double omega) {
  constexpr double kHalfPi = 0.5 * kPi;
  const double radius[2] = {r1, r2};
  bool inside[2], series[2];
  double k[2], m[2], kc[2] = {1, 1}, e[2] = {0, 0}, kc2_k[2] = {0, 0};
  // AGM state per circle: a_n, b_n, sum of 2^(n-1) c_n^2, 2^(n-1); converged when c_n <= 1e-8 a_n
  double agm_a[2] = {1, 1}, agm_b[2] = {1, 1}, sum[2] = {0, 0}, power[2] = {0.5, 0.5};
  bool done[2] = {true, true};
  for (int j = 0; j < 2; ++j) {
    inside[j] = a <= omega * radius[j];
    k[j] = inside[j] ? a / (omega * radius[j]) : omega * radius[j] / a;
    m[j] = k[j] * k[j];
    series[j] = m[j] <= kSeriesLimit;
    if (!series[j]) {
      kc[j] = agm_b[j] = std::sqrt((1.0 - k[j]) * (1.0 + k[j]));  // k' = sqrt(1 - k^2)
      sum[j] = 0.5 * m[j];
      done[j] = kc[j] <= 0;  // k = 1: E = 1, k'^2 K = 0
    }
  }
  for (int iteration = 0; iteration < 64 && !(done[0] && done[1]); ++iteration) {
    for (int j = 0; j < 2; ++j) {
      if (done[j]) continue;
      const double c = 0.5 * (agm_a[j] - agm_b[j]);
      const double mean = 0.5 * (agm_a[j] + agm_b[j]);
      agm_b[j] = std::sqrt(agm_a[j] * agm_b[j]);
      agm_a[j] = mean;
      power[j] *= 2.0;
      sum[j] += power[j] * c * c;
      done[j] = c <= 1e-8 * agm_a[j];  // the next c ~ c^2 / (4 a) is below rounding
    }
  }
  AnnulusPotential out;
  for (int j = 0; j < 2; ++j) {
    const double r = radius[j], r2 = r * r, r3 = r2 * r;
    double gradient, psi;
    if (!series[j]) {
      if (kc[j] <= 0) {
        e[j] = 1.0;
      } else {
        const double big_k = kPi / (2.0 * agm_a[j]);
        e[j] = big_k * (1.0 - sum[j]);
        kc2_k[j] = kc[j] * kc[j] * big_k;
      }
    }
    if (inside[j]) {
      gradient = series[j] ? kHalfPi * k[j] * SeriesSum(kSeries.c, 1, m[j])
                           : ((1.0 + m[j]) * e[j] - kc2_k[j]) / k[j];
      psi = series[j] ? kHalfPi * SeriesSum(kSeries.d, 0, m[j]) : (4.0 - 2.0 * m[j]) * e[j] - kc2_k[j];
    } else {
      // d^2 = R^2 / m and d^3 = R^3 / k^3
      gradient = series[j] ? kHalfPi * SeriesSum(kSeries.c, 1, m[j]) : ((1.0 + m[j]) * e[j] - kc2_k[j]) / m[j];
      psi = series[j] ? kHalfPi * k[j] * SeriesSum(kSeries.g, 2, m[j])
                      : ((4.0 * m[j] - 2.0) * e[j] + (2.0 - 3.0 * m[j]) * kc2_k[j]) / (k[j] * m[j]);
    }
    const double sign = j == 0 ? -1.0 : 1.0;  // annulus = outer disk - inner disk
    out.gradient += sign * (4.0 / 3.0) * r2 * gradient;
    out.psi += sign * (4.0 / 9.0) * r3 * psi;
  }
  return out;
}

// ---- the band correction when the band straddles an edge of the annulus --------------------------------
// In polar coordinates (rho, t) about c, t measured from c's direction c^ (t = pi points at the ring centre),
// the annulus points of a ray form at most two rho-intervals (the chord inside R_2 less the chord inside R_1),
// so the rho-integrals of the band deviation are the closed forms Q1, Q2 and only t is left to a quadrature:
//   J_f   = int_{band n annulus} (s - 1) (q^ . c^) dA = 2 int_0^pi cos t sum [Q1] dt
//   J_rho = int_{band n annulus} (s - 1) |q| dA      = 2 int_0^pi sum [Q2] dt
// (the perpendicular part vanishes by the mirror symmetry about c^). The t-integrand is analytic between
// panel ends placed at its non-smooth points: square-root branch points where a ray is tangent to an edge
// circle (removed by the map t = t_a + (t_b - t_a) x^2 on the panel that starts there), C2 kinks where a chord
// end crosses rho = eps, and, when c lies within ~eps^2/(2R) of an edge, geometrically graded panels about
// the near-singularity at t = pi/2 (complex branch points at distance asinh(sqrt|R^2 - d^2| / d)).
constexpr int kBandPanelPoints = 10;
constexpr int kMaxBandCuts = 96;

struct BandRule {
  std::array<double, kBandPanelPoints> x{}, w{};  // Gauss-Legendre on [0, 1]
};

BandRule MakeBandRule() {
  std::vector<double> nodes, weights;
  GaussLegendre(kBandPanelPoints, &nodes, &weights);
  BandRule rule;
  for (int i = 0; i < kBandPanelPoints; ++i) {
    rule.x[i] = 0.5 * (nodes[i] + 1.0);
    rule.w[i] = 0.5 * weights[i];
  }
  return rule;
}

// The chord of the ray p = c + rho (cos t c^ + sin t c^perp) inside the circle |p| = radius, clipped to rho >= 0:
// rho^2 + 2 beta rho + (d^2 - R^2) = 0 with beta = d cos t and impact parameter h = d sin t.
bool Chord(double radius, double d, double beta, double h, double* lo, double* hi) {
  const double disc = (radius - h) * (radius + h);
  if (disc < 0) return false;
  const double root = std::sqrt(disc);
  const double c0 = (d - radius) * (d + radius);  // product of the roots
  double near, far;
  if (beta <= 0) {
    far = root - beta;  // sum of non-negatives
    near = far > 0 ? c0 / far : 0.0;
  } else {
    near = -(beta + root);
    far = beta + root > 0 ? -c0 / (beta + root) : 0.0;
  }
  if (far <= 0) return false;
  *lo = std::max(near, 0.0);
  *hi = far;
  return true;
}

struct Cut {
  double t;
  bool branch;  // a square-root branch point on the panel to its right (a tangency)
  bool operator<(const Cut& other) const { return t < other.t; }
};

void BandCorrection(double r1, double r2, double d, double eps, double* j_f, double* j_rho) {
  static const BandRule rule = MakeBandRule();
  std::array<Cut, kMaxBandCuts> cuts{};
  int count = 0;
  auto add_cut = [&](double t, bool branch) {
    if (t > 0 && t < kPi && count < kMaxBandCuts - 1) cuts[count++] = {t, branch};
  };
  cuts[count++] = {0.0, false};
  for (const double radius : {r1, r2}) {
    // chord ends at rho = eps: |c + eps u|^2 = R^2
    const double cos_cross = ((radius - d) * (radius + d) - eps * eps) / (2.0 * eps * d);
    const double crossing = std::abs(cos_cross) < 1.0 ? std::acos(cos_cross) : -1.0;
    add_cut(crossing, false);
    // the rays nearly tangent at t ~ pi/2 matter only if their chord ends lie inside the band
    const double kappa = std::sqrt(std::abs((radius - d) * (radius + d)));
    const double delta = std::max(std::asinh(kappa / d), 1e-12);
    if (d > radius) {
      const double tangency = kPi - std::asin(radius / d);
      add_cut(tangency, true);
      // grade the panels away from the branch point, from the tangent point if it lies in the band, else
      // from the chord end's crossing of rho = eps just after it
      const double first = kappa < eps ? delta : (crossing > tangency ? crossing - tangency : 0.0);
      if (first > 0)
        for (double step = first; tangency + step < kPi; step *= 3.0) add_cut(tangency + step, false);
    } else if (kappa < eps) {
      add_cut(0.5 * kPi, false);
      for (double step = delta; step < 0.5 * kPi; step *= 3.0) {
        add_cut(0.5 * kPi - step, false);
        add_cut(0.5 * kPi + step, false);
      }
    }
  }
  cuts[count++] = {kPi, false};
  std::sort(cuts.begin(), cuts.begin() + count);

  double sum_f = 0.0, sum_rho = 0.0;
  for (int panel = 0; panel + 1 < count; ++panel) {
    const double ta = cuts[panel].t, span = cuts[panel + 1].t - ta;
    if (span <= 0) continue;
    const bool branch = cuts[panel].branch;
    for (int i = 0; i < kBandPanelPoints; ++i) {
      // x^2 map after a tangency: sqrt(t - t_a) becomes linear in x
      const double x = rule.x[i];
      const double t = branch ? ta + span * x * x : ta + span * x;
      const double weight = branch ? 2.0 * span * x * rule.w[i] : span * rule.w[i];
      const double cos_t = std::cos(t), beta = d * cos_t, h = d * std::sin(t);
      double outer_lo, outer_hi;
      if (!Chord(r2, d, beta, h, &outer_lo, &outer_hi) || outer_lo >= eps) continue;
      // the annulus part of the ray: [outer_lo, outer_hi] less the chord inside R_1
      double q1 = 0.0, q2 = 0.0;
      auto add = [&](double from, double to) {
        if (to <= from || from >= eps) return;
        q1 += BandFirstDeviation(to, eps) - BandFirstDeviation(from, eps);
        q2 += BandSecondDeviation(to, eps) - BandSecondDeviation(from, eps);
      };
      double inner_lo, inner_hi;
      if (Chord(r1, d, beta, h, &inner_lo, &inner_hi)) {
        add(outer_lo, std::min(inner_lo, outer_hi));
        add(std::max(inner_hi, outer_lo), outer_hi);
      } else {
        add(outer_lo, outer_hi);
      }
      sum_f += weight * cos_t * q1;
      sum_rho += weight * q2;
    }
  }
  *j_f = 2.0 * sum_f;
  *j_rho = 2.0 * sum_rho;
}

// Beyond this many R_2 the slip centre is so far that the tensor rule is used even where the band's edge crosses
// the annulus: its error there falls like d^-2 (3e-9 at 1000 R_2, 3e-11 at 1e4 R_2 with the default order)
// while the closed form's torque, a difference of terms ~d/R_2 larger than itself, loses digits like d
// (8e-11 at 1000 R_2, 7e-9 at 1e4 R_2): they cross near 2000 R_2 at ~5e-10.
constexpr double kTensorOnly = 2000.0;

// ---- the tensor rule in the frame of U (the mirror symmetry about U halves the circle) -------------------
// With U = a U^, the slip spin b = |dw| r >= 0 (dw < 0 is the mirror image) and psi from U^, the slip is
// w = (a - b sin psi) U^ + b cos psi U^perp, |w|^2 = a^2 + b^2 - 2ab sin psi. Returns
//   force_u  = sum W g (a - b sin psi),   torque_m = sum W g r (b - a sin psi),   g = s(|w|)/|w|
// so that F = -mu P force_u U^ and T = -sgn(dw) mu P torque_m. g -> 1.5/v_eps at |w| -> 0: no division by 0.
void TensorRule(const EndFaceQuadrature& q, double a, double omega, double v, double* force_u,
                double* torque_m) {
  const std::vector<double>& radius = q.ring_radius();
  const std::vector<double>& ring_weight = q.ring_weight();
  const double* sin_psi = q.half_circle_cos().data();  // psi = pi/2 + 2 pi j/M: sin psi = cos(2 pi j/M)
  const double* weight = q.half_circle_weight().data();
  const int angular = static_cast<int>(q.half_circle_cos().size());
  const double v2 = v * v, inside0 = 1.5 / v, inside2 = 0.5 / (v2 * v);
  double f = 0.0, t = 0.0;
  for (size_t i = 0; i < radius.size(); ++i) {
    const double b = omega * radius[i];
    const double base = a * a + b * b, cross = 2.0 * a * b;
    double s0 = 0.0, s1 = 0.0;
    for (int j = 0; j < angular; ++j) {
      const double w2 = std::max(base - cross * sin_psi[j], 0.0);
      const double g = w2 < v2 ? inside0 - inside2 * w2 : 1.0 / std::sqrt(w2);
      s0 += weight[j] * g;
      s1 += weight[j] * sin_psi[j] * g;
    }
    f += ring_weight[i] * (a * s0 - b * s1);
    t += ring_weight[i] * radius[i] * (b * s0 - a * s1);
  }
  *force_u = f;
  *torque_m = t;
}

}  // namespace

EndFaceQuadrature::EndFaceQuadrature(double r1, double r2, int radial_points, int angular_points)
    : r1_(r1), r2_(r2) {
  const int radial = std::max(radial_points, 1);
  const int angular = std::max(angular_points + angular_points % 2, 2);
  std::vector<double> x, w;
  GaussLegendre(radial, &x, &w);
  const double half_width = 0.5 * (r2 - r1), mid = 0.5 * (r1 + r2);
  for (int i = 0; i < radial; ++i) {
    ring_radius_.push_back(mid + half_width * x[i]);
    ring_weight_.push_back(half_width * w[i] * ring_radius_.back());  // the r of the area element r dr dphi
  }
  // full tensor grid (housing frame, phi_j = 2 pi j / M)
  const double dphi = 2.0 * kPi / angular;
  for (int i = 0; i < radial; ++i) {
    for (int j = 0; j < angular; ++j) {
      radius_.push_back(ring_radius_[i]);
      cos_phi_.push_back(std::cos(dphi * j));
      sin_phi_.push_back(std::sin(dphi * j));
      weight_.push_back(ring_weight_[i] * dphi);
    }
  }
  // half circle psi = pi/2 + 2 pi j/M, j = 0..M/2: the mirror psi -> pi - psi maps the grid onto itself, so
  // the interior nodes count twice
  for (int j = 0; j <= angular / 2; ++j) {
    half_cos_.push_back(std::cos(dphi * j));
    half_weight_.push_back((j == 0 || 2 * j == angular) ? dphi : 2.0 * dphi);
  }
}

EndFaceFriction EvaluateEndFaceFriction(const EndFaceQuadrature& quadrature, double normal_force, double mu,
                                        const Eigen::Vector2d& translational_slip, double spin_slip,
                                        double regularization_velocity, bool in_plane) {
  EndFaceFriction out;
  if (!(normal_force > 0) || !(mu > 0)) return out;
  const double r1 = quadrature.r1(), r2 = quadrature.r2();
  const double v = regularization_velocity;

  // the paper's own end-face model: the closed-form torque at the mean radius, no in-plane force
  if (!in_plane) {
    out.torque_on_rotor = -EndFaceSpinTorque(normal_force, mu, r1, r2) * SmoothSign(spin_slip * 0.5 * (r1 + r2), v);
    out.power = out.torque_on_rotor * spin_slip;
    return out;
  }

  // |U| (hypot only if the squares underflow: the norm of a nonzero U must not come out 0)
  double a = translational_slip.norm();
  if (a == 0 && !translational_slip.isZero(0.0)) a = std::hypot(translational_slip.x(), translational_slip.y());
  const double omega = std::abs(spin_slip);
  if (a == 0 && omega == 0) return out;  // SmoothSign(0) = 0: no slip, no friction

  // pure translation: uniform slip, F = -mu F_a s(|U|) U^, no torque
  if (omega == 0) {
    out.force_on_rotor = -mu * normal_force * SmoothSign(a, v) / a * translational_slip;
    out.power = out.force_on_rotor.dot(translational_slip);
    return out;
  }

  const double mu_p = mu * normal_force / (kPi * (r2 * r2 - r1 * r1));  // mu P_a
  const double eps = v / omega;  // [m] radius of the regularization band about the slip centre
  double force_u = 0.0, torque_m = 0.0;
  if (a == 0) {
    // pure spin: T = -sgn(dw) mu P 2 pi int r^2 s(|dw| r) dr, = -sgn(dw) T_a once |dw| R_1 >= v_eps
    const double inverse_eps = omega / v;
    torque_m = 2.0 * kPi *
               (eps <= r1 ? (r2 * r2 * r2 - r1 * r1 * r1) / 3.0
                          : RegularizedSecondMoment(r2, inverse_eps) - RegularizedSecondMoment(r1, inverse_eps));
  } else if (a + omega * r2 <= v || (a >= omega * kTensorOnly * r2 && v > a - omega * r2)) {
    // the whole annulus in the band (polynomial integrand: exact for >= 3 radial, >= 4 angular points), or the
    // band's edge crossing the annulus with the slip centre beyond 2000 R_2 (nearly uniform translation: the
    // tensor rule's error is ~4e-6 (R_2 / (0.1 d))^2 there)
    TensorRule(quadrature, a, omega, v, &force_u, &torque_m);
  } else {
    // the Coulomb closed form about the slip centre, then the band's correction (products, not d and eps,
    // in the tests: d = |U|/|dw| may overflow as dw -> 0)
    const AnnulusPotential potential = Potential(r1, r2, a, omega);
    force_u = potential.gradient;
    torque_m = potential.psi;
    if (a - v >= omega * r1 && a + v <= omega * r2) {
      torque_m -= kPi * eps * eps * eps / 12.0;  // the whole band inside: 2 pi Q2(eps), no net force
    } else if (!(a + v <= omega * r1 || a - v >= omega * r2)) {
      // the band straddles an edge (then d <= 2000 R_2 + eps: finite)
      const double d = a / omega;
      double j_f, j_rho;
      BandCorrection(r1, r2, d, eps, &j_f, &j_rho);
      force_u -= j_f;
      torque_m += j_rho + d * j_f;
    }
  }

  const Eigen::Vector2d direction = a > 0 ? Eigen::Vector2d(translational_slip / a) : Eigen::Vector2d::UnitX();
  out.force_on_rotor = -mu_p * force_u * direction;
  out.torque_on_rotor = -(spin_slip < 0 ? -1.0 : 1.0) * mu_p * torque_m;
  out.power = out.force_on_rotor.dot(translational_slip) + out.torque_on_rotor * spin_slip;
  return out;
}

double EndFaceSpinTorque(double normal_force, double mu, double r1, double r2) {
  // paper §2.2: T_a = 2 mu F_a (R_2^3 - R_1^3) / (3 (R_2^2 - R_1^2))
  return 2.0 * mu * normal_force * (r2 * r2 * r2 - r1 * r1 * r1) / (3.0 * (r2 * r2 - r1 * r1));
}

}  // namespace tdb
