#include "core/cvodes_common.h"

#include <algorithm>
#include <array>
#include <cmath>

#include <cvodes/cvodes.h>

#include <nvector/nvector_serial.h>
#include <sunmatrix/sunmatrix_dense.h>

namespace tdb {
namespace {

using RateMatrix = Eigen::Matrix<double, kNewtonRates, kNewtonRates>;
using ThermalMatrix = Eigen::Matrix<double, kThermalNodes, kThermalNodes>;

// Index into v of the rate of position q_k (the ring spin omega_b sits between the inner and outer ring rates).
constexpr int RateOfPosition(int k) { return k <= kZi ? k : k + 1; }

SUNLinearSolver_Type NewtonSolverType(SUNLinearSolver) { return SUNLINEARSOLVER_DIRECT; }
SUNLinearSolver_ID NewtonSolverId(SUNLinearSolver) { return SUNLINEARSOLVER_CUSTOM; }
int NewtonSolverSetup(SUNLinearSolver, SUNMatrix) { return SUNLS_SUCCESS; }
int NewtonSolverSolve(SUNLinearSolver solver, SUNMatrix, N_Vector x, N_Vector b, sunrealtype) {
  const NewtonSystem& n = *static_cast<const NewtonSystem*>(solver->content);
  const double* rhs = N_VGetArrayPointer(b);
  double* out = N_VGetArrayPointer(x);
  // dv = M_v^-1 (r_v + gamma A r_q), A = da/dq the rows of the rates against the positions
  std::array<double, kNewtonRates> dv;
  for (int i = 0; i < kNewtonRates; ++i) {
    double sum = 0;
    for (int k = 0; k < kNewtonPositions; ++k) sum += n.jacobian(kNewtonPositions + i, k) * rhs[k];
    dv[i] = rhs[kNewtonPositions + i] + n.gamma * sum;
  }
  n.lu.SolveInPlace(dv.data());
  for (int k = 0; k < kNewtonPositions; ++k) out[k] = rhs[k] + n.gamma * dv[RateOfPosition(k)];
  for (int k = 0; k < kNewtonRates; ++k) out[kNewtonPositions + k] = dv[k];
  for (int k = 0; k < kThermalNodes; ++k) out[kFirstTemperature + k] = rhs[kFirstTemperature + k];
  n.thermal_lu.SolveInPlace(out + kFirstTemperature);
  return SUNLS_SUCCESS;
}
int NewtonSolverFree(SUNLinearSolver solver) {
  solver->content = nullptr;  // the NewtonSystem belongs to the caller
  SUNLinSolFreeEmpty(solver);
  return SUNLS_SUCCESS;
}

}  // namespace

bool NewtonSystem::Factor(double new_gamma) {
  const auto b = jacobian.block<kNewtonRates, kNewtonRates>(kNewtonPositions, kNewtonPositions);
  const auto a = jacobian.block<kNewtonRates, kNewtonPositions>(kNewtonPositions, 0);
  RateMatrix reduced = RateMatrix::Identity() - new_gamma * b;
  for (int k = 0; k < kNewtonPositions; ++k) reduced.col(RateOfPosition(k)) -= new_gamma * new_gamma * a.col(k);
  const bool regular =
      lu.Compute(reduced) &&
      thermal_lu.Compute(ThermalMatrix::Identity() -
                         new_gamma * jacobian.block<kThermalNodes, kThermalNodes>(kFirstTemperature, kFirstTemperature));
  gamma = new_gamma;
  return regular;
}

SUNLinearSolver MakeNewtonSolver(NewtonSystem* system, SUNContext context) {
  SUNLinearSolver solver = SUNLinSolNewEmpty(context);
  if (!solver) return nullptr;
  solver->content = system;
  solver->ops->gettype = NewtonSolverType;
  solver->ops->getid = NewtonSolverId;
  solver->ops->setup = NewtonSolverSetup;
  solver->ops->solve = NewtonSolverSolve;
  solver->ops->free = NewtonSolverFree;
  return solver;
}

void InitDropIntegrator(void* memory, SUNContext context, CVRhsFn rhs, void* user_data, N_Vector y, double rtol,
                        N_Vector atol, NewtonSystem* newton, CVLsLinSysFn linear_system,
                        const SimulationOptions& options, SUNMatrix* matrix, SUNLinearSolver* solver,
                        const std::function<void(int, const char*)>& check) {
  check(CVodeInit(memory, rhs, 0.0, y), "CVodeInit");
  check(CVodeSetUserData(memory, user_data), "CVodeSetUserData");
  check(CVodeSVtolerances(memory, rtol, atol), "CVodeSVtolerances");
  *matrix = SUNDenseMatrix(kStateSize, kStateSize, context);
  *solver = MakeNewtonSolver(newton, context);
  check(CVodeSetLinearSolver(memory, *solver, *matrix), "CVodeSetLinearSolver");
  check(CVodeSetLinSysFn(memory, linear_system), "CVodeSetLinSysFn");
  SetDropIntegratorOptions(memory, options, check);
}

void SetDropIntegratorOptions(void* memory, const SimulationOptions& options,
                              const std::function<void(int, const char*)>& check) {
  check(CVodeSetMaxOrd(memory, 2), "CVodeSetMaxOrd");
  check(CVodeSetJacEvalFrequency(memory, 3), "CVodeSetJacEvalFrequency");
  check(CVodeSetLSetupFrequency(memory, 3), "CVodeSetLSetupFrequency");
  check(CVodeSetMaxNumSteps(memory, options.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetMaxStep(memory, std::min(1e-3, options.duration)), "CVodeSetMaxStep");
  check(CVodeSetStopTime(memory, options.duration), "CVodeSetStopTime");
}

CvodesSession::CvodesSession() { SUNContext_Create(nullptr, &context_); }

CvodesSession::~CvodesSession() {
  if (memory_) CVodeFree(&memory_);
  if (solver_) SUNLinSolFree(solver_);
  if (matrix_) SUNMatDestroy(matrix_);
  for (N_Vector v : {y_, q_, atol_, scratch_, scratch_q_})
    if (v) N_VDestroy(v);
  SUNContext_Free(&context_);
}

void AddSolverCounters(void* memory, SolverStatistics* stats) {
  long steps = 0, rhs = 0, ls_rhs = 0, jacobians = 0, newton = 0, newton_fail = 0, error_fail = 0;
  CVodeGetNumSteps(memory, &steps);
  CVodeGetNumRhsEvals(memory, &rhs);
  CVodeGetNumLinRhsEvals(memory, &ls_rhs);
  CVodeGetNumJacEvals(memory, &jacobians);
  CVodeGetNumNonlinSolvIters(memory, &newton);
  CVodeGetNumNonlinSolvConvFails(memory, &newton_fail);
  CVodeGetNumErrTestFails(memory, &error_fail);
  stats->steps += steps;
  stats->rhs_evaluations += rhs + ls_rhs;
  stats->jacobian_evaluations += jacobians;
  stats->newton_iterations += newton;
  stats->newton_convergence_failures += newton_fail;
  stats->error_test_failures += error_fail;
}

double RadialImpactSpeed(const double* y) {
  const double rho_x = y[kX] - y[kXi], rho_y = y[kY] - y[kYi];
  const double rho = std::max(std::hypot(rho_x, rho_y), 1e-300);
  return std::abs(rho_x * (y[kVx] - y[kVxi]) + rho_y * (y[kVy] - y[kVyi])) / rho;
}

double AxialImpactSpeed(const double* y) { return std::abs(y[kVzi] - y[kVz]); }

ContactModes ModesAfterRoots(const ContactModes& before, const int* found, const double* y) {
  ContactModes modes = before;
  if (found[kRootRadialGap] != 0) {
    modes.radial = found[kRootRadialGap] > 0;
    if (modes.radial) modes.radial_impact_speed = RadialImpactSpeed(y);
  }
  if (found[kRootAxialGap] != 0) {
    modes.axial = found[kRootAxialGap] > 0;
    if (modes.axial) modes.axial_impact_speed = AxialImpactSpeed(y);
  }
  return modes;
}

}  // namespace tdb
