#include "swarmc/simulate/cvodes_system.hpp"

#include <cvodes/cvodes.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>

#include "swarmc/base/stopwatch.hpp"
#include "swarmc/simulate/sundials_kernels.hpp"

namespace swarmc {
namespace {

// Adams's fixed-point iterations stop when the correction is estimated below
// this fraction of the local error tolerance.
constexpr double kFixedPointConvergence = 0.02;

bool all_finite(const double* x, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* p = static_cast<OdeSystem*>(data);
  const auto t0 = Clock::now();
  double* out = N_VGetArrayPointer(ydot);
  if (p->rhs_through_point) {
    const double* v = p->rhs_point.velocity(t, N_VGetArrayPointer(y));
    std::copy(v, v + 3 * p->n, out);
  } else {
    p->rhs.velocity_only(t, N_VGetArrayPointer(y), out);
    p->rhs_point.forget();
  }
  p->stats->rhs_seconds += seconds_since(t0);
  return all_finite(out, 3 * p->n) ? 0 : 1;  // recoverable: CVODES retries a smaller step
}

// W_i' = m |a_i . v_i| and dv_i' = |a_i|, with a the exact acceleration along the flow.
int quad_fn(sunrealtype t, N_Vector y, N_Vector qdot, void* data) {
  auto* p = static_cast<OdeSystem*>(data);
  const auto t0 = Clock::now();
  const double* vs = p->rhs_point.velocity(t, N_VGetArrayPointer(y));
  const double* as = p->rhs_point.acceleration();
  double* q = N_VGetArrayPointer(qdot);
  for (std::size_t i = 0; i < p->n; ++i) {
    const double* a = &as[3 * i];
    const double* v = &vs[3 * i];
    q[i] = p->mass * std::fabs(a[0] * v[0] + a[1] * v[1] + a[2] * v[2]);
    q[p->n + i] = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  }
  p->stats->quad_seconds += seconds_since(t0);
  return all_finite(q, 2 * p->n) ? 0 : 1;
}

int dense_jac_fn(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
                 N_Vector) {
  auto* p = static_cast<OdeSystem*>(data);
  const auto t0 = Clock::now();
  p->jac.velocity(t, N_VGetArrayPointer(y), p->v.data());
  p->jac.jacobian(SUNDenseMatrix_Data(J), static_cast<std::size_t>(SUNDenseMatrix_Rows(J)));
  p->stats->jac_seconds += seconds_since(t0);
  return 0;
}

int jtimes_setup_fn(sunrealtype t, N_Vector y, N_Vector, void* data) {
  auto* p = static_cast<OdeSystem*>(data);
  const auto t0 = Clock::now();
  p->jac.velocity(t, N_VGetArrayPointer(y), p->v.data());
  p->stats->jac_seconds += seconds_since(t0);
  return 0;
}

int jtimes_fn(N_Vector w, N_Vector Jw, sunrealtype, N_Vector, N_Vector, void* data, N_Vector) {
  auto* p = static_cast<OdeSystem*>(data);
  const auto t0 = Clock::now();
  p->jac.derivative(N_VGetArrayPointer(w), 0.0, N_VGetArrayPointer(Jw));
  p->stats->jac_seconds += seconds_since(t0);
  return 0;
}

void error_fn(int, const char* module, const char* function, char* msg, void* data) {
  static_cast<OdeSystem*>(data)->error = std::string(module) + " " + function + ": " + msg;
}

// The context and the vectors: y and the quadratures at the start.
void create_vectors(Sundials& sun, std::size_t n, const StartState& start) {
  if (SUNContext_Create(nullptr, &sun.ctx) != 0) throw SimulationError("SUNContext_Create failed");
  const auto len = static_cast<sunindextype>(3 * n);
  // Serial vectors with our compiled arithmetic (sundials_kernels.hpp), fused operations included.
  sun.y = new_serial_vector(len, sun.ctx);
  sun.dky = new_serial_vector(len, sun.ctx);
  sun.dky1 = new_serial_vector(len, sun.ctx);
  sun.q = new_serial_vector(static_cast<sunindextype>(2 * n), sun.ctx);
  if (!sun.y || !sun.dky || !sun.dky1 || !sun.q) throw SimulationError("N_VNew_Serial failed");
  std::copy(start.x, start.x + 3 * n, N_VGetArrayPointer(sun.y));
  std::copy(start.q, start.q + 2 * n, N_VGetArrayPointer(sun.q));
}

// BDF's Newton iterations: a dense LU on the exact Jacobian, or GMRES on its exact products.
void attach_newton(Sundials& sun, OdeSystem& system, LinearSolver linear_solver) {
  if (linear_solver == LinearSolver::Dense) {
    const auto len = static_cast<sunindextype>(3 * system.n);
    sun.A = new_dense_matrix(len, len, sun.ctx);
    sun.LS = new_dense_lu_solver(sun.A, sun.ctx);
    if (!sun.LS) throw SimulationError("dense linear solver: allocation failed");
    check(CVodeSetLinearSolver(sun.cvode, sun.LS, sun.A), "CVodeSetLinearSolver", system);
    check(CVodeSetJacFn(sun.cvode, dense_jac_fn), "CVodeSetJacFn", system);
  } else {
    sun.LS = SUNLinSol_SPGMR(sun.y, SUN_PREC_NONE, 0, sun.ctx);
    check(CVodeSetLinearSolver(sun.cvode, sun.LS, nullptr), "CVodeSetLinearSolver", system);
    check(CVodeSetJacTimes(sun.cvode, jtimes_setup_fn, jtimes_fn), "CVodeSetJacTimes", system);
  }
}

// Adams's fixed-point iterations.
void attach_fixed_point(Sundials& sun, OdeSystem& system) {
  sun.NLS = SUNNonlinSol_FixedPoint(sun.y, 0, sun.ctx);
  check(CVodeSetNonlinearSolver(sun.cvode, sun.NLS), "CVodeSetNonlinearSolver", system);
  // The local error estimate is the corrector's correction, so iteration
  // error left by the default test (0.1 of the tolerance, made for Newton)
  // is taken for truncation error and forces more, shorter steps for no
  // better fuel (BENCHMARKS.md#bench-integrators).
  check(CVodeSetNonlinConvCoef(sun.cvode, kFixedPointConvergence), "CVodeSetNonlinConvCoef", system);
}

}  // namespace

OdeSystem::OdeSystem(const Field& field, std::size_t craft, double cutoff, double craft_mass,
                     SolverStats& solver_stats, const std::vector<double>& obstacle_cutoffs)
    : rhs(field, craft, cutoff, obstacle_cutoffs),
      jac(field, craft, cutoff, obstacle_cutoffs),
      rhs_point(rhs),
      n(craft),
      mass(craft_mass),
      v(3 * craft),
      stats(&solver_stats) {}

void check(int flag, const char* what, const OdeSystem& system) {
  if (flag < 0)
    throw SimulationError(std::string(what) + " failed (flag " + std::to_string(flag) + ")" +
                          (system.error.empty() ? "" : ": " + system.error));
}

Sundials::~Sundials() {
  if (cvode) CVodeFree(&cvode);
  if (LS) SUNLinSolFree(LS);
  if (NLS) SUNNonlinSolFree(NLS);
  if (A) SUNMatDestroy(A);
  for (N_Vector v : {y, q, dky, dky1})
    if (v) N_VDestroy(v);
  if (ctx) SUNContext_Free(&ctx);
}

void set_up_cvodes(Sundials& sun, OdeSystem& system, const RunSettings& settings, double t_final,
                   const StartState& start) {
  create_vectors(sun, system.n, start);
  const bool bdf = settings.integrator == Integrator::BDF;
  sun.cvode = CVodeCreate(bdf ? CV_BDF : CV_ADAMS, sun.ctx);
  if (!sun.cvode) throw SimulationError("CVodeCreate failed");
  CVodeSetErrHandlerFn(sun.cvode, error_fn, &system);
  check(CVodeInit(sun.cvode, rhs_fn, start.t, sun.y), "CVodeInit", system);
  check(CVodeSetUserData(sun.cvode, &system), "CVodeSetUserData", system);
  check(CVodeSStolerances(sun.cvode, settings.rtol, settings.atol), "CVodeSStolerances", system);
  check(CVodeSetStopTime(sun.cvode, t_final), "CVodeSetStopTime", system);
  check(CVodeQuadInit(sun.cvode, quad_fn, sun.q), "CVodeQuadInit", system);
  check(CVodeQuadSStolerances(sun.cvode, settings.rtol, settings.atol), "CVodeQuadSStolerances", system);
  check(CVodeSetQuadErrCon(sun.cvode, SUNTRUE), "CVodeSetQuadErrCon", system);
  if (bdf)
    attach_newton(sun, system, settings.linear_solver);
  else
    attach_fixed_point(sun, system);
}

void add_counters(const Sundials& sun, Integrator integrator, SolverStats& st) {
  long v = 0;
  CVodeGetNumRhsEvals(sun.cvode, &v); st.rhs_evals += v;
  CVodeGetQuadNumRhsEvals(sun.cvode, &v); st.quad_evals += v;
  CVodeGetNumErrTestFails(sun.cvode, &v); st.error_test_failures += v;
  CVodeGetNumNonlinSolvIters(sun.cvode, &v); st.nonlinear_iterations += v;
  CVodeGetNumNonlinSolvConvFails(sun.cvode, &v); st.convergence_failures += v;
  if (integrator == Integrator::BDF) {
    CVodeGetNumJacEvals(sun.cvode, &v); st.jac_evals += v;
    CVodeGetNumJtimesEvals(sun.cvode, &v); st.jtimes_evals += v;
    CVodeGetNumLinIters(sun.cvode, &v); st.linear_iterations += v;
  }
}

}  // namespace swarmc
