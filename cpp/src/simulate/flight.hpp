// The craft of a run that fly together from a start (the launch, or the
// instant of a loss under collisions model "lose"), with CVODES and the
// observers over them alone. Internal to the driver.
#pragma once

#include <optional>
#include <utility>
#include <vector>

#include "swarmc/simulate/approach_tracker.hpp"
#include "contact_watch.hpp"
#include "swarmc/simulate/cvodes_system.hpp"
#include "swarmc/simulate/step_polynomial.hpp"

namespace swarmc {

// Lost craft are left out of the next flight, so they are neither integrated nor felt.
struct Flight {
  Flight(const Scenario& scenario, const RunSettings& settings, SimulationResult& res, std::vector<std::size_t> ids,
         const StartState& start)
      : craft(std::move(ids)),
        n(craft.size()),
        system(scenario.field, n, res.pair_cutoff, scenario.mass, res.stats, res.obstacle_cutoffs),
        tracker(scenario, n, settings.obstacle_search == ObstacleSearch::Cells),
        x_end(3 * n),
        stop_time(scenario.simulation.t_final) {
    set_up_cvodes(sun, system, settings, scenario.simulation.t_final, start);
    // The contacts as CVODES's roots, set after the rest of CVODES: root finding is independent of the solvers.
    if (scenario.collision_model == CollisionModel::Lose) {
      watch.emplace(scenario.field, scenario.craft_radius, n, settings.obstacle_search == ObstacleSearch::Cells);
      watch_contacts(sun, system, *watch);
    }
    poly.emplace(sun.cvode, sun.dky, 3 * n, system);
  }

  double* state() { return N_VGetArrayPointer(sun.y); }

  std::vector<std::size_t> craft;  // each one's index in the swarm
  std::size_t n;
  OdeSystem system;
  Sundials sun;
  ApproachTracker tracker;
  std::optional<ContactWatch> watch;  // collisions model "lose"
  std::optional<StepPolynomial> poly;
  std::vector<double> x_end;  // the state where a step's observation ends inside it
  double stop_time;           // CVODES's stop time (set_up_cvodes: t_final)
};

}  // namespace swarmc
