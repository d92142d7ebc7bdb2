// What the drop's integrator (core/simulation.cc) and the forward-sensitivity probe (core/sensitivity_probe.cc)
// share of CVODES: the structured Newton solve, the integrator settings of docs/MODEL.md §7, and the contact modes
// after a root.
//
// The Newton system of BDF, M = I - gamma J, solved through its structure, as a SUNLinearSolver. With the mechanical state (q, v), q' = P v for the ten positions (P picks their rates; the ring spin has no
// position state) and v' = a(q, v), eliminating dq leaves the 11 x 11 system (I - gamma B - gamma^2 A P) dv =
// r_v + gamma A r_q, dq = r_q + gamma P dv, with A = da/dq, B = da/dv. The temperatures form their own 5 x 5
// block (the Jacobian leaves out the weak couplings between heat and mechanics, see TouchdownModel::Jacobian).
// Two small LUs instead of the dense 26 x 26 (docs/MODEL.md §7: the dense linear algebra was three quarters of
// the time).
#ifndef TDB_CORE_CVODES_COMMON_H_
#define TDB_CORE_CVODES_COMMON_H_

#include <functional>

#include <Eigen/Core>
#include <cvodes/cvodes.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_linearsolver.h>

#include "core/metrics.h"
#include "core/parameters.h"
#include "core/small_lu.h"
#include "core/touchdown_model.h"

namespace tdb {

inline constexpr int kNewtonPositions = kVx;                              // q = y[0 .. 9]
inline constexpr int kNewtonRates = kFirstTemperature - kNewtonPositions;  // v = y[10 .. 20]

struct NewtonSystem {
  Eigen::Matrix<double, kStateSize, kStateSize> jacobian;  // the last J evaluated (kept while CVODES reuses it)
  SmallLu<kNewtonRates> lu;
  SmallLu<kThermalNodes> thermal_lu;
  double gamma = 0;
  long jacobian_evaluations = 0;

  // Factors M = I - gamma J with the stored `jacobian`; false when a block is singular (CVODES then retries
  // with a smaller step, i.e. a smaller gamma).
  bool Factor(double gamma);
};

// The SUNLinearSolver that solves with `system`'s factorization (the caller's CVLsLinSysFn fills the Jacobian and
// calls Factor). `system` must outlive the solver; SUNLinSolFree leaves it alone. Null when SUNDIALS fails.
SUNLinearSolver MakeNewtonSolver(NewtonSystem* system, SUNContext context);

// CVodeInit of a drop on `memory` (created with CV_BDF): the right-hand side and its user data from t = 0 at y,
// the tolerances, the structured Newton solver of `newton` with its linear-system function (which fills the
// Jacobian and calls NewtonSystem::Factor), and SetDropIntegratorOptions. The matrix (unused, CVODES wants one)
// and the solver are the caller's to free.
void InitDropIntegrator(void* memory, SUNContext context, CVRhsFn rhs, void* user_data, N_Vector y, double rtol,
                        N_Vector atol, NewtonSystem* newton, CVLsLinSysFn linear_system,
                        const SimulationOptions& options, SUNMatrix* matrix, SUNLinearSolver* solver,
                        const std::function<void(int, const char*)>& check);

// docs/MODEL.md §7 on a CVODES memory: BDF order <= 2 (the rings' lightly damped 7-12 kHz modes make higher orders
// unstable), a fresh Jacobian every few steps (the stiff friction direction turns with the whirl), the step
// budget, a largest step of 1 ms and the stop time at the duration. `check(flag, name)` is told each call's flag.
void SetDropIntegratorOptions(void* memory, const SimulationOptions& options,
                              const std::function<void(int, const char*)>& check);

// Owner of the SUNDIALS objects of one drop's integration (one context per call: re-entrant), for the single-plane
// and the rigid-rotor drops.
class CvodesSession {
 public:
  CvodesSession();
  ~CvodesSession();
  CvodesSession(const CvodesSession&) = delete;
  CvodesSession& operator=(const CvodesSession&) = delete;

  SUNContext context_ = nullptr;
  void* memory_ = nullptr;
  SUNMatrix matrix_ = nullptr;
  SUNLinearSolver solver_ = nullptr;
  N_Vector y_ = nullptr, q_ = nullptr, atol_ = nullptr, scratch_ = nullptr, scratch_q_ = nullptr;
};

// Adds the CVODES counters of `memory` to `stats`: they restart at every CVodeReInit, so they are added up
// segment by segment.
void AddSolverCounters(void* memory, SolverStatistics* stats);

// [m/s] the penetration rates whose onset values the velocity-scaled contact laws keep (ContactModes)
double RadialImpactSpeed(const double* y);
double AxialImpactSpeed(const double* y);

// The contact modes after the roots `found` (CVodeGetRootInfo, kRootSize model roots first) at state y: a gap's
// onset (+1) switches its contact on and records its impact speed, a separation (-1) switches it off.
ContactModes ModesAfterRoots(const ContactModes& before, const int* found, const double* y);

}  // namespace tdb

#endif  // TDB_CORE_CVODES_COMMON_H_
