// The human texts swarmc_cli prints, written once: the local command prints
// them and the Python runner of a --scheduler command (python/swarmc/cluster.py)
// prints the same through the bindings, so the two cannot drift. An
// optimisation's texts read its records (report.hpp's generation_json and
// optimize_json), which both sides hold.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/simulate/simulate.hpp"

namespace swarmc {

// A simulation's summary (`swarmc_cli simulate`): craft, fuel, work, delta-v,
// separations, losses, feasibility and the solver's counts, a line each.
std::string simulation_summary(const SimulationResult& r);

// The first line of an optimisation (method, file, free parameters, budget,
// the initial set's fuel), and when `resumed` restored a run, the line saying from where.
std::string optimize_start(const Optimizer& optimizer, const Problem& problem, const std::string& file,
                           double initial_fuel, double initial_violation, const Checkpoint* resumed);

// A generation's line from its history record (generation_json's keys); the
// cut is against the initial set's fuel.
std::string generation_line(const nlohmann::ordered_json& record, double initial_fuel);

// The end of an optimisation from its record (optimize_json's keys): why it
// ended and its counts; with `optimum` (the incumbent's nominal run, given
// when the run was not interrupted and has one) the parameters, the cut, the
// optimum's summary and a robust run's validation line.
std::string optimize_end(const nlohmann::ordered_json& record, const SimulationResult* optimum);

}  // namespace swarmc
