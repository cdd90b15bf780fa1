#include "swarmc/simulate/simulate.hpp"

#include <cvodes/cvodes.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <optional>

#include "encounter_guard.hpp"
#include "flight.hpp"
#include "swarmc/simulate/integration_hooks.hpp"
#include "swarmc/simulate/parallel_jobs.hpp"
#include "swarmc/simulate/step_polynomial.hpp"
#include "swarmc/base/stopwatch.hpp"
#include "swarmc/scenario/search_cutoffs.hpp"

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
  LaunchImpulse launch{system.velocity_at(0.0, y0), std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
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

// A result with the run's description filled in and room for its samples.
SimulationResult prepared_result(const Scenario& scenario, const RunSettings& settings) {
  const std::size_t n = scenario.count();
  SimulationResult res;
  res.craft = n;
  res.mass = scenario.mass;
  res.fuel_metric = scenario.simulation.fuel_metric;
  res.field = scenario.field;
  res.collision_model = scenario.collision_model;
  const bool bdf = settings.integrator == Integrator::BDF;
  const bool cells = settings.pair_search == PairSearch::Cells;
  res.pair_cutoff = cells ? pair_cutoff(scenario.field.potential, n, settings.pair_tolerance) : INFINITY;
  res.stats.integrator = to_string(settings.integrator);
  res.stats.linear_solver = bdf ? to_string(settings.linear_solver) : "none (fixed-point)";
  res.stats.pair_search = to_string(settings.pair_search);
  res.stats.pair_cutoff = res.pair_cutoff;
  if (settings.obstacle_search == ObstacleSearch::Cells)
    res.obstacle_cutoffs = obstacle_cutoffs(scenario.field.obstacles, settings.obstacle_tolerance);
  res.stats.obstacle_search = to_string(settings.obstacle_search);
  const std::size_t samples = settings.outputs.size();
  res.t = settings.outputs;
  res.positions.assign(samples * 3 * n, 0.0);
  res.work.assign(samples * n, 0.0);
  res.delta_v.assign(samples * n, 0.0);
  return res;
}

// One integration, step by step, flight after flight; the result is taken once, at the end.
class Integration {
 public:
  Integration(const Scenario& scenario, const SolverOptions& options, IntegrationHooks* hooks = nullptr)
      : scenario_(scenario),
        n_(scenario.count()),
        t_final_(scenario.simulation.t_final),
        settings_(resolve(options, scenario)),
        res_(prepared_result(scenario, settings_)),
        guard_(scenario.field, settings_.pair_tolerance, settings_.obstacle_search == ObstacleSearch::Cells),
        interrupted_(with_batch_stop(options.interrupted)),  // a batch's job stops with its batch
        lost_x_(3 * n_),
        lost_work_(n_),
        lost_delta_v_(n_),
        is_lost_(n_, false),
        hooks_(hooks) {
    if (hooks_ && scenario.collision_model == CollisionModel::Lose)
      throw std::invalid_argument("collisions.model = \"lose\": a sensitivity run needs every craft to fly the whole horizon");
    std::vector<double> x0(3 * n_);
    for (std::size_t i = 0; i < n_; ++i)
      for (int a = 0; a < 3; ++a) x0[3 * i + static_cast<std::size_t>(a)] = scenario.positions[i][a];
    const std::vector<double> q0(2 * n_, 0.0);
    std::vector<std::size_t> all(n_);
    for (std::size_t i = 0; i < n_; ++i) all[i] = i;
    flight_ = std::make_unique<Flight>(scenario, settings_, res_, std::move(all), StartState{0.0, x0.data(), q0.data()});
    launch_ = launch_impulse(flight_->system, scenario, flight_->state());
    if (hooks_) hooks_->set_up(flight_->sun, flight_->system, settings_, launch_.velocity.data());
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
    if (hooks_) hooks_->finish(flight_->sun, res_);
    return std::move(res_);
  }

 private:
  // Output sample k: the flying craft's positions x and quadratures q, the lost ones where they were lost.
  void record_sample(std::size_t k, const Flight* f, const double* x, const double* q) {
    double* positions = &res_.positions[k * 3 * n_];
    double* work = &res_.work[k * n_];
    double* delta_v = &res_.delta_v[k * n_];
    for (const Loss& loss : res_.lost) {
      const std::size_t g = loss.craft;
      std::copy(&lost_x_[3 * g], &lost_x_[3 * g] + 3, positions + 3 * g);
      work[g] = lost_work_[g];
      delta_v[g] = lost_delta_v_[g];
    }
    if (!f) return;
    for (std::size_t i = 0; i < f->n; ++i) {
      const std::size_t g = f->craft[i];
      std::copy(x + 3 * i, x + 3 * i + 3, positions + 3 * g);
      work[g] = q[i] + launch_.work[g];
      delta_v[g] = q[f->n + i] + launch_.delta_v[g];
    }
  }

  // The samples at t <= 0, the approaches at launch, and the craft in contact there.
  void launch_samples() {
    Flight& f = *flight_;
    const std::vector<double> no_fuel(2 * n_, 0.0);
    while (next_sample_ < settings_.outputs.size() && settings_.outputs[next_sample_] <= 0.0)
      record_sample(next_sample_++, &f, f.state(), no_fuel.data());
    f.tracker.observe(0.0, 0.0, f.state(), launch_.velocity.data(), nullptr);
    if (!f.watch) return;
    f.watch->start(f.state(), launch_.velocity.data());
    const std::vector<Contact> contacts = f.watch->contacts(0.0, f.state(), false);
    if (!contacts.empty()) lose(contacts, 0.0, f.state());
  }

  // CVODES's steps to t_final: the samples each step passes, interpolated, and
  // the approaches tracked through it; under "lose", up to the first contact,
  // where the survivors fly on.
  void step_to_end() {
    double t = 0.0;
    const double* v_now = launch_.velocity.data();
    if (flight_ && !res_.lost.empty()) t = res_.lost.back().time, v_now = restart_velocity_.data();
    while (flight_ && t < t_final_) {
      Flight& f = *flight_;
      const double* x = N_VGetArrayPointer(f.sun.dky);
      const double* v = N_VGetArrayPointer(f.sun.dky1);
      guard_encounters(f, t, v_now);
      const int flag = take_step(f, t);
      const auto t_observe = Clock::now();
      double h = 0.0;
      CVodeGetLastStep(f.sun.cvode, &h);
      double t_begin = t - h;
      if (flag == CV_ROOT_RETURN) {  // t is the root; the step went on to CVODES's current time
        double t_step = t;
        CVodeGetCurrentTime(f.sun.cvode, &t_step);
        t_begin = t_step - h;
      }
      // Where the step's observation ends: t, or the first contact inside it.
      double t_end = t;
      if (f.watch) {
        check(CVodeGetDky(f.sun.cvode, t, 1, f.sun.dky1), "CVodeGetDky", f.system);
        f.poly->begin_step(t);
        t_end = f.watch->first_dip(t_begin, t, f.state(), v, *f.poly);
      }
      const std::vector<double>& times = settings_.outputs;
      for (; next_sample_ < times.size() && times[next_sample_] <= t_end; ++next_sample_) {
        check(CVodeGetDky(f.sun.cvode, times[next_sample_], 0, f.sun.dky), "CVodeGetDky", f.system);
        check(CVodeGetQuadDky(f.sun.cvode, times[next_sample_], 0, f.sun.q), "CVodeGetQuadDky", f.system);
        record_sample(next_sample_, &f, x, N_VGetArrayPointer(f.sun.q));
      }
      const double* x_end = f.state();
      if (t_end < t) {
        check(CVodeGetDky(f.sun.cvode, t_end, 0, f.sun.dky), "CVodeGetDky", f.system);
        std::copy(x, x + 3 * f.n, f.x_end.begin());
        x_end = f.x_end.data();
      }
      // Under "lose" v and the polynomial were taken at t above (the samples leave dky1 alone).
      if (!f.watch || t_end < t) check(CVodeGetDky(f.sun.cvode, t_end, 1, f.sun.dky1), "CVodeGetDky", f.system);
      if (!f.watch) f.poly->begin_step(t);  // it uses sun.dky as scratch, so v stays valid
      f.tracker.observe(t_begin, t_end, x_end, v, &*f.poly);
      if (hooks_) hooks_->after_step(f.sun, f.tracker, t_begin, t);
      v_now = v;
      res_.stats.observe_seconds += seconds_since(t_observe);
      if (f.watch && (flag == CV_ROOT_RETURN || t_end < t)) {
        lose(f.watch->contacts(t_end, x_end, true), t_end, x_end);
        t = t_end;
        v_now = restart_velocity_.data();
      }
    }
    // Every craft lost: the samples left show where they were lost.
    for (; next_sample_ < settings_.outputs.size(); ++next_sample_) record_sample(next_sample_, nullptr, nullptr, nullptr);
  }

  // The contacts' craft are lost at t (x: the flight's state then); the
  // others fly on from there as a new flight, their fuel carried over.
  void lose(const std::vector<Contact>& contacts, double t, const double* x) {
    Flight& f = *flight_;
    std::vector<double> q(2 * f.n, 0.0);
    if (t > 0.0) {
      check(CVodeGetQuadDky(f.sun.cvode, t, 0, f.sun.q), "CVodeGetQuadDky", f.system);
      std::copy(N_VGetArrayPointer(f.sun.q), N_VGetArrayPointer(f.sun.q) + 2 * f.n, q.begin());
    }
    std::vector<bool> gone(f.n, false);
    for (const Contact& c : contacts) {
      if (gone[c.craft]) continue;  // its closest contact is listed first
      gone[c.craft] = true;
      const std::size_t g = f.craft[c.craft];
      const std::size_t other = c.cause == LossCause::Craft ? f.craft[c.other] : c.other;
      const double* xi = x + 3 * c.craft;
      res_.lost.push_back({g, t, c.cause, other, Vec3(xi[0], xi[1], xi[2])});
      std::copy(xi, xi + 3, &lost_x_[3 * g]);
      lost_work_[g] = q[c.craft] + launch_.work[g];
      lost_delta_v_[g] = q[f.n + c.craft] + launch_.delta_v[g];
      is_lost_[g] = true;
    }
    end_flight(f, t);
    std::vector<std::size_t> ids;
    std::vector<double> x0, q0, dv0;
    for (std::size_t i = 0; i < f.n; ++i) {
      if (gone[i]) continue;
      ids.push_back(f.craft[i]);
      x0.insert(x0.end(), x + 3 * i, x + 3 * i + 3);
      q0.push_back(q[i]);
      dv0.push_back(q[f.n + i]);
    }
    q0.insert(q0.end(), dv0.begin(), dv0.end());
    flight_.reset();
    if (ids.empty()) return;
    flight_ = std::make_unique<Flight>(scenario_, settings_, res_, std::move(ids), StartState{t, x0.data(), q0.data()});
    Flight& next = *flight_;
    restart_velocity_ = next.system.velocity_at(t, next.state());
    next.tracker.observe(t, t, next.state(), restart_velocity_.data(), nullptr);
    next.watch->start(next.state(), restart_velocity_.data());
  }

  // A flight's closest approaches and counters into the run's. A lost pair's
  // approach at its loss counts as the contact itself (separation 2 rho,
  // clearance 0): the root lies within the integrator's tolerance of it, on either side.
  void end_flight(Flight& f, double t_end) {
    Approach s = f.tracker.separation, c = f.tracker.clearance;
    const auto lost_then = [&](int i) { return i >= 0 && is_lost_[static_cast<std::size_t>(i)] && s.time == t_end; };
    if (s.i >= 0) {
      s.i = static_cast<int>(f.craft[static_cast<std::size_t>(s.i)]);
      s.j = static_cast<int>(f.craft[static_cast<std::size_t>(s.j)]);
      if (lost_then(s.i) && lost_then(s.j)) s.value = std::max(s.value, 2.0 * scenario_.craft_radius);
    }
    if (c.i >= 0) {
      c.i = static_cast<int>(f.craft[static_cast<std::size_t>(c.i)]);
      if (is_lost_[static_cast<std::size_t>(c.i)] && c.time == t_end) c.value = std::max(c.value, 0.0);
    }
    if (s.value < separation_.value) separation_ = s;
    if (c.value < clearance_.value) clearance_ = c;
    res_.stats.pairs = static_cast<long>(f.system.rhs.pairs());
    res_.stats.obstacle_terms = static_cast<long>(f.system.rhs.obstacle_terms());
    add_counters(f.sun, settings_.integrator, res_.stats);
  }

  // The next step from t ends no later than the encounter guard allows
  // (through the stop time: CVODES applies it to the very next step, where a
  // maximum step would only bound the one after). Nothing without moving obstacles.
  void guard_encounters(Flight& f, double t, const double* v) {
    if (!guard_.active()) return;
    // A stop time within CVODES's roundoff of t would return at once, without a step.
    const double shortest = 1e-12 * (std::fabs(t) + t_final_);
    const double stop = std::min(t_final_, t + std::max(guard_.step_bound(t, f.state(), v, f.n), shortest));
    if (stop == f.stop_time) return;
    check(CVodeSetStopTime(f.sun.cvode, stop), "CVodeSetStopTime", f.system);
    f.stop_time = stop;
  }

  // Asks the interruption hook, at most every kInterruptCheckSeconds.
  void check_interrupted(double t) {
    if (!interrupted_) return;
    const auto now = Clock::now();
    if (std::chrono::duration<double>(now - last_interrupt_check_).count() < kInterruptCheckSeconds) return;
    last_interrupt_check_ = now;
    if (interrupted_()) throw SimulationInterrupted("simulation interrupted at t = " + show_number(t));
  }

  // One CVODES step from t, within the step budget; CVODES's flag (CV_ROOT_RETURN: t is a contact).
  int take_step(Flight& f, double& t) {
    check_interrupted(t);
    const int flag = CVode(f.sun.cvode, t_final_, f.sun.y, &t, CV_ONE_STEP);
    if (flag < 0)
      throw SimulationError("integration failed at t = " + show_number(t) + " (CVODES flag " +
                            std::to_string(flag) + ")" + (f.system.error.empty() ? "" : ": " + f.system.error));
    if (++res_.stats.steps > settings_.max_steps)
      throw SimulationError("too much work: more than " + std::to_string(settings_.max_steps) +
                            " steps before t = " + show_number(t));
    return flag;
  }

  // The state, velocities and fuel at t_final: the survivors' from the last
  // flight, the lost craft's where they were lost (velocity 0).
  void final_values() {
    res_.final_positions.assign(3 * n_, 0.0);
    res_.final_velocities.assign(3 * n_, 0.0);
    res_.final_work.resize(n_);
    res_.final_delta_v.resize(n_);
    std::vector<double> q, v;
    if (flight_) {
      Flight& f = *flight_;
      double tq = 0.0;
      check(CVodeGetQuad(f.sun.cvode, &tq, f.sun.q), "CVodeGetQuad", f.system);
      q.assign(N_VGetArrayPointer(f.sun.q), N_VGetArrayPointer(f.sun.q) + 2 * f.n);
      v = f.system.velocity_at(t_final_, f.state());
      for (std::size_t i = 0; i < f.n; ++i)
        std::copy(v.begin() + 3 * i, v.begin() + 3 * i + 3, res_.final_velocities.begin() + 3 * f.craft[i]);
    }
    final_state(q);
    for (std::size_t i = 0; i < n_; ++i) {
      res_.total_work += res_.final_work[i];
      res_.total_delta_v += res_.final_delta_v[i];
    }
    res_.total_fuel = res_.fuel(res_.total_work, res_.total_delta_v);
    const auto finite = [](double x) { return std::isfinite(x); };
    if (!std::all_of(res_.final_positions.begin(), res_.final_positions.end(), finite) || !finite(res_.total_fuel))
      throw SimulationError("non-finite state or fuel at t_final");
  }

  // Positions and fuel at t_final (q: the last flight's quadratures).
  void final_state(const std::vector<double>& q) {
    for (std::size_t g = 0; g < n_; ++g) {
      if (!is_lost_[g]) continue;
      std::copy(&lost_x_[3 * g], &lost_x_[3 * g] + 3, res_.final_positions.begin() + 3 * g);
      res_.final_work[g] = lost_work_[g];
      res_.final_delta_v[g] = lost_delta_v_[g];
    }
    if (!flight_) return;
    Flight& f = *flight_;
    const double* y = f.state();
    for (std::size_t i = 0; i < f.n; ++i) {
      const std::size_t g = f.craft[i];
      std::copy(y + 3 * i, y + 3 * i + 3, res_.final_positions.begin() + 3 * g);
      res_.final_work[g] = q[i] + launch_.work[g];
      res_.final_delta_v[g] = q[f.n + i] + launch_.delta_v[g];
    }
  }

  // The observables and the constraints on them; the formation error over the
  // survivors (0 when none is left: the losses already count against max_lost).
  void measure() {
    if (flight_) end_flight(*flight_, INFINITY);
    res_.min_separation = separation_;
    res_.min_clearance = clearance_;
    res_.formation_error = flight_ ? formation_error(scenario_.field, t_final_, flight_->state(), flight_->n) : 0.0;
    res_.max_craft_delta_v = *std::max_element(res_.final_delta_v.begin(), res_.final_delta_v.end());
    res_.craft_lost = res_.lost.size();
    res_.survivors = n_ - res_.lost.size();
    res_.violation = constraint_violation(scenario_.constraints, res_);
    res_.feasible = res_.violation == 0.0;
  }

  const Scenario& scenario_;
  const std::size_t n_;
  const double t_final_;
  const RunSettings settings_;
  SimulationResult res_;  // flights' systems point at its stats
  std::unique_ptr<Flight> flight_;  // none once every craft is lost
  LaunchImpulse launch_;
  EncounterGuard guard_;
  std::function<bool()> interrupted_;
  Clock::time_point last_interrupt_check_ = Clock::now();
  std::size_t next_sample_ = 0;  // the first output sample not yet recorded
  Approach separation_, clearance_;  // over the flights so far
  std::vector<double> lost_x_, lost_work_, lost_delta_v_;  // each lost craft's at its loss
  std::vector<bool> is_lost_;
  std::vector<double> restart_velocity_;  // the survivors' velocities at the last restart
  IntegrationHooks* hooks_;      // nullptr for a plain simulation
};

SimulationResult timed_integration(const Scenario& scenario, const SolverOptions& options, IntegrationHooks* hooks) {
  if (!scenario.obstacle_fields.empty()) return timed_integration(scenario.expanded(), options, hooks);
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
