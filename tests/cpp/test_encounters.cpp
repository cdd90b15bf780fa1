// Encounters the step sequence must not miss, geometry the trackers must
// survive, attraction between craft, and interrupting a run.
#include <catch2/catch.hpp>
#include <cmath>
#include <string>

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/simulate.hpp"

using namespace swarmc;

namespace {

// The paper scenario with one more obstacle falling along -z at `speed`,
// through the plane z = 0 at time t_cross and (x, y) = (t_cross, y): beside
// the swarm's ring (radius 10 around the leader at x = t).
Scenario paper_with_falling_obstacle(double speed, double t_cross, double y) {
  Scenario s = Scenario::paper();
  Obstacle o;
  o.position = Vec3(t_cross, y, speed * t_cross);
  o.velocity = Vec3(0.0, 0.0, -speed);
  s.field.obstacles.push_back(o);
  return s;
}

SolverOptions with_rtol(double rtol) {
  SolverOptions o;
  o.rtol = rtol;
  return o;
}

}  // namespace

TEST_CASE("a fast obstacle late in the run is not stepped over", "[simulate][encounters]") {
  // Unguarded, the quiet phase's long steps jumped over this encounter even at rtol 1e-12.
  const Scenario s = paper_with_falling_obstacle(1000.0, 50.0, 11.5);
  const SimulationResult r = simulate(s), reference = simulate(s, with_rtol(1e-12));
  const double without = simulate(Scenario::paper()).total_fuel;
  CHECK(reference.total_fuel > 1.2 * without);
  CHECK(r.total_fuel == Approx(reference.total_fuel).epsilon(1e-3));
  // The clearance tracking sees the same encounter: the new obstacle (index 3) hits a craft.
  CHECK(r.min_clearance.j == 3);
  CHECK(reference.min_clearance.j == 3);
  CHECK(r.min_clearance.value == Approx(reference.min_clearance.value).epsilon(0).margin(1e-3));
  CHECK(r.min_clearance.time == Approx(50.0).epsilon(0).margin(0.1));
}

TEST_CASE("through the obstacle index the guard still sees the fast obstacle", "[simulate][encounters]") {
  // The guard takes the craft near each moving obstacle from an ObstacleIndex
  // in this mode; missing the encounter would lose the extra fuel.
  const Scenario s = paper_with_falling_obstacle(1000.0, 50.0, 11.5);
  SolverOptions cells;
  cells.obstacle_search = ObstacleSearch::Cells;
  const SimulationResult r = simulate(s, cells), reference = simulate(s, with_rtol(1e-12));
  CHECK(r.stats.obstacle_search == "cells");
  CHECK(r.total_fuel == Approx(reference.total_fuel).epsilon(1e-3));
  CHECK(r.min_clearance.j == 3);
  CHECK(r.min_clearance.time == Approx(50.0).epsilon(0).margin(0.1));
  // One far and rising: never listed, it bounds no step (the bits of the run without it).
  Scenario far = Scenario::paper();
  Obstacle o;
  o.position = Vec3(0.0, 0.0, 1e5);
  o.velocity = Vec3(0.0, 0.0, 100.0);
  far.field.obstacles.push_back(o);
  CHECK(simulate(far, cells).stats.steps == simulate(Scenario::paper(), cells).stats.steps);
}

TEST_CASE("a moving obstacle that never comes near costs nothing", "[simulate][encounters]") {
  // Far above the swarm and rising faster than any craft: its term underflows
  // to 0 and no step is bounded, so the run is the paper's, bit for bit.
  Scenario s = Scenario::paper();
  Obstacle o;
  o.position = Vec3(0.0, 0.0, 1e5);
  o.velocity = Vec3(0.0, 0.0, 100.0);
  s.field.obstacles.push_back(o);
  const SimulationResult r = simulate(s), paper = simulate(Scenario::paper());
  CHECK(r.total_fuel == paper.total_fuel);
  CHECK(r.stats.steps == paper.stats.steps);
}

TEST_CASE("craft far apart: the closest pair is found, and no geometry hangs", "[simulate][encounters]") {
  const std::string tail = "[simulation]\nt_final = 1e-3\n";
  const SimulationResult two = simulate(parse_scenario("[swarm]\npositions = [[1e9, 0, 0], [0, 0, 0]]\n" + tail));
  CHECK(two.min_separation.value == Approx(1e9).epsilon(1e-9));
  // Enough craft for the cell list: a row 2 m apart, and one far away.
  std::string positions = "[[1e9, 0, 0]";
  for (int i = 0; i < 59; ++i) positions += ", [" + std::to_string(2 * i) + ", 0, 0]";
  const SimulationResult row = simulate(parse_scenario("[swarm]\npositions = " + positions + "]\n" + tail));
  CHECK(row.min_separation.value == Approx(2.0).epsilon(0).margin(0.01));
  // Squared distances overflow: refused or failed, but it returns.
  CHECK_THROWS(simulate(parse_scenario("[swarm]\npositions = [[1e200, 0, 0], [0, 0, 0]]\n" + tail)));
}

TEST_CASE("attraction between craft (C_r < 0) is kept by the cell list", "[simulate][encounters]") {
  Scenario s = parse_scenario(
      "[swarm]\ncount = 100\n[swarm.launch]\nradius = 20.0\n[potential]\nr = 26.0\nC_r = -0.05\n"
      "[simulation]\nt_final = 10.0\n");
  SolverOptions cells, all_pairs;
  cells.pair_search = PairSearch::Cells;
  all_pairs.pair_search = PairSearch::AllPairs;
  const SimulationResult near = simulate(s, cells), all = simulate(s, all_pairs);
  CHECK(near.pair_cutoff > 0.0);
  CHECK(near.stats.pairs > 0);
  // The dropped pairs move no craft by more than the pair tolerance (1e-13 m/s here).
  CHECK(near.total_fuel == Approx(all.total_fuel).epsilon(1e-9));
  CHECK(near.min_separation.value == Approx(all.min_separation.value).epsilon(1e-9));

  s.field.potential.C_r = 0.0;  // no inter-craft term: no pairs to find
  const SimulationResult none = simulate(s, cells), none_all = simulate(s, all_pairs);
  CHECK(none.pair_cutoff == 0.0);
  CHECK(none.stats.pairs == 0);
  CHECK(none.total_fuel == Approx(none_all.total_fuel).epsilon(1e-12));
}

TEST_CASE("the interruption hook stops a run, and is asked only every so often", "[simulate][encounters]") {
  Scenario s = Scenario::paper();
  s.simulation.t_final = 6000.0;  // seconds of work at rtol 1e-12
  SolverOptions o = with_rtol(1e-12);
  int calls = 0;
  o.interrupted = [&] { return ++calls == 2; };
  REQUIRE_THROWS_AS(simulate(s, o), SimulationInterrupted);
  CHECK(calls == 2);

  // A hook that never says stop changes nothing.
  int asked = 0;
  SolverOptions quiet;
  quiet.interrupted = [&] { return ++asked < 0; };
  const SimulationResult r = simulate(Scenario::paper(), quiet), paper = simulate(Scenario::paper());
  CHECK(r.total_fuel == paper.total_fuel);
  CHECK(r.stats.steps == paper.stats.steps);
  CHECK(asked <= 1 + static_cast<int>(r.stats.total_seconds / kInterruptCheckSeconds));
}
