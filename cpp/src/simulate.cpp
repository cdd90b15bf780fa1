#include "swarmc/simulate.hpp"

#include <cvodes/cvodes.h>

#include <algorithm>
#include <cmath>

#include "approach_tracker.hpp"
#include "cvodes_system.hpp"
#include "encounter_guard.hpp"
#include "integration_hooks.hpp"
#include "step_polynomial.hpp"
#include "stopwatch.hpp"

namespace swarmc {
namespace {

// The commanded velocities at launch, and the impulse charged for them at
// t = 0 when launching from rest (zero otherwise).
struct LaunchImpulse {
  std::vector<double> velocity;       // N x 3
  std::vector<double> work, delta_v;  // N
};

LaunchImpulse launch_impulse(OdeSystem& system, const Scenario& scenario, const double* y0) {
  const std::size_t n = scenario.count();
  LaunchImpulse launch{std::vector<double>(3 * n), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  system.rhs.velocity(0.0, y0, launch.velocity.data());
  if (scenario.simulation.launch_from_rest) {
    const double* v0 = launch.velocity.data();
    for (std::size_t i = 0; i < n; ++i) {
      const double s2 = v0[3 * i] * v0[3 * i] + v0[3 * i + 1] * v0[3 * i + 1] + v0[3 * i + 2] * v0[3 * i + 2];
      launch.work[i] = 0.5 * scenario.mass * s2;
      launch.delta_v[i] = std::sqrt(s2);
    }
  }
  return launch;
}

// Each craft's fuel so far: the quadratures q (N works, then N delta-vs) plus the launch's.
void add_launch(const double* q, const LaunchImpulse& launch, double* work, double* delta_v) {
  const std::size_t n = launch.work.size();
  for (std::size_t i = 0; i < n; ++i) {
    work[i] = q[i] + launch.work[i];
    delta_v[i] = q[n + i] + launch.delta_v[i];
  }
}

// A result with the run's description filled in and room for its samples.
SimulationResult prepared_result(const Scenario& scenario, const RunSettings& settings) {
  const std::size_t n = scenario.count();
  SimulationResult res;
  res.craft = n;
  res.mass = scenario.mass;
  res.fuel_metric = scenario.simulation.fuel_metric;
  res.field = scenario.field;
  const bool bdf = settings.integrator == Integrator::BDF;
  const bool cells = settings.pair_search == PairSearch::Cells;
  res.pair_cutoff = cells ? pair_cutoff(scenario.field.potential, n, settings.pair_tolerance) : INFINITY;
  res.stats.integrator = to_string(settings.integrator);
  res.stats.linear_solver = bdf ? to_string(settings.linear_solver) : "none (fixed-point)";
  res.stats.pair_search = to_string(settings.pair_search);
  res.stats.pair_cutoff = res.pair_cutoff;
  const std::size_t samples = settings.outputs.size();
  res.t = settings.outputs;
  res.positions.assign(samples * 3 * n, 0.0);
  res.work.assign(samples * n, 0.0);
  res.delta_v.assign(samples * n, 0.0);
  return res;
}

// One integration, step by step; the result is taken once, at the end.
class Integration {
 public:
  Integration(const Scenario& scenario, const SolverOptions& options, IntegrationHooks* hooks = nullptr)
      : scenario_(scenario),
        n_(scenario.count()),
        t_final_(scenario.simulation.t_final),
        settings_(resolve(options, scenario)),
        res_(prepared_result(scenario, settings_)),
        system_(scenario.field, n_, res_.pair_cutoff, scenario.mass, res_.stats),
        tracker_(scenario, n_),
        guard_(scenario.field, settings_.pair_tolerance),
        interrupted_(options.interrupted),
        hooks_(hooks) {
    set_up_cvodes(sun_, system_, settings_, scenario);
    launch_ = launch_impulse(system_, scenario, state());
    if (hooks_) hooks_->set_up(sun_, system_, settings_, launch_.velocity.data());
  }
  Integration(const Integration&) = delete;
  Integration& operator=(const Integration&) = delete;
  ~Integration() {
    if (hooks_) hooks_->release();
  }

  SimulationResult result() {
    launch_samples();
    step_to_end();
    final_values();
    measure();
    solver_stats();
    if (hooks_) hooks_->finish(sun_, res_);
    return std::move(res_);
  }

 private:
  double* state() { return N_VGetArrayPointer(sun_.y); }

  // Output sample k: positions x and quadratures q.
  void record_sample(std::size_t k, const double* x, const double* q) {
    std::copy(x, x + 3 * n_, res_.positions.begin() + static_cast<std::ptrdiff_t>(k * 3 * n_));
    add_launch(q, launch_, &res_.work[k * n_], &res_.delta_v[k * n_]);
  }

  // The samples at t <= 0, and the approaches at launch.
  void launch_samples() {
    const std::vector<double> no_fuel(2 * n_, 0.0);
    while (next_sample_ < settings_.outputs.size() && settings_.outputs[next_sample_] <= 0.0)
      record_sample(next_sample_++, state(), no_fuel.data());
    tracker_.observe(0.0, 0.0, state(), launch_.velocity.data(), nullptr);
  }

  // CVODES's steps to t_final: the samples each step passes, interpolated, and
  // the approaches tracked through it.
  void step_to_end() {
    const double* x = N_VGetArrayPointer(sun_.dky);
    const double* v = N_VGetArrayPointer(sun_.dky1);
    StepPolynomial poly(sun_.cvode, sun_.dky, 3 * n_, system_);
    double t = 0.0;
    const double* v_now = launch_.velocity.data();
    while (t < t_final_) {
      guard_encounters(t, v_now);
      take_step(t);
      const auto t_observe = Clock::now();
      double h = 0.0;
      CVodeGetLastStep(sun_.cvode, &h);
      const std::vector<double>& times = settings_.outputs;
      for (; next_sample_ < times.size() && times[next_sample_] <= t; ++next_sample_) {
        check(CVodeGetDky(sun_.cvode, times[next_sample_], 0, sun_.dky), "CVodeGetDky", system_);
        check(CVodeGetQuadDky(sun_.cvode, times[next_sample_], 0, sun_.q), "CVodeGetQuadDky", system_);
        record_sample(next_sample_, x, N_VGetArrayPointer(sun_.q));
      }
      check(CVodeGetDky(sun_.cvode, t, 1, sun_.dky1), "CVodeGetDky", system_);
      poly.begin_step(t);  // it uses sun_.dky as scratch, so v stays valid
      tracker_.observe(t - h, t, state(), v, &poly);
      if (hooks_) hooks_->after_step(sun_, tracker_, t - h, t);
      v_now = v;
      res_.stats.observe_seconds += seconds_since(t_observe);
    }
  }

  // The next step from t ends no later than the encounter guard allows
  // (through the stop time: CVODES applies it to the very next step, where a
  // maximum step would only bound the one after). Nothing without moving obstacles.
  void guard_encounters(double t, const double* v) {
    if (!guard_.active()) return;
    // A stop time within CVODES's roundoff of t would return at once, without a step.
    const double shortest = 1e-12 * (std::fabs(t) + t_final_);
    const double stop = std::min(t_final_, t + std::max(guard_.step_bound(t, state(), v, n_), shortest));
    if (stop == stop_time_) return;
    check(CVodeSetStopTime(sun_.cvode, stop), "CVodeSetStopTime", system_);
    stop_time_ = stop;
  }

  // Asks the interruption hook, at most every kInterruptCheckSeconds.
  void check_interrupted(double t) {
    if (!interrupted_) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_interrupt_check_).count() < kInterruptCheckSeconds) return;
    last_interrupt_check_ = now;
    if (interrupted_()) throw SimulationInterrupted("simulation interrupted at t = " + show_number(t));
  }

  // One CVODES step from t, within the step budget.
  void take_step(double& t) {
    check_interrupted(t);
    const int flag = CVode(sun_.cvode, t_final_, sun_.y, &t, CV_ONE_STEP);
    if (flag < 0)
      throw SimulationError("integration failed at t = " + show_number(t) + " (CVODES flag " +
                            std::to_string(flag) + ")" + (system_.error.empty() ? "" : ": " + system_.error));
    if (++res_.stats.steps > settings_.max_steps)
      throw SimulationError("too much work: more than " + std::to_string(settings_.max_steps) +
                            " steps before t = " + show_number(t));
  }

  // The state, velocities and fuel at t_final.
  void final_values() {
    double tq = 0.0;
    check(CVodeGetQuad(sun_.cvode, &tq, sun_.q), "CVodeGetQuad", system_);
    const double* y = state();
    res_.final_positions.assign(y, y + 3 * n_);
    res_.final_velocities.resize(3 * n_);
    system_.rhs.velocity(t_final_, y, res_.final_velocities.data());
    res_.final_work.resize(n_);
    res_.final_delta_v.resize(n_);
    add_launch(N_VGetArrayPointer(sun_.q), launch_, res_.final_work.data(), res_.final_delta_v.data());
    for (std::size_t i = 0; i < n_; ++i) {
      res_.total_work += res_.final_work[i];
      res_.total_delta_v += res_.final_delta_v[i];
    }
    res_.total_fuel = res_.fuel(res_.total_work, res_.total_delta_v);
    const auto finite = [](double x) { return std::isfinite(x); };
    if (!std::all_of(res_.final_positions.begin(), res_.final_positions.end(), finite) || !finite(res_.total_fuel))
      throw SimulationError("non-finite state or fuel at t_final");
  }

  // The observables and the constraints on them.
  void measure() {
    res_.min_separation = tracker_.separation;
    res_.min_clearance = tracker_.clearance;
    res_.formation_error = formation_error(scenario_.field, t_final_, state(), n_);
    res_.max_craft_delta_v = *std::max_element(res_.final_delta_v.begin(), res_.final_delta_v.end());
    res_.violation = constraint_violation(scenario_.constraints, res_);
    res_.feasible = res_.violation == 0.0;
  }

  void solver_stats() {
    res_.stats.pairs = static_cast<long>(system_.rhs.pairs());
    read_counters(sun_, settings_.integrator, res_.stats);
  }

  const Scenario& scenario_;
  const std::size_t n_;
  const double t_final_;
  const RunSettings settings_;
  SimulationResult res_;
  OdeSystem system_;  // points at res_.stats
  Sundials sun_;
  LaunchImpulse launch_;
  ApproachTracker tracker_;
  EncounterGuard guard_;
  double stop_time_ = t_final_;  // CVODES's stop time (set_up_cvodes: t_final)
  std::function<bool()> interrupted_;
  Clock::time_point last_interrupt_check_ = Clock::now();
  std::size_t next_sample_ = 0;  // the first output sample not yet recorded
  IntegrationHooks* hooks_;      // nullptr for a plain simulation
};

}  // namespace

std::vector<double> SimulationResult::velocities() const {
  FieldKernel kernel(field, craft, pair_cutoff);
  const std::size_t dim = 3 * craft;
  std::vector<double> v(positions.size());
  for (std::size_t k = 0; k < t.size(); ++k) kernel.velocity(t[k], &positions[k * dim], &v[k * dim]);
  return v;
}

namespace {
SimulationResult timed_integration(const Scenario& scenario, const SolverOptions& options, IntegrationHooks* hooks) {
  const auto t_start = Clock::now();
  SimulationResult res = Integration(scenario, options, hooks).result();
  res.stats.total_seconds = seconds_since(t_start);
  return res;
}
}  // namespace

SimulationResult simulate(const Scenario& scenario, const SolverOptions& options) {
  return timed_integration(scenario, options, nullptr);
}

SimulationResult simulate_with_hooks(const Scenario& scenario, const SolverOptions& options, IntegrationHooks& hooks) {
  return timed_integration(scenario, options, &hooks);
}

}  // namespace swarmc
