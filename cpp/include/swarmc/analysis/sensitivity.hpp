// Exact derivatives of the fuel and of the constraints' observables by the
// section-5 parameters (docs/model.md#model-sensitivities): CVODES forward sensitivities of
// the state and of the fuel quadratures, with error control on both.
#pragma once

#include <string>
#include <vector>

#include "swarmc/simulate/simulate.hpp"

namespace swarmc {

struct SensitivityResult {
  std::vector<std::string> wrt;  // the parameters, in the order of every list below
  double total_fuel = 0;         // by the scenario's fuel metric (result.total_fuel)
  std::vector<double> gradient;  // d total_fuel / d p
  // The derivatives of the observables (one entry per observable_table()
  // entry, in its order) at their active pair, obstacle or craft and time,
  // held fixed (the envelope theorem); empty where the observable has
  // nothing to measure (one craft: min_separation; no obstacles:
  // min_clearance; max_craft_delta_v unless the run integrates delta-v) or
  // is not differentiable (its table entry says so).
  std::vector<std::vector<double>> observable_gradients;
  // The entry of an observable by name; throws std::invalid_argument for an unknown one.
  const std::vector<double>& gradient_of(const std::string& observable) const;
  // The work gradient's interior piece ends: sign changes of some craft's a_i . v_i located.
  std::size_t work_zeros = 0;
  SimulationResult result;  // the run the derivatives belong to
  double seconds = 0;       // its wall time
};

// The scenario's free parameters: its [optimizer.bounds] names, in their order.
std::vector<std::string> free_parameters(const Scenario& scenario);

// Throws ScenarioError ("wrt = name: why") for an unknown or repeated name.
void check_sensitivity_parameters(const std::vector<std::string>& wrt);

// Throws what check_sensitivity_parameters() and simulate() throw. The run integrates the sensitivities along, so
// its steps (and its fuel, within the tolerances) differ from simulate()'s.
SensitivityResult sensitivity(const Scenario& scenario, const std::vector<std::string>& wrt,
                              const SolverOptions& options = {});
// By the scenario's free parameters.
SensitivityResult sensitivity(const Scenario& scenario, const SolverOptions& options = {});

}  // namespace swarmc
