// What the engine reports outside the process: a simulation's JSON summary and
// CSV series, an optimisation's JSON result. The CLI prints them; Python
// exposes the same summary.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/simulate.hpp"

namespace swarmc {

// The one list of a simulation's summary fields: `swarmc_cli simulate
// --summary-json` prints it and Python's SimulationResult takes its attributes
// from it. Non-finite values stay in the object (inf: nothing to measure) and
// JSON prints them as null.
nlohmann::ordered_json summary_json(const SimulationResult& r);

// One row per sample and craft: t, craft, x, y, z, vx, vy, vz, fuel, delta_v.
// Written whole or not at all (output_file.hpp); throws std::runtime_error
// when it cannot write.
void write_csv(const SimulationResult& r, const std::string& path);

// A parameter vector as name -> value, in the space's order.
nlohmann::ordered_json named_json(const SearchSpace& space, const std::vector<double>& x);
// One generation's history record (the keys of OptimizeResult.history).
nlohmann::ordered_json generation_json(const GenerationRecord& g, const SearchSpace& space);
// method, x (name -> value), fun, feasible, violation, nfev, ngen, nfail,
// failure (the first failed simulation's message, or null), converged,
// message, and the history (a record a generation).
nlohmann::ordered_json optimize_json(const Optimizer& optimizer, const std::string& first_failure);

// Pretty-printed JSON, written like the CSV.
void write_json(const nlohmann::ordered_json& j, const std::string& path);

}  // namespace swarmc
