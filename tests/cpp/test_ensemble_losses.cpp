// An ensemble's per-sample `lost` column (docs/model.md#model-uncertainty and #model-collisions): each
// row is its sample's own count of losses, the max_lost margin agrees, and
// failed samples and runs without the "lose" model read as documented.
#include <catch2/catch.hpp>

#include <cmath>

#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/simulate/simulate.hpp"
#include "swarmc/scenario/uncertainty.hpp"

using namespace swarmc;

namespace {

// Three craft whose paths cross two weak obstacles (the nominal loses craft 0
// and 1); the obstacles' dispersion moves them on and off the paths, so the
// samples lose 0, 1 or 2 craft.
Scenario grazing_obstacles() {
  return parse_scenario(R"(
[swarm]
positions = [[0.0, 4.0, 0.0], [0.0, -2.0, 3.5], [0.0, -2.0, -3.5]]
radius = 0.5
[[obstacles]]
position = [8.0, 8.5, 0.0]
C = 0.2
L = 1.0
radius = 1.0
[[obstacles]]
position = [12.0, -5.0, 8.66]
C = 0.2
L = 1.0
radius = 1.0
[simulation]
t_final = 20.0
outputs = 2
[collisions]
model = "lose"
[constraints]
max_lost = 1
[uncertainty]
samples = 10
seed = 3
obstacle_position = 1.0
)");
}

double max_lost_margin(const EnsembleResult& e, std::size_t k) {
  return margins_json(e.samples[k].observables, e.scenario.constraints)["max_lost"].get<double>();
}

}  // namespace

TEST_CASE("an ensemble's lost column counts each sample's own losses", "[ensemble][loss]") {
  const EnsembleResult one = run_ensemble(grazing_obstacles(), std::nullopt, std::nullopt, {}, {}, 1);
  const EnsembleResult two = run_ensemble(grazing_obstacles(), std::nullopt, std::nullopt, {}, {}, 2);
  const std::vector<double> lost = one.lost();
  REQUIRE(lost.size() == 10);
  CHECK(two.lost() == lost);
  bool none_lost = false, some_lost = false;
  for (std::size_t k = 0; k < lost.size(); ++k) {
    INFO("sample " << k);
    const SimulationResult r = simulate(sample_scenario(one.scenario, static_cast<std::int64_t>(k)));
    CHECK(lost[k] == static_cast<double>(r.lost.size()));
    CHECK(lost[k] == static_cast<double>(one.scenario.constraints.max_lost) - max_lost_margin(one, k));
    none_lost = none_lost || lost[k] == 0.0;
    some_lost = some_lost || lost[k] >= 1.0;
  }
  CHECK(none_lost);  // the column varies: neither all zero nor all losses
  CHECK(some_lost);
  const nlohmann::ordered_json j = ensemble_json(one);
  REQUIRE(j["lost"].size() == 10);
  for (std::size_t k = 0; k < lost.size(); ++k) CHECK(j["lost"][k].get<double>() == lost[k]);
  CHECK(ensemble_summary(one).find("craft lost") != std::string::npos);
}

TEST_CASE("without the lose model no sample loses craft, and a failed sample's lost is NaN", "[ensemble][loss]") {
  Scenario pass_through = grazing_obstacles();
  pass_through.collision_model = CollisionModel::None;
  const EnsembleResult none = run_ensemble(pass_through, std::nullopt, std::nullopt, {}, {}, 2);
  for (double n : none.lost()) CHECK(n == 0.0);
  CHECK(ensemble_summary(none).find("craft lost") == std::string::npos);  // the summary as before

  SolverOptions starved;
  starved.max_steps = 5;
  const EnsembleResult failed = run_ensemble(grazing_obstacles(), 3, std::nullopt, {}, starved, 1);
  REQUIRE(failed.failed() == 3);
  for (double n : failed.lost()) CHECK(std::isnan(n));
  CHECK(ensemble_json(failed).dump().find("\"lost\":[null,null,null]") != std::string::npos);
}
