// End-face friction (paper §2.2, docs/MODEL.md §3): the friction of a uniform pressure P_a over the annulus R_1..R_2
// under the planar rigid slip w(p) = U + dw z x p.
//
// How it is computed, and why. For dw != 0 the slip is a rotation about the instantaneous slip centre
// c = z x U / dw at distance d = |U|/|dw| from the ring centre: w = dw z x (p - c). Outside the regularization
// band |p - c| < eps = v_eps/|dw| the friction direction is that of z x (p - c), so with the potential
// Phi(c) = int_annulus |p - c| dA (a function of d only)
//     F = -mu P_a Phi'(d) U/|U|,        T = -sgn(dw) mu P_a (Phi(d) - d Phi'(d))
// and Phi of a disk is a closed form in complete elliptic integrals (derived for this code; see Potential()).
// The band changes this only where it overlaps the annulus; that correction is exact when the band lies wholly
// inside or outside the annulus and, when it straddles an edge, is a flux through the boundary of band n annulus
// (divergence theorem): elementary on the band circle, and a 6-point Gauss rule per arc of each edge circle inside
// the band, with the near-singularity at the slip centre subtracted in closed form (see BandCorrection). A tensor
// quadrature (Gauss-Legendre in r, trapezoid in phi) cannot resolve the vortex of the slip direction at c when c
// is in or near the annulus (errors ~1e-2 at 50 nodes, 1e-3 at 400), which is why the closed form is used there;
// the tensor rule is kept where it is spectrally accurate with few nodes: the slip centre far away (nearly
// uniform translation) and the whole annulus inside the band (polynomial integrand).
// Pure spin (U = 0) and pure translation (dw = 0) are exact closed forms; pure spin gives the paper's T_a.
// EvaluateEndFaceFrictionDerivatives differentiates all of this analytically (d/dd and d/deps of the potential
// and of the band correction, which are fluxes of the same kind on the same nodes).
//
// Convergence study (R = 95..105 mm, v_eps = 1e-3 m/s; error = max(|dF|/(mu F_a), |dT|/(mu F_a R_m)) against
// brute-force quadrature graded toward the slip centre, and where the band straddles an edge against a
// quadrature split along the band circle; tests/unit/test_end_face_friction.cc pins it):
//   state (|U| m/s, dw rad/s)           slip centre d   plain tensor rule (N x M points)  this code (default)
//                                                         4x32     8x64     16x256
//   spin-up (0.01..1, 300)              0.03..3 mm      1e-13    1e-13    1e-13             <= 1e-14 (series)
//   hard: centre in the annulus         97..104 mm      7e-3     2e-3     2e-4              <= 1.4e-12 (AGM)
//   near: centre 5 mm outside           90, 110 mm      3e-3     2e-4     3e-9              <= 2e-14
//   whip, spun-up ring (0.2, 0.01..0.2)  1..20 m         3e-15    3e-15    3e-15             <= 1e-14
//   band straddles an edge (eps = 1 mm) ~R_1, R_2       8e-3     2e-3     3e-5              <= 3e-10 (edge arcs)
//   near-stick whirl (0.0034, 0.035)    97 mm           -        -        -                 3e-13 (edge arcs)
//   any straddling state (3000 random)  0..2000 R_2     -        -        -                 <= 4.1e-9 (edge arcs)
//   stick, whole annulus in the band    -               2e-14    2e-14    2e-14             2e-15 (tensor, exact)
//   stick, band edge in the annulus     -               2e-7     3e-8     -                 4e-15 (edge arcs)
// (splitting the radial rule at r = d does not help: the angular direction is the bottleneck.) The default
// order (3 radial, 8 angular points) matters only where the tensor rule is used; 3 radial points are needed
// for the exact stick case (2 give 1e-8), and beyond 2000 R_2 it is within 1e-9.
// Cost (this machine, -O3): 25 ns pure translation, 45-55 ns spin-up, ~70 ns hard case (two AGMs),
// 55 ns stick; 135-245 ns where the band straddles an edge (~160 one edge, ~230 both, as in the near-stick
// whirl; a 1-D panel rule about c cost 0.6-3.8 us there). The derivatives cost ~1.3 of that.
#include "core/end_face_friction.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include <Eigen/Core>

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
  // P_n(x) and P_n'(x) by the three-term recurrence
  auto legendre = [n](double x) {
    double p0 = 1.0, p1 = x;
    for (int k = 2; k <= n; ++k) {
      const double p2 = ((2 * k - 1) * x * p1 - (k - 1) * p0) / k;
      p0 = p1;
      p1 = p2;
    }
    return std::pair<double, double>(p1, n * (x * p1 - p0) / (x * x - 1.0));
  };
  for (int i = 0; i < (n + 1) / 2; ++i) {
    // Tricomi's initial guess for the i-th largest root, then Newton to machine precision
    double x = std::cos(kPi * (i + 0.75) / (n + 0.5));
    for (int iteration = 0; iteration < 100; ++iteration) {
      const auto [p, dp] = legendre(x);
      const double step = p / dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    // P_n' at the converged root for the weight 2 / ((1 - x^2) P_n'(x)^2)
    const double derivative = legendre(x).second;
    const double weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
    (*nodes)[i] = -x;  // ascending
    (*nodes)[n - 1 - i] = x;
    (*weights)[i] = (*weights)[n - 1 - i] = weight;
  }
  if (n % 2 == 1) (*nodes)[n / 2] = 0.0;
}

// ---- the regularized radial moment of pure spin ---------------------------------------------------------
// With u = rho/eps and the smooth sign s = u (3 - u^2)/2 (u < 1), s = 1 beyond (smooth_sign.h):
//   P2(L) = int_0^L s rho^2 drho (taking 1/eps), and its derivative in 1/eps.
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

// d P2 / d(1/eps) at fixed L
double RegularizedSecondMomentSlope(double length, double inverse_eps) {
  const double u = length * inverse_eps;
  if (u >= 1.0) {
    const double eps = 1.0 / inverse_eps;
    return eps * eps * eps * eps / 8.0;
  }
  const double l2 = length * length;
  return l2 * l2 * (0.375 - u * u / 4.0);
}

// ---- complete elliptic integrals: power series at small modulus, the AGM (in Potential) above -----------
// Power-series coefficients (in m = k^2) of the three combinations of E and K the disk potential needs,
// from K = pi/2 sum a_n m^n, E = pi/2 sum a_n m^n / (1 - 2n), a_n = ((1/2)_n / n!)^2. Summed term by term they
// avoid the cancellation of the closed forms at small k (the leading terms of E and K cancel):
//   (1 + m) E - (1 - m) K           = pi/2 sum_{j>=1} c_j m^j      (c_1 = 3/2)
//   (4 - 2m) E - (1 - m) K          = pi/2 sum_{j>=0} d_j m^j      (d_0 = 3)
//   (4m - 2) E + (2 - 3m)(1 - m) K  = pi/2 sum_{j>=2} g_j m^j      (g_2 = 9/8)
// and, for the derivatives, E = pi/2 sum e_j m^j and (3E - 2 [(1 + m) E - (1 - m) K]/m)/m = pi/2 sum h_j m^j
// (h_0 = -3/8; the leading terms cancel).
constexpr int kSeriesTerms = 24;
struct SeriesCoefficients {
  std::array<double, kSeriesTerms + 1> c{}, d{}, g{}, e{}, h{};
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
    s.e[j] = a[j] / (1.0 - 2.0 * j);
  }
  for (int j = 0; j + 2 <= kSeriesTerms; ++j) s.h[j] = 3.0 * s.e[j + 1] - 2.0 * s.c[j + 2];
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
// For the derivatives, with g = (1 + k^2) E - k'^2 K and dg/dk = 3kE (from dE/dk = (E - K)/k and
// dK/dk = (E - k'^2 K)/(k k'^2)): inside Phi'' = 4R/3 (3E - g/k^2) (Phi''(0) = pi R), outside
// Phi'' = -4R/3 k^3 Z with Z = (3E - 2g/k^2)/k^2 (Phi'' ~ pi R^4/(4 d^3) far away), and Psi' = -d Phi''; they are
// returned as Phi'', d Phi'' and d^2 Phi'', formed from k (d may overflow).
// Both edge circles are done together, their AGMs interleaved (independent square roots overlap), and the
// outside branch is written with d = R/k so that d = |U|/|dw| never has to be formed (dw -> 0).
struct AnnulusPotential {
  double gradient = 0;   // [m^2] Phi_2'(d) - Phi_1'(d)
  double psi = 0;        // [m^3] Psi_2(d) - Psi_1(d)
  // [m, m^2, m^3] Phi_2''(d) - Phi_1''(d) times 1, d, d^2, if asked for
  double curvature = 0, curvature_d = 0, curvature_d2 = 0;
  // the same per disk (R_1, R_2), for the band correction
  double disk_gradient[2] = {0, 0}, disk_psi[2] = {0, 0}, disk_curvature[2] = {0, 0};
};

AnnulusPotential Potential(double r1, double r2, double a, double omega, bool with_curvature = false) {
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
    out.disk_gradient[j] = (4.0 / 3.0) * r2 * gradient;
    out.disk_psi[j] = (4.0 / 9.0) * r3 * psi;
    out.gradient += sign * out.disk_gradient[j];
    out.psi += sign * out.disk_psi[j];
    if (with_curvature) {
      const double big_e = series[j] ? kHalfPi * SeriesSum(kSeries.e, 0, m[j]) : e[j];
      const double g_m = series[j] ? kHalfPi * SeriesSum(kSeries.c, 1, m[j]) : ((1.0 + m[j]) * e[j] - kc2_k[j]) / m[j];
      double second, second_d, second_d2;
      if (inside[j]) {  // d = k R
        second = (4.0 / 3.0) * r * (3.0 * big_e - g_m);
        second_d = k[j] * r * second;
        second_d2 = k[j] * r * second_d;
      } else {  // d = R / k
        const double z = series[j] ? kHalfPi * SeriesSum(kSeries.h, 0, m[j]) : (3.0 * big_e - 2.0 * g_m) / m[j];
        second_d2 = -(4.0 / 3.0) * r3 * k[j] * z;
        second_d = -(4.0 / 3.0) * r2 * m[j] * z;
        second = -(4.0 / 3.0) * r * m[j] * k[j] * z;
      }
      out.disk_curvature[j] = second;
      out.curvature += sign * second;
      out.curvature_d += sign * second_d;
      out.curvature_d2 += sign * second_d2;
    }
  }
  return out;
}

// ---- the band correction when the band straddles an edge of the annulus --------------------------------
// J_f = int_D (s - 1) cos t dA and J_rho = int_D (s - 1) rho dA over D = band n annulus, in polar coordinates
// (rho, t) about c, t from c^. With G(rho) = int_0^rho g(r) r dr the field V = h(t) G(rho) q / rho^2 has
// div V = h(t) g(rho) (grad h is normal to q), so by the divergence theorem each is a flux through the boundary
// of D: the arcs of the band circle rho = eps inside the annulus and the arcs of the edge circles in the band.
//   band arcs: V.n ds = h G(eps) dt, elementary: with t_j the angle at which the band circle crosses |p| = R_j
//     (0 if it lies inside that circle, pi if outside), J_f += 2 Q1(eps) (sin t_1 - sin t_2) and
//     J_rho += 2 Q2(eps) (t_1 - t_2), Q1(eps) = -eps^2/10, Q2(eps) = -eps^3/24;
//   edge arcs |p| = R, |phi| < phi_0 about c^: V.n ds = +-h G/rho^2 R (R - d cos phi) dphi (+ on R_2, - on
//     R_1). With u = sin(theta), theta = phi/2, Delta = R - d, b^2 = 4Rd: rho^2 = Delta^2 + b^2 u^2,
//     R cos phi - d = Delta - 2R u^2, R - d cos phi = Delta + 2d u^2, and
//       J_f  edge = 4R int_0^theta_0 (Delta - 2R u^2)(Delta + 2d u^2) [-1/(2rho) + 1/(2eps) - rho^2/(10eps^3)]
//       J_rho edge = 4R int_0^theta_0 (Delta + 2d u^2) [-rho/3 + 3rho^2/(8eps) - rho^4/(12eps^3)]   dtheta
//     (the brackets are Q1/rho^3 and Q2/rho^2, Q1 = int_0^rho (s - 1) r dr, Q2 = int_0^rho (s - 1) r^2 dr).
// On the edge circles the arcs have no tangency branch points and no kinks (they end where rho = eps), unlike the
// rays about c, so a 6-point Gauss rule in tau = tan(theta/2) (u = 2 tau/(1 + tau^2), dtheta = 2 dtau/(1 + tau^2):
// rational, no trigonometric function per node; poles at tau = +-i; a second panel beyond tau_0 = 1/4)
// integrates them, but for the near-singularity of rho and 1/rho at u = +-i |Delta|/b when the slip centre is
// near the edge (|Delta| << b u_0). That is removed by subtracting the odd-in-rho parts with 1/sqrt(1 - u^2)
// (dtheta = du/sqrt(1 - u^2)) replaced by 1 + u^2/2, which integrate in closed form (M_k = int u^2k/rho du by a
// recurrence from an asinh); what is left for the rule vanishes like u^4 at the near-singularity. The subtraction
// is blended in smoothly (weight chi of |Delta|/(b u_0): 1 below 1, 0 above 2, where the recurrence loses at most
// a factor ~7 per step), and the crossing angles come from the same square roots as the arc ends.
// A long arc (tau_0 from 0.4 to 0.6, blended) is taken as the whole circle less the rest of it: over the whole
// circle, with s - 1 continued as its polynomial beyond the band, the fluxes are integrals over the disk, closed
// forms in the disk's Phi_R, Psi_R, and the rest of the circle is far from c. So an edge circle wholly in the band
// is exact, and so is the switch to the tensor rule when the whole annulus is.
// Far from the annulus (d >> R_2, eps ~ d) the band arcs' terms ~ eps^2 R_2 cancel against the edge arcs to the
// small result; there G(eps) is moved onto the edge arcs instead (G - lambda G(eps) on the edges, (1 - lambda)
// on the band arcs: exact for any lambda since the flux of h q/rho^2 through the boundary of D is zero when c is
// outside D), blended from lambda = 0 at d = 10 R_2 to 1 at 30 R_2.
// The result tends to the exact inside/outside closed forms as the arcs vanish, and it is a smooth function of
// (d, eps) (all blends are C2 and the panels move continuously), to rounding and the rule's ~1e-9 errors.
// Derivatives: d/d eps integrates ds/d eps = -s'(rho/eps) rho/eps^2 over D (s - 1 vanishes on the band circle),
// polynomial in rho: the same fluxes with G_eps in place of G (G_eps(eps) = -eps/5 for J_f, -eps^2/8 for J_rho);
// d/d d moves c: d J/d d = -(flux of (s - 1) h e_x through the edge circles), i.e.
//       dJ_f/dd edge = -4R int (1 - 2u^2)(Delta - 2R u^2) [-1/rho + 1.5/eps - 0.5 rho^2/eps^3] dtheta
//       dJ_rho/dd edge = -4R int (1 - 2u^2) [-rho + 1.5 rho^2/eps - 0.5 rho^4/eps^3] dtheta
// with the same nodes and the same subtraction.
constexpr int kEdgeNodes = 6;

struct EdgeRule {
  Eigen::Array<double, 2 * kEdgeNodes, 1> x, w;  // Gauss-Legendre on [0, 1], twice (two panels at once)
};

EdgeRule MakeEdgeRule() {
  std::vector<double> nodes, weights;
  GaussLegendre(kEdgeNodes, &nodes, &weights);
  EdgeRule rule;
  for (int i = 0; i < 2 * kEdgeNodes; ++i) {
    rule.x[i] = 0.5 * (nodes[i % kEdgeNodes] + 1.0);
    rule.w[i] = 0.5 * weights[i % kEdgeNodes];
  }
  return rule;
}

// J_f, J_rho and their derivatives in eps and d (or the edge-arc parts of them)
struct BandTerms {
  double f = 0, rho = 0, f_eps = 0, rho_eps = 0, f_d = 0, rho_d = 0;
};

// C2 step: 0 for x <= 0, 1 for x >= 1
double SmoothStep(double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  return x * x * x * (10.0 + x * (6.0 * x - 15.0));
}

// what the edge integrands share, and one panel tau in [start, end] of one circle's arc
struct BandConstants {
  double d, inverse_eps, inverse_eps2, inverse_eps3, inverse_eps4;
  double lambda_f, lambda_rho, lambda_f_eps, lambda_rho_eps;  // lambda G(eps) moved onto the edge arcs
};
struct ArcPanel {
  double start, end, radius, delta, b2, chi;  // chi: weight of the subtraction
};

// The edge integrands over kPanels panels at once (kPanels * kEdgeNodes lanes), integrated in theta (without the
// factor +-4R), added to sums[0 .. kPanels-1]
template <bool kDerivatives, int kPanels>
void IntegratePanels(const EdgeRule& rule, const BandConstants& k, const ArcPanel* panels, BandTerms* sums) {
  constexpr int kLanes = kPanels * kEdgeNodes;
  using Lanes = Eigen::Array<double, kLanes, 1>;
  Lanes start, span, delta, b2, radius, chi;
  for (int j = 0; j < kPanels; ++j) {
    const ArcPanel& panel = panels[j];
    start.template segment<kEdgeNodes>(j * kEdgeNodes).setConstant(panel.start);
    span.template segment<kEdgeNodes>(j * kEdgeNodes).setConstant(panel.end - panel.start);
    delta.template segment<kEdgeNodes>(j * kEdgeNodes).setConstant(panel.delta);
    b2.template segment<kEdgeNodes>(j * kEdgeNodes).setConstant(panel.b2);
    radius.template segment<kEdgeNodes>(j * kEdgeNodes).setConstant(panel.radius);
    chi.template segment<kEdgeNodes>(j * kEdgeNodes).setConstant(panel.chi);
  }
  const Lanes tau = start + span * rule.x.template head<kLanes>();
  const Lanes p = tau * tau, q = 1.0 + p;
  // with u = 2 tau/q: rho q = sqrt(Delta^2 q^2 + 4 b^2 p), and one division gives 1/q, rho and 1/rho
  const Lanes rho_q = (delta * delta * q * q + 4.0 * b2 * p).sqrt();
  const Lanes x = (rho_q * q).inverse();
  const Lanes iq = rho_q * x, rho = rho_q * iq, inverse_rho = q * q * x;
  const Lanes u2 = 4.0 * p * iq * iq;
  const Lanes rho2 = rho * rho, inverse_rho2 = inverse_rho * inverse_rho;
  // 1 - chi (1 + u^2/2) sqrt(1 - u^2) = 1 - chi + chi 2 p^2 (3 + p) / (1 + p)^3
  const Lanes damp = (1.0 - chi) + 2.0 * chi * p * p * (3.0 + p) * iq * iq * iq;
  const Lanes weight = 2.0 * span * rule.w.template head<kLanes>() * iq;  // dtheta
  const Lanes arm = delta - 2.0 * radius * u2;                         // R cos phi - d
  const Lanes lever = weight * (delta + (2.0 * k.d) * u2);             // (R - d cos phi) dtheta
  const Lanes lever_arm = lever * arm;
  const Lanes f = lever_arm * ((0.5 * k.inverse_eps) - (0.1 * k.inverse_eps3) * rho2 +
                               (k.lambda_f * inverse_rho2 - 0.5 * damp) * inverse_rho);
  const Lanes r = lever * ((0.375 * k.inverse_eps) * rho2 - (k.inverse_eps3 * (1.0 / 12.0)) * rho2 * rho2 -
                           (1.0 / 3.0) * damp * rho + k.lambda_rho * inverse_rho2);
  for (int j = 0; j < kPanels; ++j) {
    sums[j].f += f.template segment<kEdgeNodes>(j * kEdgeNodes).sum();
    sums[j].rho += r.template segment<kEdgeNodes>(j * kEdgeNodes).sum();
  }
  if constexpr (kDerivatives) {
    const Lanes f_eps = lever_arm * ((0.3 * k.inverse_eps4) * rho2 - 0.5 * k.inverse_eps2 +
                                     k.lambda_f_eps * inverse_rho2 * inverse_rho);
    const Lanes r_eps = lever * ((0.25 * k.inverse_eps4) * rho2 * rho2 - (0.375 * k.inverse_eps2) * rho2 +
                                 k.lambda_rho_eps * inverse_rho2);
    const Lanes normal = weight * (1.0 - 2.0 * u2);  // cos phi dtheta
    const Lanes f_d = normal * arm * ((1.5 * k.inverse_eps) - (0.5 * k.inverse_eps3) * rho2 - damp * inverse_rho);
    const Lanes r_d = normal * ((1.5 * k.inverse_eps) * rho2 - (0.5 * k.inverse_eps3) * rho2 * rho2 - damp * rho);
    for (int j = 0; j < kPanels; ++j) {
      sums[j].f_eps += f_eps.template segment<kEdgeNodes>(j * kEdgeNodes).sum();
      sums[j].rho_eps += r_eps.template segment<kEdgeNodes>(j * kEdgeNodes).sum();
      sums[j].f_d += f_d.template segment<kEdgeNodes>(j * kEdgeNodes).sum();
      sums[j].rho_d += r_d.template segment<kEdgeNodes>(j * kEdgeNodes).sum();
    }
  }
}

// one edge circle's arc in the band: |phi| < phi_0, u_0 = sin(phi_0/2), v_0 = cos(phi_0/2), reach = b u_0
struct EdgeArc {
  int circle;  // 0: R_1, 1: R_2
  double radius, delta, gap, b, u0, reach, rho0, tau0, chi, whole;
  int direct = 0, complement = -1;  // its panels: [direct, direct + count), the rest of the circle
  int direct_count = 0;
};

template <bool kDerivatives>
BandTerms BandCorrection(double r1, double r2, double d, double eps, const AnnulusPotential& potential) {
  static const EdgeRule rule = MakeEdgeRule();
  BandConstants k;
  k.d = d;
  k.inverse_eps = 1.0 / eps;
  k.inverse_eps2 = k.inverse_eps * k.inverse_eps;
  k.inverse_eps3 = k.inverse_eps2 * k.inverse_eps;
  k.inverse_eps4 = k.inverse_eps2 * k.inverse_eps2;
  // lambda: how much of G(eps) is moved from the band arcs onto the edge arcs (see above); c is outside D then
  const double lambda = SmoothStep((d / r2 - 10.0) * 0.05);
  k.lambda_f = 0.1 * lambda * eps * eps;            // -lambda Q1(eps) / rho^3
  k.lambda_rho = (1.0 / 24.0) * lambda * eps * eps * eps;  // -lambda Q2(eps) / rho^2
  k.lambda_f_eps = 0.2 * lambda * eps;
  k.lambda_rho_eps = 0.125 * lambda * eps * eps;

  // the geometry of both arcs, and their panels
  const double radius[2] = {r1, r2};
  double cos_t[2], sin_t[2];  // where the band circle crosses each edge circle
  EdgeArc arcs[2];
  int arc_count = 0;
  ArcPanel panels[6];
  int panel_count = 0;
  for (int j = 0; j < 2; ++j) {
    EdgeArc& arc = arcs[arc_count];
    arc.circle = j;
    arc.radius = radius[j];
    arc.delta = arc.radius - d;
    arc.gap = std::abs(arc.delta);
    sin_t[j] = 0.0;
    if (eps <= arc.gap) {
      cos_t[j] = arc.delta > 0 ? 1.0 : -1.0;  // the band circle wholly inside (t_j = 0) or outside (pi) of |p| = R
      continue;
    }
    ++arc_count;
    arc.b = 2.0 * std::sqrt(arc.radius * d);
    double v0 = 0.0;  // u_0 = 1, v_0 = 0: the whole edge circle in the band
    arc.u0 = 1.0;
    cos_t[j] = -1.0;
    arc.reach = arc.b;  // sqrt(rho_0^2 - Delta^2) = b u_0, rho_0 = rho at the arc's end
    arc.rho0 = arc.radius + d;
    if (eps < arc.radius + d) {
      const double inverse_b = 1.0 / arc.b;
      arc.reach = std::sqrt((eps - arc.gap) * (eps + arc.gap));
      arc.rho0 = eps;
      arc.u0 = arc.reach * inverse_b;
      v0 = std::sqrt((arc.radius + d - eps) * (arc.radius + d + eps)) * inverse_b;
      cos_t[j] = (arc.delta - 2.0 * arc.radius * arc.u0 * arc.u0) * k.inverse_eps;
      sin_t[j] = 2.0 * arc.radius * arc.u0 * v0 * k.inverse_eps;
    }
    arc.tau0 = arc.u0 / (1.0 + v0);
    // the subtraction's weight chi(|Delta| / (b u_0)); the blend of the arc itself (up to tau_0 = 0.4) and the
    // whole disk less the rest of the circle (from tau_0 = 0.6)
    arc.chi = arc.gap < 2.0 * arc.reach ? SmoothStep(2.0 - arc.gap / arc.reach) : 0.0;
    arc.whole = SmoothStep(5.0 * (arc.tau0 - 0.4));
    const ArcPanel panel = {0.0, arc.tau0, arc.radius, arc.delta, arc.b * arc.b, arc.chi};
    arc.direct = panel_count;
    if (arc.whole < 1.0) {
      // one panel up to tau_0 = 1/4, beyond two split at max(1/4, tau_0/2) (continuous in tau_0: the second
      // panel starts with zero length)
      constexpr double kOnePanel = 0.25;
      panels[panel_count++] = panel;
      if (arc.tau0 > kOnePanel) {
        const double split = std::max(kOnePanel, 0.5 * arc.tau0);
        panels[panel_count - 1].end = split;
        panels[panel_count] = panel;
        panels[panel_count++].start = split;
      }
    }
    arc.direct_count = panel_count - arc.direct;
    if (arc.whole > 0.0 && arc.tau0 < 1.0) {
      arc.complement = panel_count;
      panels[panel_count] = panel;
      panels[panel_count].start = arc.tau0;
      panels[panel_count].end = 1.0;
      panels[panel_count++].chi = 0.0;
    }
  }
  // all panels, two at a time
  BandTerms sums[6];
  int next = 0;
  for (; next + 1 < panel_count; next += 2) IntegratePanels<kDerivatives, 2>(rule, k, panels + next, sums + next);
  if (next < panel_count) IntegratePanels<kDerivatives, 1>(rule, k, panels + next, sums + next);

  BandTerms out;
  for (int i = 0; i < arc_count; ++i) {
    const EdgeArc& arc = arcs[i];
    const int j = arc.circle;
    const double big_r = arc.radius, scale = 4.0 * big_r, sign = j == 0 ? -1.0 : 1.0;
    BandTerms terms;
    if (arc.whole < 1.0) {
      BandTerms direct;
      for (int p = arc.direct; p < arc.direct + arc.direct_count; ++p) {
        direct.f += sums[p].f;
        direct.rho += sums[p].rho;
        direct.f_eps += sums[p].f_eps;
        direct.rho_eps += sums[p].rho_eps;
        direct.f_d += sums[p].f_d;
        direct.rho_d += sums[p].rho_d;
      }
      const double part = (1.0 - arc.whole) * scale;
      terms.f = part * direct.f;
      terms.rho = part * direct.rho;
      terms.f_eps = part * direct.f_eps;
      terms.rho_eps = part * direct.rho_eps;
      terms.f_d = -part * direct.f_d;
      terms.rho_d = -part * direct.rho_d;
      if (arc.chi > 0.0) {
        // the subtracted parts, with M_k = int_0^u0 u^2k/rho du = (u0^(2k-1) rho_0 - (2k-1) Delta^2 M_(k-1))
        // / (2k b^2) and N_k = int_0^u0 u^2k rho du = Delta^2 M_k + b^2 M_(k+1)
        const double delta = arc.delta, delta2 = delta * delta, b2 = arc.b * arc.b, inverse_b2 = 1.0 / b2;
        const double u0 = arc.u0, u02 = u0 * u0, rho0 = arc.rho0;
        const double m0 = arc.gap > 0 ? delta * std::log((arc.reach + rho0) / arc.gap) / arc.b : 0.0;  // Delta M_0
        const double m0d = delta * m0;  // Delta^2 M_0
        const double m1 = 0.5 * (u0 * rho0 - m0d) * inverse_b2;
        const double m2 = 0.25 * (u02 * u0 * rho0 - 3.0 * delta2 * m1) * inverse_b2;
        const double m3 = (1.0 / 6.0) * (u02 * u02 * u0 * rho0 - 5.0 * delta2 * m2) * inverse_b2;
        const double n0 = m0d + b2 * m1, n1 = delta2 * m1 + b2 * m2, n2 = delta2 * m2 + b2 * m3;
        const double subtracted = arc.chi * part;
        terms.f -= subtracted * 0.5 * (m0d - 1.5 * delta2 * m1 - (b2 + delta2) * m2 - 0.5 * b2 * m3);
        terms.rho -= subtracted * (1.0 / 3.0) * (delta * n0 + (2.0 * d + 0.5 * delta) * n1 + d * n2);
        if constexpr (kDerivatives) {
          terms.f_d += subtracted * (m0 - (1.5 * delta + 2.0 * big_r) * m1 + (3.0 * big_r - delta) * m2 +
                                     2.0 * big_r * m3);
          terms.rho_d += subtracted * (n0 - 1.5 * n1 - n2);
        }
      }
    }
    if (arc.whole > 0.0) {
      // the same integrands (s - 1 continued as its polynomial beyond the band) over the whole circle are
      // integrals over the disk, closed forms with Phi_R and Psi_R (A = pi R^2, int rho^2 dA = A (R^2/2 + d^2),
      // int rho^4 dA = A (R^4/3 + 2 R^2 d^2 + d^4), int (x - d) dA = -A d, int rho^2 (x - d) dA = -A d (R^2 +
      // d^2)); less the rest of the circle, tau in (tau_0, 1), which is far from the slip centre
      const BandTerms rest = arc.complement >= 0 ? sums[arc.complement] : BandTerms();
      const double area = kPi * big_r * big_r, r2 = big_r * big_r, d2 = d * d;
      const double ie = k.inverse_eps, ie2 = k.inverse_eps2, ie3 = k.inverse_eps3, ie4 = k.inverse_eps4;
      const double second = area * (0.5 * r2 + d2), fourth = area * (r2 * r2 * (1.0 / 3.0) + 2.0 * r2 * d2 + d2 * d2);
      const double gradient = potential.disk_gradient[j], psi = potential.disk_psi[j];
      const double whole = arc.whole;
      terms.f += whole * (gradient - area * d * (1.5 * ie - 0.5 * (r2 + d2) * ie3) - scale * rest.f);
      terms.rho += whole * (1.5 * ie * second - 0.5 * ie3 * fourth - psi - d * gradient - scale * rest.rho);
      if constexpr (kDerivatives) {
        terms.f_d += whole * (potential.disk_curvature[j] - area * (1.5 * ie - 0.5 * (r2 + 3.0 * d2) * ie3) +
                              scale * rest.f_d);
        terms.f_eps += whole * (-area * d * (1.5 * (r2 + d2) * ie4 - 1.5 * ie2) - scale * rest.f_eps);
        terms.rho_d += whole * (area * d * (3.0 * ie - 2.0 * (r2 + d2) * ie3) - gradient + scale * rest.rho_d);
        terms.rho_eps += whole * (1.5 * ie4 * fourth - 1.5 * ie2 * second - scale * rest.rho_eps);
      }
    }
    out.f += sign * terms.f;
    out.rho += sign * terms.rho;
    out.f_eps += sign * terms.f_eps;
    out.rho_eps += sign * terms.rho_eps;
    out.f_d += sign * terms.f_d;
    out.rho_d += sign * terms.rho_d;
  }
  // the band arcs t in (t_2, t_1), mirrored
  if (lambda < 1.0) {
    const double sweep = std::atan2(std::max(sin_t[0] * cos_t[1] - cos_t[0] * sin_t[1], 0.0),
                                    cos_t[0] * cos_t[1] + sin_t[0] * sin_t[1]);
    const double keep = 1.0 - lambda, rise = sin_t[0] - sin_t[1];
    out.f -= keep * 0.2 * eps * eps * rise;
    out.rho -= keep * (1.0 / 12.0) * eps * eps * eps * sweep;
    out.f_eps -= keep * 0.4 * eps * rise;
    out.rho_eps -= keep * 0.25 * eps * eps * sweep;
  }
  return out;
}

// Beyond this many R_2 the slip centre is so far that the tensor rule is used even where the band's edge crosses
// the annulus: its error there falls like d^-2 (3e-9 at 1000 R_2, 3e-11 at 1e4 R_2 with the default order)
// while the closed form's torque, a difference of terms ~d/R_2 larger than itself, loses digits like d
// (8e-11 at 1000 R_2, 7e-9 at 1e4 R_2): they cross near 2000 R_2 at ~5e-10.
constexpr double kTensorOnly = 2000.0;

// force_u and torque_m in units of mu P_a (F = -mu P_a force_u U^, T = -sgn(dw) mu P_a torque_m) for a = |U| and
// omega = |dw| > 0, and, if asked for, their derivatives in a and omega
struct SlipResponse {
  double force = 0, torque = 0;
  double force_a = 0, force_omega = 0, torque_a = 0, torque_omega = 0;
};

// ---- the tensor rule in the frame of U (the mirror symmetry about U halves the circle) -------------------
// With U = a U^, the slip spin b = |dw| r >= 0 (dw < 0 is the mirror image) and psi from U^, the slip is
// w = (a - b sin psi) U^ + b cos psi U^perp, |w|^2 = a^2 + b^2 - 2ab sin psi. Returns
//   force_u  = sum W g (a - b sin psi),   torque_m = sum W g r (b - a sin psi),   g = s(|w|)/|w|
// so that F = -mu P force_u U^ and T = -sgn(dw) mu P torque_m. g -> 1.5/v_eps at |w| -> 0: no division by 0.
// The derivatives follow node by node with dg/d|w|^2 = -0.5/v_eps^3 in the band, -g^3/2 outside.
template <bool kDerivatives>
SlipResponse TensorRule(const EndFaceQuadrature& q, double a, double omega, double v) {
  const std::vector<double>& radius = q.ring_radius();
  const std::vector<double>& ring_weight = q.ring_weight();
  const double* sin_psi = q.half_circle_cos().data();  // psi = pi/2 + 2 pi j/M: sin psi = cos(2 pi j/M)
  const double* weight = q.half_circle_weight().data();
  const int angular = static_cast<int>(q.half_circle_cos().size());
  const double v2 = v * v, inside0 = 1.5 / v, inside2 = 0.5 / (v2 * v);
  SlipResponse out;
  for (size_t i = 0; i < radius.size(); ++i) {
    const double r = radius[i], b = omega * r;
    const double base = a * a + b * b, cross = 2.0 * a * b;
    double s0 = 0.0, s1 = 0.0, t0 = 0.0, t1 = 0.0, t2 = 0.0;
    for (int j = 0; j < angular; ++j) {
      const double w2 = std::max(base - cross * sin_psi[j], 0.0);
      const double g = w2 < v2 ? inside0 - inside2 * w2 : 1.0 / std::sqrt(w2);
      s0 += weight[j] * g;
      s1 += weight[j] * sin_psi[j] * g;
      if constexpr (kDerivatives) {
        const double slope = w2 < v2 ? -inside2 : -0.5 * g * g * g;  // dg / d|w|^2
        const double along = a - b * sin_psi[j], across = b - a * sin_psi[j];
        t0 += weight[j] * slope * along * along;
        t1 += weight[j] * slope * along * across;
        t2 += weight[j] * slope * across * across;
      }
    }
    out.force += ring_weight[i] * (a * s0 - b * s1);
    out.torque += ring_weight[i] * r * (b * s0 - a * s1);
    if constexpr (kDerivatives) {
      out.force_a += ring_weight[i] * (s0 + 2.0 * t0);
      out.force_omega += ring_weight[i] * r * (2.0 * t1 - s1);
      out.torque_omega += ring_weight[i] * r * r * (s0 + 2.0 * t2);
    }
  }
  out.torque_a = out.force_omega;  // the Hessian of the dissipation is symmetric
  return out;
}

template <bool kDerivatives>
SlipResponse Respond(const EndFaceQuadrature& quadrature, double a, double omega, double v) {
  const double r1 = quadrature.r1(), r2 = quadrature.r2();
  const double eps = v / omega;  // [m] radius of the regularization band about the slip centre
  SlipResponse out;
  if (a == 0) {
    // pure spin: T = -sgn(dw) mu P 2 pi int r^2 s(|dw| r) dr, = -sgn(dw) T_a once |dw| R_1 >= v_eps; for small U
    // the force is -mu P U pi int (s'(|dw| r) + s(|dw| r)/(|dw| r)) r dr (the phi-average of ds(w)w^/dw)
    const double inverse_eps = omega / v;
    out.torque = 2.0 * kPi *
                 (eps <= r1 ? (r2 * r2 * r2 - r1 * r1 * r1) / 3.0
                            : RegularizedSecondMoment(r2, inverse_eps) - RegularizedSecondMoment(r1, inverse_eps));
    if constexpr (kDerivatives) {
      const double slope =
          RegularizedSecondMomentSlope(r2, inverse_eps) - RegularizedSecondMomentSlope(r1, inverse_eps);
      out.torque_omega = 2.0 * kPi / v * slope;
      const double band_end = std::min(r2, std::max(r1, eps));  // in the band: s' + s/x = 3/v - 2 x^2/v^3
      auto band = [&](double r) { return r * r * (1.5 / v - 0.5 * omega * omega * r * r / (v * v * v)); };
      out.force_a = kPi * (band(band_end) - band(r1) + (r2 - band_end) / omega);
    }
    return out;
  }
  if (a + omega * r2 <= v || (a >= omega * kTensorOnly * r2 && v > a - omega * r2)) {
    // the whole annulus in the band (polynomial integrand: exact for >= 3 radial, >= 4 angular points), or the
    // band's edge crossing the annulus with the slip centre beyond 2000 R_2 (nearly uniform translation: the
    // tensor rule's error is ~4e-6 (R_2 / (0.1 d))^2 there)
    return TensorRule<kDerivatives>(quadrature, a, omega, v);
  }
  // the Coulomb closed form about the slip centre, then the band's correction (products, not d and eps, in the
  // tests: d = |U|/|dw| may overflow as dw -> 0)
  const AnnulusPotential potential = Potential(r1, r2, a, omega, kDerivatives);
  out.force = potential.gradient;
  out.torque = potential.psi;
  if constexpr (kDerivatives) {
    // d/da = (1/omega) d/dd, d/domega = -(d/omega) d/dd at fixed eps (and -(eps/omega) d/deps)
    out.force_a = potential.curvature / omega;
    out.force_omega = -potential.curvature_d / omega;
    out.torque_a = -potential.curvature_d / omega;
    out.torque_omega = potential.curvature_d2 / omega;
  }
  if (a - v >= omega * r1 && a + v <= omega * r2) {
    out.torque -= kPi * eps * eps * eps / 12.0;  // the whole band inside: 2 pi Q2(eps), no net force
    if constexpr (kDerivatives) out.torque_omega += 0.25 * kPi * eps * eps * eps / omega;
  } else if (!(a + v <= omega * r1 || a - v >= omega * r2)) {
    // the band straddles an edge (then d <= 2000 R_2 + eps: finite)
    const double d = a / omega;
    const BandTerms j = BandCorrection<kDerivatives>(r1, r2, d, eps, potential);
    out.force -= j.f;
    out.torque += j.rho + d * j.f;
    if constexpr (kDerivatives) {
      const double f_a = j.f_d / omega, f_omega = -(d * j.f_d + eps * j.f_eps) / omega;
      const double rho_a = j.rho_d / omega, rho_omega = -(d * j.rho_d + eps * j.rho_eps) / omega;
      out.force_a -= f_a;
      out.force_omega -= f_omega;
      out.torque_a += rho_a + j.f / omega + d * f_a;
      out.torque_omega += rho_omega - d / omega * j.f + d * f_omega;
    }
  }
  return out;
}

template <bool kDerivatives>
void Evaluate(const EndFaceQuadrature& quadrature, double normal_force, double mu, const Eigen::Vector2d& slip,
              double spin_slip, double v, bool in_plane, EndFaceFrictionDerivatives* result) {
  EndFaceFriction& out = result->value;
  if (!(normal_force > 0) || !(mu > 0)) return;
  const double r1 = quadrature.r1(), r2 = quadrature.r2();

  // the paper's own end-face model: the closed-form torque at the mean radius, no in-plane force
  if (!in_plane) {
    const double t_a = EndFaceSpinTorque(normal_force, mu, r1, r2), r_m = 0.5 * (r1 + r2);
    out.torque_on_rotor = -t_a * SmoothSign(spin_slip * r_m, v);
    out.power = out.torque_on_rotor * spin_slip;
    if constexpr (kDerivatives) result->torque_by_spin = -t_a * r_m * SmoothSignDerivative(spin_slip * r_m, v);
    return;
  }

  // |U| (hypot only if the squares underflow: the norm of a nonzero U must not come out 0)
  double a = slip.norm();
  if (a == 0 && !slip.isZero(0.0)) a = std::hypot(slip.x(), slip.y());
  const double omega = std::abs(spin_slip);
  const double mu_f = mu * normal_force;
  // d torque / d dw at dw = 0, from the phi-average of the linearized slip: -mu F_a (R_1^2 + R_2^2)/4 (s' + s/a)
  const double spin_moment = 0.25 * (r1 * r1 + r2 * r2);
  if (a == 0 && omega == 0) {
    // SmoothSign(0) = 0: no slip, no friction; slope 1.5/v_eps in every direction
    if constexpr (kDerivatives) {
      result->force_by_slip = -mu_f * 1.5 / v * Eigen::Matrix2d::Identity();
      result->torque_by_spin = -mu_f * spin_moment * 3.0 / v;
    }
    return;
  }

  // pure translation: uniform slip, F = -mu F_a s(|U|) U^, no torque
  if (omega == 0) {
    const double s = SmoothSign(a, v);
    out.force_on_rotor = -mu_f * s / a * slip;
    out.power = out.force_on_rotor.dot(slip);
    if constexpr (kDerivatives) {
      const Eigen::Vector2d n = slip / a;
      const double slope = SmoothSignDerivative(a, v);
      result->force_by_slip =
          -mu_f * (slope * n * n.transpose() + s / a * (Eigen::Matrix2d::Identity() - n * n.transpose()));
      result->torque_by_spin = -mu_f * spin_moment * (slope + s / a);
    }
    return;
  }

  const double mu_p = mu_f / (kPi * (r2 * r2 - r1 * r1));  // mu P_a
  const SlipResponse response = Respond<kDerivatives>(quadrature, a, omega, v);
  const Eigen::Vector2d direction = a > 0 ? Eigen::Vector2d(slip / a) : Eigen::Vector2d::UnitX();
  const double sign = spin_slip < 0 ? -1.0 : 1.0;
  out.force_on_rotor = -mu_p * response.force * direction;
  out.torque_on_rotor = -sign * mu_p * response.torque;
  out.power = out.force_on_rotor.dot(slip) + out.torque_on_rotor * spin_slip;
  if constexpr (kDerivatives) {
    if (a > 0) {
      const Eigen::Matrix2d along = direction * direction.transpose();
      result->force_by_slip =
          -mu_p * (response.force_a * along + response.force / a * (Eigen::Matrix2d::Identity() - along));
    } else {
      result->force_by_slip = -mu_p * response.force_a * Eigen::Matrix2d::Identity();  // isotropic at U = 0
    }
    result->force_by_spin = -mu_p * sign * response.force_omega * direction;
    result->torque_by_slip = -sign * mu_p * response.torque_a * direction.transpose();
    result->torque_by_spin = -mu_p * response.torque_omega;
  }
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
  EndFaceFrictionDerivatives result;
  Evaluate<false>(quadrature, normal_force, mu, translational_slip, spin_slip, regularization_velocity, in_plane,
                  &result);
  return result.value;
}

EndFaceFrictionDerivatives EvaluateEndFaceFrictionDerivatives(const EndFaceQuadrature& quadrature,
                                                              double normal_force, double mu,
                                                              const Eigen::Vector2d& translational_slip,
                                                              double spin_slip, double regularization_velocity,
                                                              bool in_plane) {
  EndFaceFrictionDerivatives result;
  Evaluate<true>(quadrature, normal_force, mu, translational_slip, spin_slip, regularization_velocity, in_plane,
                 &result);
  return result;
}

double EndFaceSpinTorque(double normal_force, double mu, double r1, double r2) {
  // paper §2.2: T_a = 2 mu F_a (R_2^3 - R_1^3) / (3 (R_2^2 - R_1^2))
  return 2.0 * mu * normal_force * (r2 * r2 * r2 - r1 * r1 * r1) / (3.0 * (r2 * r2 - r1 * r1));
}

}  // namespace tdb
