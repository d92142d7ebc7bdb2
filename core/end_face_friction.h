// Coulomb friction on the end-face annulus R_1..R_2 where the rotor shoulder rests on the inner ring
// (paper §2.2, Figure 3; docs/MODEL.md §3): uniform pressure P_a = F_a / (pi (R_2^2 - R_1^2)).
//
// The relative velocity (rotor minus ring) of the point at radius r, angle phi from the ring centre is
// w(r, phi) = U + dw * r * e_phi, with U the translational slip of the rotor material point above the ring
// centre and dw = theta_dot_r - theta_dot_b the spin slip; this is the paper's v_A,rb in housing axes.
// The friction per area is -mu P_a SmoothSign(|w|) w/|w|; integrated it gives the paper's F_a,i, F_a,j and, in
// pure spin slip (U = 0, |dw| R_1 beyond the regularization width), exactly the paper's closed-form torque
// T_a = 2 mu F_a (R_2^3 - R_1^3) / (3 (R_2^2 - R_1^2)).
#ifndef TDB_CORE_END_FACE_FRICTION_H_
#define TDB_CORE_END_FACE_FRICTION_H_

#include <vector>

#include <Eigen/Core>

namespace tdb {

// Tensor quadrature over the annulus: Gauss-Legendre in r, the periodic trapezoid rule in phi (spectral for
// the smooth periodic integrand). Built once per model; its order comes from a convergence test.
// EvaluateEndFaceFriction uses it only where it is exact or spectrally converged with few points (the whole
// annulus inside the regularization band; the slip centre beyond 2000 R_2), and closed forms in complete
// elliptic integrals elsewhere, where a tensor rule cannot resolve the slip vortex: see end_face_friction.cc.
class EndFaceQuadrature {
 public:
  // Default order (convergence study in end_face_friction.cc): 3 radial and 8 angular points integrate the
  // all-in-band (polynomial, degree 5 in r and 2 in sin(phi)) integrand exactly; beyond 2000 R_2, where the
  // band's edge may cross the annulus, the error is < 1e-9 of mu F_a.
  static constexpr int kDefaultRadialPoints = 3;
  static constexpr int kDefaultAngularPoints = 8;
  static EndFaceQuadrature Default(double r1, double r2) {
    return EndFaceQuadrature(r1, r2, kDefaultRadialPoints, kDefaultAngularPoints);
  }

  // 0 < r1 < r2 [m]; radial_points >= 1; angular_points >= 2, rounded up to an even number (the rule is
  // used on the half circle, mirrored).
  EndFaceQuadrature(double r1, double r2, int radial_points, int angular_points);
  double r1() const { return r1_; }
  double r2() const { return r2_; }
  // nodes: radius, cos(phi), sin(phi) and weight w_k (sum of w_k = annulus area), in one flat array each
  const std::vector<double>& radius() const { return radius_; }
  const std::vector<double>& cos_phi() const { return cos_phi_; }
  const std::vector<double>& sin_phi() const { return sin_phi_; }
  const std::vector<double>& weight() const { return weight_; }

  // the same rule factored for the evaluation: radial nodes r_i with weights GL_i r_i (sum = (R_2^2-R_1^2)/2),
  // and the half-circle angular nodes cos(2 pi j / M), j = 0..M/2, with weights (sum = 2 pi)
  const std::vector<double>& ring_radius() const { return ring_radius_; }
  const std::vector<double>& ring_weight() const { return ring_weight_; }
  const std::vector<double>& half_circle_cos() const { return half_cos_; }
  const std::vector<double>& half_circle_weight() const { return half_weight_; }

 private:
  double r1_, r2_;
  std::vector<double> radius_, cos_phi_, sin_phi_, weight_;
  std::vector<double> ring_radius_, ring_weight_, half_cos_, half_weight_;
};

struct EndFaceFriction {
  Eigen::Vector2d force_on_rotor = Eigen::Vector2d::Zero();  // [N] in-plane; the ring gets the opposite
  double torque_on_rotor = 0;  // [N*m] about the ring centre (z); the ring gets the opposite
  // [W] <= 0: power of the friction on the relative motion, force . U + torque * dw (heat = -power)
  double power = 0;
};

// The Jacobian of EvaluateEndFaceFriction in its slip arguments U = (U_x, U_y) and dw, with the value itself.
// Analytic (the closed forms and the band correction differentiated term by term, the tensor rule node by node);
// it is minus the Hessian of the dissipation, so symmetric (force_by_spin = torque_by_slip^T) and negative
// semidefinite. At dw = 0 the torque's slope is that of the linearized slip, at U = 0 the force's is isotropic.
struct EndFaceFrictionDerivatives {
  EndFaceFriction value;  // = EvaluateEndFaceFriction(...) with the same arguments
  Eigen::Matrix2d force_by_slip = Eigen::Matrix2d::Zero();         // [N s/m] d force_on_rotor / d U
  Eigen::Vector2d force_by_spin = Eigen::Vector2d::Zero();         // [N s] d force_on_rotor / d dw
  Eigen::RowVector2d torque_by_slip = Eigen::RowVector2d::Zero();  // [N s] d torque_on_rotor / d U
  double torque_by_spin = 0;                                       // [N m s] d torque_on_rotor / d dw
};

// normal_force F_a [N] >= 0, mu [-], U [m/s], spin_slip dw [rad/s], regularization half-width v_eps [m/s].
// With in_plane == false the force is zero and the torque is the closed form -T_a SmoothSign(dw R_m, v_eps)
// at the mean radius R_m = (R_1 + R_2)/2 (the paper's own model of the end face).
EndFaceFriction EvaluateEndFaceFriction(const EndFaceQuadrature& quadrature, double normal_force, double mu,
                                        const Eigen::Vector2d& translational_slip, double spin_slip,
                                        double regularization_velocity, bool in_plane);

// The value and its derivatives in (U, dw) (same arguments; cost ~1.3-1.6 EvaluateEndFaceFriction calls).
EndFaceFrictionDerivatives EvaluateEndFaceFrictionDerivatives(const EndFaceQuadrature& quadrature,
                                                              double normal_force, double mu,
                                                              const Eigen::Vector2d& translational_slip,
                                                              double spin_slip, double regularization_velocity,
                                                              bool in_plane);

// The paper's closed-form end-face torque magnitude T_a [N*m].
double EndFaceSpinTorque(double normal_force, double mu, double r1, double r2);

}  // namespace tdb

#endif  // TDB_CORE_END_FACE_FRICTION_H_
