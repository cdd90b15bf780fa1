#include "swarmc/analysis/sensitivity.hpp"

#include <cvodes/cvodes.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <memory>

#include "field_sensitivity.hpp"
#include "swarmc/simulate/integration_hooks.hpp"
#include "swarmc/base/stopwatch.hpp"
#include "swarmc/simulate/observables.hpp"
#include "work_gradient.hpp"

namespace swarmc {
namespace {

bool all_finite(const double* x, std::size_t n) {
  return std::all_of(x, x + n, [](double v) { return std::isfinite(v); });
}

// The derivative of |w| along dw: (w . dw) / |w|, and 0 where |w| = 0 (there
// the unit vector is 0, as everywhere in the model).
double norm_derivative(const double* w, const double* dw) {
  const double norm = std::sqrt(dot3(w, w));
  return norm > 0.0 ? dot3(w, dw) / norm : 0.0;
}

bool same_approach(const Approach& a, const Approach& b) {
  return a.value == b.value && a.i == b.i && a.j == b.j && a.time == b.time;
}

// The delta-v quadratures' sensitivities: for the metric or the budget constraint.
bool delta_v_wanted(const Scenario& s) {
  return s.simulation.fuel_metric == FuelMetric::DeltaV || s.constraints.max_craft_delta_v.has_value();
}

// The forward sensitivities s_k = dx/dp_k of one run, riding along its steps:
// ds_k/dt = (df/dx) s_k + df/dp_k; the work's gradient from them at the zeros
// of a . v (work_gradient.hpp), and the delta-v integrands' derivatives as
// quadrature sensitivities when they are wanted (delta_v_wanted()). The launch
// positions depend on no parameter, so s_k(0) = 0.
class SensitivityHooks : public IntegrationHooks {
 public:
  SensitivityHooks(const Scenario& scenario, std::vector<std::size_t> wrt)
      : scenario_(scenario), n_(scenario.count()), ns_(wrt.size()), field_(scenario.field, n_, std::move(wrt)),
        da_(3 * n_), dv_(ns_ * 3 * n_), s_rows_(ns_), out_rows_(ns_), dv_rows_(ns_),
        launch_work_(ns_, 0.0), launch_delta_v_(ns_ * n_, 0.0), separation_(ns_, 0.0), clearance_(ns_, 0.0),
        delta_v_(delta_v_wanted(scenario)) {
    for (std::size_t k = 0; k < ns_; ++k) dv_rows_[k] = &dv_[k * 3 * n_];
  }

  void set_up(Sundials& sun, OdeSystem& system, const RunSettings&, const double* v0) override {
    system.hooks_data = this;
    system_ = &system;
    point_ = &system.rhs_point;
    system.rhs_through_point = true;
    charge_launch(v0);
    if (ns_ == 0) return;
    const int ns = static_cast<int>(ns_);
    sens_ = N_VCloneVectorArray(ns, sun.y);
    sens_out_ = N_VCloneVectorArray(ns, sun.y);
    quad_sens_ = N_VCloneVectorArray(ns, sun.q);
    position_ = N_VClone(sun.y);
    if (!sens_ || !sens_out_ || !quad_sens_ || !position_) throw SimulationError("sensitivity vectors: allocation failed");
    for (std::size_t k = 0; k < ns_; ++k) {
      N_VConst(0.0, sens_[k]);
      N_VConst(0.0, quad_sens_[k]);
    }
    // The staggered corrector: the state's Newton iterations as in a plain
    // run, then the (linear) sensitivity equations'.
    check(CVodeSensInit(sun.cvode, ns, CV_STAGGERED, sens_rhs, sens_), "CVodeSensInit", system);
    if (!sun.LS) {  // Adams: fixed-point iterations for the sensitivities too (the default, Newton, needs a linear solver)
      sens_nls_ = SUNNonlinSol_FixedPointSens(ns, sun.y, 0, sun.ctx);
      if (!sens_nls_) throw SimulationError("sensitivity fixed-point solver: allocation failed");
      check(CVodeSetNonlinearSolverSensStg(sun.cvode, sens_nls_), "CVodeSetNonlinearSolverSensStg", system);
    }
    // Each sensitivity's absolute tolerance is the state's over |p_k| (1 where p_k = 0).
    scale_.resize(ns_);
    for (std::size_t k = 0; k < ns_; ++k) scale_[k] = field_.value(k) != 0.0 ? std::fabs(field_.value(k)) : 1.0;
    check(CVodeSetSensParams(sun.cvode, nullptr, scale_.data(), nullptr), "CVodeSetSensParams", system);
    check(CVodeSensEEtolerances(sun.cvode), "CVodeSensEEtolerances", system);
    check(CVodeSetSensErrCon(sun.cvode, SUNTRUE), "CVodeSetSensErrCon", system);
    work_ = std::make_unique<WorkGradient>(*point_, field_, n_, scenario_.mass, sun.y);
    work_->start(position_at_launch().data());
    if (!delta_v_) return;
    // The delta-v integrands' derivatives (a . da) / |a| are continuous, but
    // need the field's second derivatives: only where the metric or a
    // constraint reads them. The work's components stay 0 (the identity gives those).
    check(CVodeQuadSensInit(sun.cvode, quad_sens_rhs, quad_sens_), "CVodeQuadSensInit", system);
    check(CVodeQuadSensEEtolerances(sun.cvode), "CVodeQuadSensEEtolerances", system);
    check(CVodeSetQuadSensErrCon(sun.cvode, SUNTRUE), "CVodeSetQuadSensErrCon", system);
  }

  void after_step(Sundials& sun, const ApproachTracker& tracker, double t_begin, double t) override {
    if (ns_ == 0) return;
    work_->after_step(sun.cvode, *system_, position_, sens_out_, t_begin, t);
    if (std::isfinite(tracker.separation.value) && !same_approach(tracker.separation, seen_separation_)) {
      seen_separation_ = tracker.separation;
      approach_derivative(sun, seen_separation_, t_begin, t, false, separation_);
    }
    if (std::isfinite(tracker.clearance.value) && !same_approach(tracker.clearance, seen_clearance_)) {
      seen_clearance_ = tracker.clearance;
      approach_derivative(sun, seen_clearance_, t_begin, t, true, clearance_);
    }
  }

  void finish(Sundials& sun, const SimulationResult& res) override {
    out_.gradient.assign(ns_, 0.0);
    out_.observable_gradients.assign(observable_table().size(), {});
    std::vector<double>& formation_error = out_.observable_gradients[observable_index("formation_error")];
    std::vector<double>& max_craft_delta_v = out_.observable_gradients[observable_index("max_craft_delta_v")];
    formation_error.assign(ns_, 0.0);
    if (delta_v_) max_craft_delta_v.assign(ns_, 0.0);
    if (std::isfinite(res.min_separation.value))
      out_.observable_gradients[observable_index("min_separation")] = separation_;
    if (std::isfinite(res.min_clearance.value)) out_.observable_gradients[observable_index("min_clearance")] = clearance_;
    if (ns_ == 0) return;
    double t = 0.0;
    check(CVodeGetSens(sun.cvode, &t, sens_out_), "CVodeGetSens", *system_);
    if (delta_v_) check(CVodeGetQuadSens(sun.cvode, &t, quad_sens_), "CVodeGetQuadSens", *system_);
    const std::vector<double> work = work_->finish(t, res.final_positions.data(), sens_out_);
    out_.work_zeros = work_->zeros();
    const std::size_t busiest = static_cast<std::size_t>(
        std::max_element(res.final_delta_v.begin(), res.final_delta_v.end()) - res.final_delta_v.begin());
    const std::size_t worst = worst_formed(res);
    for (std::size_t k = 0; k < ns_; ++k) {
      double delta_v = 0.0;
      if (delta_v_) {
        const double* q = N_VGetArrayPointer(quad_sens_[k]);
        for (std::size_t i = 0; i < n_; ++i) delta_v += q[n_ + i] + launch_delta_v_[k * n_ + i];
        max_craft_delta_v[k] = q[n_ + busiest] + launch_delta_v_[k * n_ + busiest];
      }
      out_.gradient[k] = res.fuel(work[k] + launch_work_[k], delta_v);
      const double* s = N_VGetArrayPointer(sens_out_[k]);
      formation_error[k] = field_.formation_distance_derivative(k, t, &res.final_positions[3 * worst], &s[3 * worst]);
    }
  }

  void release() override {
    work_.reset();  // its vectors, before the context goes
    const int ns = static_cast<int>(ns_);
    if (sens_) N_VDestroyVectorArray(sens_, ns);
    if (sens_out_) N_VDestroyVectorArray(sens_out_, ns);
    if (quad_sens_) N_VDestroyVectorArray(quad_sens_, ns);
    if (position_) N_VDestroy(position_);
    if (sens_nls_) SUNNonlinSolFree(sens_nls_);
    sens_nls_ = nullptr;
    sens_ = sens_out_ = quad_sens_ = nullptr;
    position_ = nullptr;
    if (system_) system_->hooks_data = nullptr;
  }

  SensitivityResult out_;

 private:
  static SensitivityHooks& of(void* data) { return *static_cast<SensitivityHooks*>(static_cast<OdeSystem*>(data)->hooks_data); }

  static int sens_rhs(int, double t, N_Vector y, N_Vector, N_Vector* s, N_Vector* s_dot, void* data, N_Vector, N_Vector) {
    return of(data).sensitivity_rhs(t, N_VGetArrayPointer(y), s, s_dot);
  }
  static int quad_sens_rhs(int, double t, N_Vector y, N_Vector* s, N_Vector, N_Vector* q_dot, void* data, N_Vector,
                           N_Vector) {
    return of(data).fuel_rhs(t, N_VGetArrayPointer(y), s, q_dot);
  }

  // dv/dp_k = (df/dx) s_k + df/dp_k at (x, t) for every k, into out[k] (s: N_Vectors).
  void velocity_derivatives(double t, const double* x, N_Vector* s, double* const* out) {
    for (std::size_t k = 0; k < ns_; ++k) s_rows_[k] = N_VGetArrayPointer(s[k]);
    v_ = field_.velocity_derivatives(*point_, t, x, s_rows_.data(), out);
  }

  int sensitivity_rhs(double t, const double* x, N_Vector* s, N_Vector* s_dot) {
    const auto t0 = Clock::now();
    for (std::size_t k = 0; k < ns_; ++k) out_rows_[k] = N_VGetArrayPointer(s_dot[k]);
    velocity_derivatives(t, x, s, out_rows_.data());
    bool finite = true;
    for (std::size_t k = 0; k < ns_; ++k) finite = finite && all_finite(out_rows_[k], 3 * n_);
    system_->stats->rhs_seconds += seconds_since(t0);
    return finite ? 0 : 1;
  }

  // d/dp_k of dv_i' = |a_i|: (a_i . da_i) / |a_i|; the work's components (the first N) stay 0.
  int fuel_rhs(double t, const double* x, N_Vector* s, N_Vector* q_dot) {
    const auto t0 = Clock::now();
    velocity_derivatives(t, x, s, dv_rows_.data());
    const double* a_all = point_->acceleration();
    bool finite = true;
    for (std::size_t k = 0; k < ns_; ++k) {
      const double* sk = N_VGetArrayPointer(s[k]);
      field_.acceleration_derivative(k, t, x, v_, sk, dv_rows_[k], da_.data());
      double* q = N_VGetArrayPointer(q_dot[k]);
      for (std::size_t i = 0; i < n_; ++i) {
        const double *a = &a_all[3 * i], *da = &da_[3 * i];
        q[i] = 0.0;
        q[n_ + i] = norm_derivative(a, da);
      }
      finite = finite && all_finite(q, 2 * n_);
    }
    system_->stats->quad_seconds += seconds_since(t0);
    return finite ? 0 : 1;
  }

  std::vector<double> position_at_launch() const {
    std::vector<double> x0(3 * n_);
    for (std::size_t i = 0; i < n_; ++i)
      for (int a = 0; a < 3; ++a) x0[3 * i + a] = scenario_.positions[i][a];
    return x0;
  }

  // The launch impulse's derivatives (launch_from_rest): m v . dv and
  // (v . dv) / |v|, with dv = df/dp at the launch (s = 0 there).
  void charge_launch(const double* v0) {
    if (!scenario_.simulation.launch_from_rest) return;
    const std::vector<double> x0 = position_at_launch();
    field_.velocity_derivatives(*point_, 0.0, x0.data(), nullptr, dv_rows_.data());
    for (std::size_t k = 0; k < ns_; ++k) {
      for (std::size_t i = 0; i < n_; ++i) {
        launch_work_[k] += scenario_.mass * dot3(&v0[3 * i], &dv_rows_[k][3 * i]);
        launch_delta_v_[k * n_ + i] = norm_derivative(&v0[3 * i], &dv_rows_[k][3 * i]);
      }
    }
  }

  // The derivatives of an approach's distance at its time (in the step
  // [t_begin, t]) and pair, or craft and obstacle, held fixed.
  void approach_derivative(Sundials& sun, const Approach& approach, double t_begin, double t, bool obstacle,
                           std::vector<double>& out) {
    const double when = std::min(t, std::max(t_begin, approach.time));
    check(CVodeGetDky(sun.cvode, when, 0, position_), "CVodeGetDky", *system_);
    check(CVodeGetSensDky(sun.cvode, when, 0, sens_out_), "CVodeGetSensDky", *system_);
    const double* x = N_VGetArrayPointer(position_);
    const auto i = static_cast<std::size_t>(approach.i), j = static_cast<std::size_t>(approach.j);
    double w[3];
    if (obstacle) {
      const Vec3 p = scenario_.field.obstacles[j].position_at(when);
      for (int a = 0; a < 3; ++a) w[a] = x[3 * i + a] - p[a];
    } else {
      for (int a = 0; a < 3; ++a) w[a] = x[3 * i + a] - x[3 * j + a];
    }
    for (std::size_t k = 0; k < ns_; ++k) {
      const double* s = N_VGetArrayPointer(sens_out_[k]);
      double dw[3];
      for (int a = 0; a < 3; ++a) dw[a] = s[3 * i + a] - (obstacle ? 0.0 : s[3 * j + a]);
      out[k] = norm_derivative(w, dw);
    }
  }

  // The craft whose formation distance is the formation error (the first of equals).
  std::size_t worst_formed(const SimulationResult& res) const {
    const Vec3 c = scenario_.field.center_at(scenario_.simulation.t_final);
    std::size_t worst = 0;
    double error = -1.0;
    for (std::size_t i = 0; i < n_; ++i) {
      const Vec3 y = Vec3(res.final_positions[3 * i], res.final_positions[3 * i + 1], res.final_positions[3 * i + 2]) - c;
      const double d = formation_distance(scenario_.field.potential, y);
      if (d > error) {
        error = d;
        worst = i;
      }
    }
    return worst;
  }

  const Scenario& scenario_;
  std::size_t n_, ns_;
  FieldSensitivity field_;
  KernelPoint* point_ = nullptr;           // the system's rhs kernel at its point, shared with the state's callbacks
  OdeSystem* system_ = nullptr;
  const double* v_ = nullptr;             // the velocity at point_'s point
  std::vector<double> da_;                // scratch, 3N
  std::vector<double> dv_;                // scratch, dv/dp_k for every k (K x 3N)
  std::vector<const double*> s_rows_;     // the sensitivities' arrays in a callback
  std::vector<double*> out_rows_, dv_rows_;  // their derivatives' arrays; dv_'s rows
  std::vector<double> launch_work_;       // per parameter: the launch's work, summed over craft
  std::vector<double> launch_delta_v_;    // per parameter and craft
  std::vector<double> separation_, clearance_;  // at the latest closest approaches
  Approach seen_separation_, seen_clearance_;
  std::vector<double> scale_;
  bool delta_v_;                          // with the delta-v quadratures' sensitivities
  std::unique_ptr<WorkGradient> work_;
  N_Vector *sens_ = nullptr, *sens_out_ = nullptr, *quad_sens_ = nullptr;
  N_Vector position_ = nullptr;
  SUNNonlinearSolver sens_nls_ = nullptr;  // Adams's, for the sensitivities
};

}  // namespace

const std::vector<double>& SensitivityResult::gradient_of(const std::string& observable) const {
  static const std::vector<double> none;
  const std::size_t k = observable_index(observable);
  return k < observable_gradients.size() ? observable_gradients[k] : none;
}

std::vector<std::string> free_parameters(const Scenario& scenario) {
  std::vector<std::string> names;
  for (const Bound& b : scenario.optimizer.bounds) names.push_back(b.name);
  return names;
}

namespace {
// The parameters' indices into differentiable_parameters().
std::vector<std::size_t> parameter_indices(const std::vector<std::string>& wrt) {
  std::vector<std::size_t> indices;
  for (const std::string& name : wrt) {
    indices.push_back(differentiable_parameter_index(name));
    if (std::find(wrt.begin(), wrt.end(), name) != wrt.begin() + static_cast<std::ptrdiff_t>(indices.size() - 1))
      throw ScenarioError("wrt = " + abbreviated(name) + ": listed twice");
  }
  return indices;
}


// Auto: Adams, or BDF where quadrature sensitivities ride along (the delta-v
// metric or a max_craft_delta_v budget), where Adams is refused: CVODES's
// Adams order change (cvAdjustAdams, 6.x) updates the Nordsieck history of the
// state, quadratures and sensitivities but not of the quadrature
// sensitivities, whose new column is then whatever the memory held (runs
// differ from one call to the next) and which an order decrease leaves
// unadjusted. Elsewhere Adams repeats bit for bit, takes fewer steps than BDF
// and solves no linear systems (BENCHMARKS.md#bench-sensitivity).
SolverOptions sensitivity_options(const SolverOptions& options, const Scenario& scenario) {
  if (options.integrator == Integrator::Adams && delta_v_wanted(scenario))
    throw std::invalid_argument(
        "integrator = \"adams\": the delta-v sensitivities (the delta_v metric or a max_craft_delta_v budget) need "
        "\"bdf\" (the default for them)");
  SolverOptions o = options;
  if (o.integrator == Integrator::Auto) o.integrator = delta_v_wanted(scenario) ? Integrator::BDF : Integrator::Adams;
  return o;
}
}  // namespace

void check_sensitivity_parameters(const std::vector<std::string>& wrt) { parameter_indices(wrt); }

SensitivityResult sensitivity(const Scenario& scenario, const std::vector<std::string>& wrt,
                              const SolverOptions& options) {
  const auto t0 = Clock::now();
  SensitivityHooks hooks(scenario, parameter_indices(wrt));
  SimulationResult res = simulate_with_hooks(scenario, sensitivity_options(options, scenario), hooks);
  SensitivityResult out = std::move(hooks.out_);
  out.wrt = wrt;
  out.total_fuel = res.total_fuel;
  out.result = std::move(res);
  out.seconds = seconds_since(t0);
  return out;
}

SensitivityResult sensitivity(const Scenario& scenario, const SolverOptions& options) {
  return sensitivity(scenario, free_parameters(scenario), options);
}

}  // namespace swarmc
