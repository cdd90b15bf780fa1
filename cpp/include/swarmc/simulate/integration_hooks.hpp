// What another computation can add to a simulation's integration, riding
// along its steps (sensitivity.cpp: the forward sensitivities). A plain
// simulation has none and integrates exactly as it would without them.
#pragma once

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "swarmc/simulate/approach_tracker.hpp"
#include "swarmc/simulate/cvodes_system.hpp"
#include "swarmc/simulate/simulation_result.hpp"

namespace swarmc {

class IntegrationHooks {
 public:
  virtual ~IntegrationHooks() = default;
  // CVODES is set up for the run and the launch velocities v0 (N x 3) are known;
  // no step taken yet.
  virtual void set_up(Sundials& sun, OdeSystem& system, const RunSettings& settings, const double* v0) = 0;
  // The step [t_begin, t] is taken and the tracker has observed it.
  virtual void after_step(Sundials& sun, const ApproachTracker& tracker, double t_begin, double t) = 0;
  // The final values and observables are in res.
  virtual void finish(Sundials& sun, const SimulationResult& res) = 0;
  // The integration ends (normally or by an exception), before its SUNDIALS
  // objects are freed: free what was made with them.
  virtual void release() = 0;
};

// simulate() with the hooks called along the way (simulate.cpp: one driver for both).
SimulationResult simulate_with_hooks(const Scenario& scenario, const SolverOptions& options, IntegrationHooks& hooks);

}  // namespace swarmc
