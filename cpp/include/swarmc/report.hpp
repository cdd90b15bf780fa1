// What a simulation reports outside the process: the JSON summary and the CSV
// series. The CLI prints them; Python exposes the same summary.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

#include "swarmc/simulate.hpp"

namespace swarmc {

// total_fuel, total_work, total_delta_v, fuel_per_craft, delta_v_per_craft,
// final_positions, min_separation, min_clearance (null when there is nothing
// to measure), formation_error, feasible, and the solver statistics.
nlohmann::json summary_json(const SimulationResult& r);

// One row per sample and craft: t, craft, x, y, z, vx, vy, vz, fuel, delta_v.
// Written to a temporary file beside `path` and renamed, so that a failure
// leaves no half-written file. Throws std::runtime_error when it cannot write.
void write_csv(const SimulationResult& r, const std::string& path);

}  // namespace swarmc
