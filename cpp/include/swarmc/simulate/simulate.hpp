// The CVODES driver: integrates the swarm with the fuel integrals as
// quadratures and measures the observables of docs/model.md#model-observables. What it
// gives (simulation_result.hpp) and throws (simulation_errors.hpp) are
// headers of their own, which the integration's parts use without the driver.
#pragma once

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/solver_options.hpp"
#include "swarmc/simulate/simulation_errors.hpp"
#include "swarmc/simulate/simulation_result.hpp"

namespace swarmc {

SimulationResult simulate(const Scenario& scenario, const SolverOptions& options = {});

}  // namespace swarmc
