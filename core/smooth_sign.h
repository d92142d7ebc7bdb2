// The regularized sign used by every Coulomb law of the model (radial and end-face friction, bearing drag).
#ifndef TDB_CORE_SMOOTH_SIGN_H_
#define TDB_CORE_SMOOTH_SIGN_H_

namespace tdb {

// C1 cubic smooth sign of v with half-width w > 0: s = (v/w)(3 - (v/w)^2)/2 for |v| < w, sign(v) beyond.
// Exact Coulomb outside the band |v| < w (so results converge as w -> 0 without a tail), slope 1.5/w at zero,
// and a continuous derivative at |v| = w, so Newton's method needs no event at the band's edges.
inline double SmoothSign(double v, double w) {
  if (v >= w) return 1.0;
  if (v <= -w) return -1.0;
  const double u = v / w;
  return 0.5 * u * (3.0 - u * u);
}

// d SmoothSign / dv, for analytic Jacobians.
inline double SmoothSignDerivative(double v, double w) {
  if (v >= w || v <= -w) return 0.0;
  const double u = v / w;
  return 1.5 * (1.0 - u * u) / w;
}

}  // namespace tdb

#endif  // TDB_CORE_SMOOTH_SIGN_H_
