#include "swarmc/simulate.hpp"

#include "swarmc/sundials_kernels.hpp"

#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <chrono>
#include <cmath>
#include <memory>

namespace swarmc {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Everything the CVODES callbacks need. The rhs kernel serves the right-hand
// side, the quadrature and the outputs; the Jacobian kernel keeps its point
// between the Jacobian-times-vector setup and the products.
struct Problem {
  FieldKernel rhs, jac;
  std::size_t n;
  double mass;
  std::vector<double> v, a;  // scratch for the quadrature
  SolverStats* stats;
  std::string error;  // the last CVODES error message
};

// Adams's fixed-point iterations stop when the correction is estimated below
// this fraction of the local error tolerance.
constexpr double kFixedPointConvergence = 0.02;

bool all_finite(const double* x, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(x[i])) return false;
  return true;
}

int rhs_fn(sunrealtype t, N_Vector y, N_Vector ydot, void* data) {
  auto* p = static_cast<Problem*>(data);
  const auto t0 = Clock::now();
  double* out = N_VGetArrayPointer(ydot);
  p->rhs.velocity_only(t, N_VGetArrayPointer(y), out);
  p->stats->rhs_seconds += seconds_since(t0);
  return all_finite(out, 3 * p->n) ? 0 : 1;  // recoverable: CVODES retries a smaller step
}

// W_i' = m |a_i . v_i| and dv_i' = |a_i|, with a the exact acceleration along the flow.
int quad_fn(sunrealtype t, N_Vector y, N_Vector qdot, void* data) {
  auto* p = static_cast<Problem*>(data);
  const auto t0 = Clock::now();
  p->rhs.velocity(t, N_VGetArrayPointer(y), p->v.data());
  p->rhs.derivative(p->v.data(), 1.0, p->a.data());
  double* q = N_VGetArrayPointer(qdot);
  for (std::size_t i = 0; i < p->n; ++i) {
    const double* a = &p->a[3 * i];
    const double* v = &p->v[3 * i];
    q[i] = p->mass * std::fabs(a[0] * v[0] + a[1] * v[1] + a[2] * v[2]);
    q[p->n + i] = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  }
  p->stats->quad_seconds += seconds_since(t0);
  return all_finite(q, 2 * p->n) ? 0 : 1;
}

int dense_jac_fn(sunrealtype t, N_Vector y, N_Vector, SUNMatrix J, void* data, N_Vector, N_Vector,
                 N_Vector) {
  auto* p = static_cast<Problem*>(data);
  const auto t0 = Clock::now();
  p->jac.velocity(t, N_VGetArrayPointer(y), p->v.data());
  p->jac.jacobian(SUNDenseMatrix_Data(J), static_cast<std::size_t>(SUNDenseMatrix_Rows(J)));
  p->stats->jac_seconds += seconds_since(t0);
  return 0;
}

int jtimes_setup_fn(sunrealtype t, N_Vector y, N_Vector, void* data) {
  auto* p = static_cast<Problem*>(data);
  const auto t0 = Clock::now();
  p->jac.velocity(t, N_VGetArrayPointer(y), p->v.data());
  p->stats->jac_seconds += seconds_since(t0);
  return 0;
}

int jtimes_fn(N_Vector w, N_Vector Jw, sunrealtype, N_Vector, N_Vector, void* data, N_Vector) {
  auto* p = static_cast<Problem*>(data);
  const auto t0 = Clock::now();
  p->jac.derivative(N_VGetArrayPointer(w), 0.0, N_VGetArrayPointer(Jw));
  p->stats->jac_seconds += seconds_since(t0);
  return 0;
}

void error_fn(int, const char* module, const char* function, char* msg, void* data) {
  static_cast<Problem*>(data)->error = std::string(module) + " " + function + ": " + msg;
}

// RAII owners of the SUNDIALS objects.
struct Sundials {
  SUNContext ctx = nullptr;
  void* cvode = nullptr;
  N_Vector y = nullptr, q = nullptr, dky = nullptr, dky1 = nullptr;
  SUNMatrix A = nullptr;
  SUNLinearSolver LS = nullptr;
  SUNNonlinearSolver NLS = nullptr;
  ~Sundials() {
    if (cvode) CVodeFree(&cvode);
    if (LS) SUNLinSolFree(LS);
    if (NLS) SUNNonlinSolFree(NLS);
    if (A) SUNMatDestroy(A);
    for (N_Vector v : {y, q, dky, dky1})
      if (v) N_VDestroy(v);
    if (ctx) SUNContext_Free(&ctx);
  }
};

void check(int flag, const char* what, const Problem& p) {
  if (flag < 0)
    throw SimulationError(std::string(what) + " failed (flag " + std::to_string(flag) + ")" +
                          (p.error.empty() ? "" : ": " + p.error));
}

// The last step's interpolating polynomial, craft by craft: its Taylor
// coefficients at the step's end (CVODES's derivatives up to the order of the
// step, so the expansion is the interpolant exactly), fetched once per step
// and only when a refinement needs them: O(N q) a step, not O(N) a point.
class StepPolynomial {
 public:
  StepPolynomial(void* cvode, N_Vector scratch, std::size_t dim, Problem& prob)
      : cvode_(cvode), scratch_(scratch), dim_(dim), prob_(prob) {}

  void begin_step(double t) {
    t_ = t;
    ready_ = false;
  }

  // Position and velocity of craft i at s.
  void craft(std::size_t i, double s, double* x, double* v) {
    if (!ready_) fetch();
    const double dt = s - t_;
    for (int a = 0; a < 3; ++a) {
      const std::size_t c = 3 * i + static_cast<std::size_t>(a);
      double xa = coef_[static_cast<std::size_t>(q_) * dim_ + c] / factorial_[q_];
      double va = q_ >= 1 ? coef_[static_cast<std::size_t>(q_) * dim_ + c] / factorial_[q_ - 1] : 0.0;
      for (int k = q_ - 1; k >= 0; --k) {
        xa = xa * dt + coef_[static_cast<std::size_t>(k) * dim_ + c] / factorial_[k];
        if (k >= 1) va = va * dt + coef_[static_cast<std::size_t>(k) * dim_ + c] / factorial_[k - 1];
      }
      x[a] = xa;
      v[a] = va;
    }
  }

 private:
  void fetch() {
    check(CVodeGetLastOrder(cvode_, &q_), "CVodeGetLastOrder", prob_);
    coef_.resize(static_cast<std::size_t>(q_ + 1) * dim_);
    factorial_.assign(static_cast<std::size_t>(q_ + 1), 1.0);
    for (int k = 0; k <= q_; ++k) {
      check(CVodeGetDky(cvode_, t_, k, scratch_), "CVodeGetDky", prob_);
      const double* d = N_VGetArrayPointer(scratch_);
      std::copy(d, d + dim_, coef_.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(k) * dim_));
      if (k > 0) factorial_[static_cast<std::size_t>(k)] = factorial_[static_cast<std::size_t>(k - 1)] * k;
    }
    ready_ = true;
  }

  void* cvode_;
  N_Vector scratch_;
  std::size_t dim_;
  Problem& prob_;
  double t_ = 0.0;
  int q_ = 0;
  bool ready_ = false;
  std::vector<double> coef_, factorial_;
};

// Tracks the closest approaches step by step. A minimum of |w(t)| inside a
// step shows as a sign change of w.w' from - to +; it is then located by
// regula falsi on CVODES's interpolating polynomial of that step. Only pairs
// that can beat the best so far are looked at: within a step of length h the
// distance of a pair falls at most h times its relative speed, itself bounded
// by twice the larger speed at the step's two ends (with a factor 2 of safety),
// so a neighbour list (rebuilt only when the craft have moved) gives the
// candidates in O(N) a step.
class ApproachTracker {
 public:
  ApproachTracker(const Scenario& s, std::size_t n)
      : n_(n), obstacles_(s.field.obstacles), rho_(s.craft_radius), x_prev_(3 * n), v_prev_(3 * n),
        obstacle_rate_(n * obstacles_.size()) {}

  Approach separation, clearance;

  // Positions x and velocities v at time t, the end of the step that began at
  // t_begin (the first call: t = t_begin = 0); poly is the step's interpolant.
  void observe(double t_begin, double t, const double* x, const double* v, StepPolynomial* poly) {
    const bool first = t == t_begin;
    const double speed = max_speed(v);
    if (first) {
      initial_separation(x);
    } else if (n_ > 1) {
      const double h = t - t_begin;
      const double radius = separation.value + 4.0 * h * std::max(speed, speed_prev_);
      // A neighbour list with a skin as wide again: rebuilt only every so often.
      near_.update(x, n_, radius, radius);
      for (std::size_t k = 0; k < near_.size(); ++k) {
        const std::uint32_t i = near_.first()[k], j = near_.second()[k];
        const double d2 = pair_distance_squared(x, i, j);
        if (!(d2 < radius * radius)) continue;
        const double d = std::sqrt(d2);
        record(separation, d, t, i, j);
        const double rate = pair_rate(x, v, i, j);
        const double rate_begin = pair_rate(x_prev_.data(), v_prev_.data(), i, j);
        if (rate_begin < 0.0 && rate >= 0.0 &&
            may_beat(separation, d, pair_speed(v, i, j), pair_speed(v_prev_.data(), i, j), h))
          refine(t_begin, t, [&](double s) {
            double xs[6], vs[6];  // craft i, then craft j
            poly->craft(i, s, xs, vs);
            poly->craft(j, s, xs + 3, vs + 3);
            record(separation, pair_distance(xs, 0, 1), s, i, j);
            return pair_rate(xs, vs, 0, 1);
          });
      }
    }
    std::copy(x, x + 3 * n_, x_prev_.begin());
    std::copy(v, v + 3 * n_, v_prev_.begin());
    // Obstacles: |v_i - w_m| <= |v_i| + |w_m| bounds a craft's speed relative to one.
    for (std::size_t m = 0; m < obstacles_.size(); ++m) {
      const Obstacle& o = obstacles_[m];
      const Vec3 p = o.position_at(t);
      const double w_speed = o.velocity.norm();
      for (std::size_t i = 0; i < n_; ++i) {
        const double rate = obstacle_rate(x, v, i, m, p, t, i);
        double& previous = obstacle_rate_[m * n_ + i];
        if (!first && previous < 0.0 && rate >= 0.0 &&
            may_beat(clearance, obstacle_clearance(x, i, m, t), speed + w_speed, speed_prev_ + w_speed,
                     t - t_begin))
          refine(t_begin, t, [&](double s) {
            double xi[3], vi[3];
            poly->craft(i, s, xi, vi);
            return obstacle_rate(xi, vi, 0, m, o.position_at(s), s, i);
          });
        previous = rate;
      }
    }
    speed_prev_ = speed;
  }

 private:
  // The closest pair at launch: pairs within a radius that grows until one is found.
  void initial_separation(const double* x) {
    if (n_ < 2) return;
    double lo = INFINITY, hi = -INFINITY;
    for (std::size_t k = 0; k < 3 * n_; ++k) lo = std::min(lo, x[k]), hi = std::max(hi, x[k]);
    double radius = std::max(1e-300, (hi - lo) / std::cbrt(static_cast<double>(n_)));
    for (bool found = false; !found; radius *= 2.0)
      cells_.for_pairs_within(x, n_, radius, [&](std::uint32_t i, std::uint32_t j, double d) {
        found = true;
        record(separation, d, 0.0, i, j);
      });
  }

  double max_speed(const double* v) const {
    double s2 = 0.0;
    for (std::size_t i = 0; i < n_; ++i)
      s2 = std::max(s2, v[3 * i] * v[3 * i] + v[3 * i + 1] * v[3 * i + 1] + v[3 * i + 2] * v[3 * i + 2]);
    return std::sqrt(s2);
  }

  // Whether a minimum inside a step of length h can beat the best so far:
  // within the step the distance falls at most h times the relative speed,
  // bounded here by twice the larger of the speeds at the step's two ends.
  static bool may_beat(const Approach& best, double value_end, double speed_end, double speed_begin,
                       double h) {
    return value_end - 2.0 * h * std::max(speed_end, speed_begin) < best.value;
  }

  static double pair_distance_squared(const double* x, std::size_t i, std::size_t j) {
    const double w[3] = {x[3 * i] - x[3 * j], x[3 * i + 1] - x[3 * j + 1], x[3 * i + 2] - x[3 * j + 2]};
    return w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
  }
  static double pair_distance(const double* x, std::size_t i, std::size_t j) {
    return std::sqrt(pair_distance_squared(x, i, j));
  }
  double pair_speed(const double* v, std::size_t i, std::size_t j) const { return pair_distance(v, i, j); }
  double obstacle_clearance(const double* x, std::size_t i, std::size_t m, double t) const {
    const Obstacle& o = obstacles_[m];
    return (Vec3(x[3 * i], x[3 * i + 1], x[3 * i + 2]) - o.position_at(t)).norm() - o.radius - rho_;
  }

  // d/dt |x_ij|^2 / 2 = x_ij . v_ij.
  static double pair_rate(const double* x, const double* v, std::size_t i, std::size_t j) {
    double r = 0.0;
    for (int a = 0; a < 3; ++a) r += (x[3 * i + a] - x[3 * j + a]) * (v[3 * i + a] - v[3 * j + a]);
    return r;
  }

  // Records the clearance of craft i of x and v (recorded as craft `who`) from
  // obstacle m, at p at time t, and returns x_im . (v_i - w_m).
  double obstacle_rate(const double* x, const double* v, std::size_t i, std::size_t m, const Vec3& p, double t,
                       std::size_t who) {
    const Obstacle& o = obstacles_[m];
    double w[3], dw[3];
    for (int a = 0; a < 3; ++a) {
      w[a] = x[3 * i + a] - p[a];
      dw[a] = v[3 * i + a] - o.velocity[a];
    }
    // The square root only where the clearance can beat the best so far.
    const double reach = clearance.value + o.radius + rho_;
    const double d2 = w[0] * w[0] + w[1] * w[1] + w[2] * w[2];
    if (reach > 0.0 && d2 < reach * reach) record(clearance, std::sqrt(d2) - o.radius - rho_, t, who, m);
    return w[0] * dw[0] + w[1] * dw[1] + w[2] * dw[2];
  }

  static void record(Approach& best, double value, double t, std::size_t i, std::size_t j) {
    if (value < best.value) best = {value, t, static_cast<int>(i), static_cast<int>(j)};
  }

  // The rate's sign change in [lo, hi] (rate(lo) < 0 <= rate(hi)) by the
  // Illinois variant of regula falsi; rate_at records each point it visits.
  template <class RateAt>
  static void refine(double lo, double hi, RateAt&& rate_at) {
    double f_lo = rate_at(lo), f_hi = rate_at(hi);
    int side = 0;
    for (int it = 0; it < 100 && f_lo < 0.0 && f_hi > 0.0 &&
                     hi - lo > 1e-13 * std::max(1.0, std::fabs(hi));
         ++it) {
      double mid = (lo * f_hi - hi * f_lo) / (f_hi - f_lo);
      if (!(mid > lo && mid < hi)) mid = 0.5 * (lo + hi);
      const double f = rate_at(mid);
      if (f < 0.0) {
        lo = mid, f_lo = f;
        if (side == -1) f_hi *= 0.5;
        side = -1;
      } else {
        hi = mid, f_hi = f;
        if (side == 1) f_lo *= 0.5;
        side = 1;
      }
    }
  }

  std::size_t n_;
  const std::vector<Obstacle>& obstacles_;
  double rho_;
  CellList cells_;      // the launch's closest pair
  NeighborList near_;   // candidate pairs step by step
  std::vector<double> x_prev_, v_prev_;  // the state at the end of the previous step
  double speed_prev_ = 0.0;
  std::vector<double> obstacle_rate_;
};

}  // namespace

const char* to_string(Method m) {
  switch (m) {
    case Method::BDF: return "bdf";
    case Method::Adams: return "adams";
    default: return "auto";
  }
}
const char* to_string(LinearSolver s) {
  switch (s) {
    case LinearSolver::Dense: return "dense";
    case LinearSolver::SPGMR: return "spgmr";
    default: return "auto";
  }
}
const char* to_string(PairSearch s) {
  switch (s) {
    case PairSearch::AllPairs: return "all-pairs";
    case PairSearch::Cells: return "cells";
    default: return "auto";
  }
}
PairSearch parse_pair_search(const std::string& s) {
  if (s == "auto") return PairSearch::Auto;
  if (s == "all-pairs") return PairSearch::AllPairs;
  if (s == "cells") return PairSearch::Cells;
  throw std::invalid_argument("pair_search = \"" + s + "\": expected \"auto\", \"all-pairs\" or \"cells\"");
}

double pair_cutoff(const Potential& p, std::size_t n, double velocity_bound) {
  return n < 2 ? 0.0 : repulsion_cutoff(p, velocity_bound / static_cast<double>(n - 1));
}

Method parse_method(const std::string& s) {
  if (s == "auto") return Method::Auto;
  if (s == "bdf") return Method::BDF;
  if (s == "adams") return Method::Adams;
  throw std::invalid_argument("method = \"" + s + "\": expected \"auto\", \"bdf\" or \"adams\"");
}
LinearSolver parse_linear_solver(const std::string& s) {
  if (s == "auto") return LinearSolver::Auto;
  if (s == "dense") return LinearSolver::Dense;
  if (s == "spgmr") return LinearSolver::SPGMR;
  throw std::invalid_argument("linear_solver = \"" + s +
                              "\": expected \"auto\", \"dense\" or \"spgmr\"");
}

std::vector<double> SimulationResult::velocities() const {
  FieldKernel kernel(field, craft, pair_cutoff);
  const std::size_t dim = 3 * craft;
  std::vector<double> v(positions.size());
  for (std::size_t k = 0; k < t.size(); ++k) kernel.velocity(t[k], &positions[k * dim], &v[k * dim]);
  return v;
}

double formation_distance(const Potential& p, const Vec3& y) {
  const Vec3 k(p.a, p.b, p.c);
  const double kn = k.norm();
  if (kn == 0.0) return std::fabs(y.norm() - p.r);
  const Vec3 kh = k / kn;
  const double axial = kh.dot(y);
  const double radial = (y - axial * kh).norm() - p.r;
  return std::sqrt(axial * axial + radial * radial);
}

double constraint_violation(const Constraints& c, double min_separation, double min_clearance,
                            double formation_error) {
  return std::max(0.0, c.min_separation - min_separation) +
         std::max(0.0, c.min_clearance - min_clearance) +
         std::max(0.0, formation_error - c.formation_tolerance);
}

SimulationResult simulate(const Scenario& scenario, const SolverOptions& options) {
  const auto t_start = Clock::now();
  const std::size_t n = scenario.count();
  const std::size_t dim = 3 * n;
  const double t_final = scenario.simulation.t_final;
  const double rtol = options.rtol.value_or(scenario.simulation.rtol);
  const double atol = options.atol.value_or(scenario.simulation.atol);
  if (!(rtol > 0.0) || !(rtol < 1.0) || !std::isfinite(rtol))
    throw std::invalid_argument("rtol = " + std::to_string(rtol) + ": must be in (0, 1)");
  if (!(atol > 0.0) || !std::isfinite(atol))
    throw std::invalid_argument("atol = " + std::to_string(atol) + ": must be positive");
  if (options.outputs) validate_output_times(*options.outputs, t_final, "outputs");
  const std::vector<double> times = options.outputs ? *options.outputs : scenario.output_times();
  // Positions at the outputs are T x N x 3 doubles: refuse what cannot be held.
  if (static_cast<double>(times.size()) * static_cast<double>(dim) > 1e9)
    throw std::invalid_argument("outputs = " + std::to_string(times.size()) + " samples x " +
                                std::to_string(n) + " craft: too many (at most 1e9 / (3 N) samples)");
  if (options.max_steps < 1)
    throw std::invalid_argument("max_steps = " + std::to_string(options.max_steps) + ": must be at least 1");

  Method method = options.method == Method::Auto ? Method::Adams : options.method;
  LinearSolver linsol = LinearSolver::Dense;
  if (method == Method::BDF)
    linsol = options.linear_solver != LinearSolver::Auto ? options.linear_solver
             : n <= 100 ? LinearSolver::Dense : LinearSolver::SPGMR;

  SimulationResult res;
  res.craft = n;
  res.mass = scenario.mass;
  res.fuel_metric = scenario.simulation.fuel_metric;
  res.field = scenario.field;
  SolverStats& st = res.stats;
  st.method = to_string(method);
  st.linear_solver = method == Method::BDF ? to_string(linsol) : "none (fixed-point)";
  const bool cells = options.pair_search == PairSearch::Cells ||
                     (options.pair_search == PairSearch::Auto && n >= kCellListCraft);
  const double velocity_bound = options.pair_tolerance.value_or(1e-3 * atol);
  if (!(velocity_bound > 0.0) || !std::isfinite(velocity_bound))
    throw std::invalid_argument("pair_tolerance = " + show_number(velocity_bound) + ": must be positive");
  const double cutoff = cells ? pair_cutoff(scenario.field.potential, n, velocity_bound) : INFINITY;
  st.pair_search = cells ? "cells" : "all-pairs";
  st.pair_cutoff = cutoff;
  res.pair_cutoff = cutoff;
  Problem prob{FieldKernel(scenario.field, n, cutoff), FieldKernel(scenario.field, n, cutoff), n, scenario.mass,
               std::vector<double>(dim), std::vector<double>(dim), &st, {}};

  Sundials sun;
  if (SUNContext_Create(nullptr, &sun.ctx) != 0) throw SimulationError("SUNContext_Create failed");
  const auto len = static_cast<sunindextype>(dim);
  // Serial vectors with our compiled arithmetic (sundials_kernels.hpp), fused operations included.
  sun.y = new_serial_vector(len, sun.ctx);
  sun.dky = new_serial_vector(len, sun.ctx);
  sun.dky1 = new_serial_vector(len, sun.ctx);
  sun.q = new_serial_vector(static_cast<sunindextype>(2 * n), sun.ctx);
  if (!sun.y || !sun.dky || !sun.dky1 || !sun.q) throw SimulationError("N_VNew_Serial failed");
  double* y = N_VGetArrayPointer(sun.y);
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) y[3 * i + a] = scenario.positions[i][a];
  N_VConst(0.0, sun.q);

  sun.cvode = CVodeCreate(method == Method::BDF ? CV_BDF : CV_ADAMS, sun.ctx);
  if (!sun.cvode) throw SimulationError("CVodeCreate failed");
  CVodeSetErrHandlerFn(sun.cvode, error_fn, &prob);
  check(CVodeInit(sun.cvode, rhs_fn, 0.0, sun.y), "CVodeInit", prob);
  check(CVodeSetUserData(sun.cvode, &prob), "CVodeSetUserData", prob);
  check(CVodeSStolerances(sun.cvode, rtol, atol), "CVodeSStolerances", prob);
  check(CVodeSetStopTime(sun.cvode, t_final), "CVodeSetStopTime", prob);
  check(CVodeQuadInit(sun.cvode, quad_fn, sun.q), "CVodeQuadInit", prob);
  check(CVodeQuadSStolerances(sun.cvode, rtol, atol), "CVodeQuadSStolerances", prob);
  check(CVodeSetQuadErrCon(sun.cvode, SUNTRUE), "CVodeSetQuadErrCon", prob);
  if (method == Method::BDF) {
    if (linsol == LinearSolver::Dense) {
      sun.A = new_dense_matrix(len, len, sun.ctx);
      sun.LS = new_dense_lu_solver(sun.A, sun.ctx);
      if (!sun.LS) throw SimulationError("dense linear solver: allocation failed");
      check(CVodeSetLinearSolver(sun.cvode, sun.LS, sun.A), "CVodeSetLinearSolver", prob);
      check(CVodeSetJacFn(sun.cvode, dense_jac_fn), "CVodeSetJacFn", prob);
    } else {
      sun.LS = SUNLinSol_SPGMR(sun.y, SUN_PREC_NONE, 0, sun.ctx);
      check(CVodeSetLinearSolver(sun.cvode, sun.LS, nullptr), "CVodeSetLinearSolver", prob);
      check(CVodeSetJacTimes(sun.cvode, jtimes_setup_fn, jtimes_fn), "CVodeSetJacTimes", prob);
    }
  } else {
    sun.NLS = SUNNonlinSol_FixedPoint(sun.y, 0, sun.ctx);
    check(CVodeSetNonlinearSolver(sun.cvode, sun.NLS), "CVodeSetNonlinearSolver", prob);
    // The local error estimate is the corrector's correction, so iteration
    // error left by the default test (0.1 of the tolerance, made for Newton)
    // is taken for truncation error: on the paper scenario at rtol 1e-6 that
    // forced 596 steps instead of 391, for no better fuel (BENCHMARKS.md).
    check(CVodeSetNonlinConvCoef(sun.cvode, kFixedPointConvergence), "CVodeSetNonlinConvCoef", prob);
  }

  // Launch impulse, charged at t = 0 when launching from rest.
  std::vector<double> v0(dim);
  prob.rhs.velocity(0.0, y, v0.data());
  std::vector<double> launch_work(n, 0.0), launch_dv(n, 0.0);
  if (scenario.simulation.launch_from_rest) {
    for (std::size_t i = 0; i < n; ++i) {
      const double s2 = v0[3 * i] * v0[3 * i] + v0[3 * i + 1] * v0[3 * i + 1] + v0[3 * i + 2] * v0[3 * i + 2];
      launch_work[i] = 0.5 * scenario.mass * s2;
      launch_dv[i] = std::sqrt(s2);
    }
  }

  const std::size_t T = times.size();
  res.t = times;
  res.positions.assign(T * dim, 0.0);
  res.work.assign(T * n, 0.0);
  res.delta_v.assign(T * n, 0.0);
  std::vector<double> qs(2 * n);
  auto record_sample = [&](std::size_t k, const double* xk, const double* qk) {
    std::copy(xk, xk + dim, res.positions.begin() + static_cast<std::ptrdiff_t>(k * dim));
    for (std::size_t i = 0; i < n; ++i) {
      res.work[k * n + i] = qk[i] + launch_work[i];
      res.delta_v[k * n + i] = qk[n + i] + launch_dv[i];
    }
  };

  std::size_t next = 0;
  std::fill(qs.begin(), qs.end(), 0.0);
  while (next < T && times[next] <= 0.0) record_sample(next++, y, qs.data());

  ApproachTracker tracker(scenario, n);
  tracker.observe(0.0, 0.0, y, v0.data(), nullptr);
  double* yk = N_VGetArrayPointer(sun.dky);
  double* vk = N_VGetArrayPointer(sun.dky1);
  StepPolynomial poly(sun.cvode, sun.dky, dim, prob);

  double t = 0.0;
  while (t < t_final) {
    const int flag = CVode(sun.cvode, t_final, sun.y, &t, CV_ONE_STEP);
    if (flag < 0)
      throw SimulationError("integration failed at t = " + std::to_string(t) + " (CVODES flag " +
                            std::to_string(flag) + ")" + (prob.error.empty() ? "" : ": " + prob.error));
    if (++st.steps > options.max_steps)
      throw SimulationError("too much work: more than " + std::to_string(options.max_steps) +
                            " steps before t = " + std::to_string(t));
    const auto t_obs = Clock::now();
    double h = 0.0;
    CVodeGetLastStep(sun.cvode, &h);
    while (next < T && times[next] <= t) {
      check(CVodeGetDky(sun.cvode, times[next], 0, sun.dky), "CVodeGetDky", prob);
      check(CVodeGetQuadDky(sun.cvode, times[next], 0, sun.q), "CVodeGetQuadDky", prob);
      record_sample(next, yk, N_VGetArrayPointer(sun.q));
      ++next;
    }
    check(CVodeGetDky(sun.cvode, t, 1, sun.dky1), "CVodeGetDky", prob);
    poly.begin_step(t);  // it uses sun.dky as scratch, so vk stays valid
    tracker.observe(t - h, t, y, vk, &poly);
    st.observe_seconds += seconds_since(t_obs);
  }

  double tq = 0.0;
  check(CVodeGetQuad(sun.cvode, &tq, sun.q), "CVodeGetQuad", prob);
  const double* q = N_VGetArrayPointer(sun.q);
  res.final_positions.assign(y, y + dim);
  res.final_velocities.resize(dim);
  prob.rhs.velocity(t_final, y, res.final_velocities.data());
  res.final_work.resize(n);
  res.final_delta_v.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    res.final_work[i] = q[i] + launch_work[i];
    res.final_delta_v[i] = q[n + i] + launch_dv[i];
    res.total_work += res.final_work[i];
    res.total_delta_v += res.final_delta_v[i];
  }
  res.total_fuel = res.fuel(res.total_work, res.total_delta_v);
  if (!all_finite(res.final_positions.data(), dim) || !std::isfinite(res.total_fuel))
    throw SimulationError("non-finite state or fuel at t_final");

  res.min_separation = tracker.separation;
  res.min_clearance = tracker.clearance;
  const Vec3 c = scenario.field.center_at(t_final);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 yi = Vec3(y[3 * i], y[3 * i + 1], y[3 * i + 2]) - c;
    res.formation_error = std::max(res.formation_error, formation_distance(scenario.field.potential, yi));
  }
  res.violation = constraint_violation(scenario.constraints, res.min_separation.value,
                                       res.min_clearance.value, res.formation_error);
  res.feasible = res.violation == 0.0;

  st.pairs = static_cast<long>(prob.rhs.pairs());
  long v = 0;
  CVodeGetNumRhsEvals(sun.cvode, &v); st.rhs_evals = v;
  CVodeGetQuadNumRhsEvals(sun.cvode, &v); st.quad_evals = v;
  CVodeGetNumErrTestFails(sun.cvode, &v); st.error_test_failures = v;
  CVodeGetNumNonlinSolvIters(sun.cvode, &v); st.nonlinear_iterations = v;
  CVodeGetNumNonlinSolvConvFails(sun.cvode, &v); st.convergence_failures = v;
  if (method == Method::BDF) {
    CVodeGetNumJacEvals(sun.cvode, &v); st.jac_evals = v;
    CVodeGetNumJtimesEvals(sun.cvode, &v); st.jtimes_evals = v;
    CVodeGetNumLinIters(sun.cvode, &v); st.linear_iterations = v;
  }
  st.total_seconds = seconds_since(t_start);
  return res;
}

}  // namespace swarmc
