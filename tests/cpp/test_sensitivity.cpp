// The sensitivities against central differences of the fuel and the
// observables (a check only, never the method: docs/model.md#model-sensitivities).
#include <catch2/catch.hpp>
#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "swarmc/scenario/parameters.hpp"
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/analysis/sensitivity.hpp"

using namespace swarmc;

namespace {

// Tight enough that the differences' noise (the fuel's run-to-run jitter
// from the step sequence, ~1e-10 relative, over h) stays well below 1e-5 of the gradient.
SolverOptions tight() {
  SolverOptions o;
  o.rtol = 1e-12;
  o.atol = 1e-14;
  o.output_count = 2;
  return o;
}

// What the differences compare: the fuel and the observables the constraints read.
constexpr std::size_t kObserved = 5;
std::vector<double> observed(const SimulationResult& r) {
  return {r.total_fuel, r.min_separation.value, r.min_clearance.value, r.formation_error, r.max_craft_delta_v};
}

std::ptrdiff_t busiest_craft(const SimulationResult& r) {
  return std::max_element(r.final_delta_v.begin(), r.final_delta_v.end()) - r.final_delta_v.begin();
}

// Central differences of observed() by one parameter, Richardson-extrapolated
// ((4 D(h/2) - D(h)) / 3: truncation O(h^4)), with h = 2e-4 of the
// parameter's scale by default: at 1e-3 the fuel's higher derivatives (the |a . v|
// kinks) still show, below 1e-4 the noise does. `same_active[m]` says
// whether every perturbed run kept observable m's active pair (or craft-obstacle).
std::vector<double> differences(const Scenario& s, const std::string& name, std::vector<bool>& same_active,
                                double relative_step) {
  const double p = get_parameter(s, name), h = relative_step * std::max(1.0, std::fabs(p));
  const SimulationResult base = simulate(s, tight());
  same_active.assign(kObserved, true);
  auto at = [&](double x) {
    Scenario t = s;
    set_parameter(t, name, x);
    const SimulationResult r = simulate(t, tight());
    same_active[1] = same_active[1] && r.min_separation.i == base.min_separation.i && r.min_separation.j == base.min_separation.j;
    same_active[2] = same_active[2] && r.min_clearance.i == base.min_clearance.i && r.min_clearance.j == base.min_clearance.j;
    same_active[4] = same_active[4] && busiest_craft(r) == busiest_craft(base);
    return observed(r);
  };
  const std::vector<double> up = at(p + h), down = at(p - h), up2 = at(p + h / 2), down2 = at(p - h / 2);
  std::vector<double> d(kObserved);
  for (std::size_t m = 0; m < kObserved; ++m) {
    const double coarse = (up[m] - down[m]) / (2 * h), fine = (up2[m] - down2[m]) / h;
    d[m] = (4 * fine - coarse) / 3;
  }
  return d;
}

// Each derivative within 1e-5 of the differences, relative to the larger of
// itself and 0.1 of the largest of its kind: the differences carry the same
// absolute noise in every component (the fuel's jitter over h, ~1e-6 here),
// so a component far below the largest is held at that scale.
// Both integrators: auto (Adams, or BDF with the delta-v sensitivities) and BDF.
// A derivative is compared only where every perturbed run kept its active
// pair (across a switch the differences straddle a kink) and the run gives
// one. Neither skip may hide a defect (gradients gone, pairs that always
// switch): every observable the scenario measures must be compared in every
// run, for every parameter, as each case is built to allow; max_craft_delta_v's
// derivatives come only with the delta-v sensitivities (its metric or its budget).
void check_against_differences(const Scenario& s, const std::vector<std::string>& wrt, double relative_step = 2e-4) {
  SolverOptions bdf = tight();
  bdf.integrator = Integrator::BDF;
  const SensitivityResult runs[] = {sensitivity(s, wrt, tight()), sensitivity(s, wrt, bdf)};
  const char* names[] = {"total_fuel", "min_separation", "min_clearance", "formation_error", "max_craft_delta_v"};
  const bool delta_v = s.simulation.fuel_metric == FuelMetric::DeltaV || s.constraints.max_craft_delta_v;
  const std::array<bool, kObserved> measured = {true, s.count() > 1, !s.field.obstacles.empty(), true, delta_v};
  std::array<std::size_t, kObserved> compared{};
  for (std::size_t k = 0; k < wrt.size(); ++k) {
    std::vector<bool> same_active;
    const std::vector<double> fd = differences(s, wrt[k], same_active, relative_step);
    for (const SensitivityResult& r : runs) {
      const std::vector<const std::vector<double>*> exact = {
          &r.gradient, &r.gradient_of("min_separation"), &r.gradient_of("min_clearance"),
          &r.gradient_of("formation_error"), &r.gradient_of("max_craft_delta_v")};
      for (std::size_t m = 0; m < kObserved; ++m) {
        if (exact[m]->empty() || !same_active[m]) continue;
        double largest = 0.0;
        for (double g : *exact[m]) largest = std::max(largest, std::fabs(g));
        const double g = (*exact[m])[k];
        INFO(names[m] << " by " << wrt[k] << " (" << r.result.stats.integrator << "): exact " << g
                      << ", differences " << fd[m]);
        CHECK(std::fabs(g - fd[m]) <= 1e-5 * std::max(std::fabs(g), 0.1 * largest));
        ++compared[m];
      }
    }
  }
  for (std::size_t m = 0; m < kObserved; ++m) {
    INFO(names[m] << ": compared " << compared[m] << " times of " << 2 * wrt.size() << " runs");
    CHECK(compared[m] == (measured[m] ? 2 * wrt.size() : 0));
  }
}

Scenario small_swarm(std::size_t n, double t_final) {
  Scenario s = Scenario::paper();
  s.positions = launch_positions(s.launch, n);
  s.simulation.t_final = t_final;
  return s;
}

}  // namespace

TEST_CASE("the fuel gradient matches differences: the paper's swarm and field", "[sensitivity][slow]") {
  Scenario s = Scenario::paper();
  s.simulation.t_final = 20.0;
  check_against_differences(s, free_parameters(s));
}

TEST_CASE("the gradients match differences: moving obstacles, delta-v from rest, motion parameters", "[sensitivity][slow]") {
  Scenario s = small_swarm(6, 25.0);
  s.field.potential = {0.8, 0.3, -0.2, 1.2, 1.4, 1.1, 6.0, 0.15, 2.0, 1.2};
  s.field.velocity = Vec3(1.0, 0.2, -0.1);
  s.field.obstacles[0].velocity = Vec3(0.0, 0.0, -0.3);
  s.field.obstacles[1].velocity = Vec3(-0.2, 0.3, 0.0);
  s.simulation.fuel_metric = FuelMetric::DeltaV;
  s.simulation.launch_from_rest = true;
  check_against_differences(s, {"a", "b", "C_h", "C_e", "r", "mu", "C_r", "L_r", "u_x", "u_z"});
}

TEST_CASE("the gradients match differences: the sphere (k = 0), work from rest", "[sensitivity]") {
  Scenario s = small_swarm(6, 20.0);
  s.field.potential.a = 0.0;
  s.field.potential.r = 6.0;
  s.simulation.launch_from_rest = true;
  check_against_differences(s, {"C_h", "C_e", "L_e", "r", "mu", "L_r", "u_y"});
}

TEST_CASE("sensitivity: every parameter, the default wrt, and nothing to measure", "[sensitivity]") {
  Scenario s = small_swarm(1, 5.0);
  s.field.obstacles.clear();
  const SensitivityResult all = sensitivity(s, parameter_names());
  CHECK(all.gradient.size() == parameter_names().size());
  CHECK(all.gradient_of("min_separation").empty());  // one craft
  CHECK(all.gradient_of("min_clearance").empty());   // no obstacles
  CHECK(all.gradient_of("formation_error").size() == parameter_names().size());
  const SensitivityResult free = sensitivity(s);
  CHECK(free.wrt == free_parameters(s));
  CHECK(free.total_fuel == free.result.total_fuel);
  // Parameters are differentiated 8 at a time, those of the same field terms
  // together: all 13 (two chunks of formation parameters, one of the pair's) agree with each alone.
  const SensitivityResult together = sensitivity(s, parameter_names(), tight());
  for (std::size_t k = 0; k < parameter_names().size(); ++k) {
    const SensitivityResult alone = sensitivity(s, {parameter_names()[k]}, tight());
    INFO(parameter_names()[k]);
    CHECK(alone.gradient[0] == Approx(together.gradient[k]).epsilon(1e-9).margin(1e-12));
  }
  const SensitivityResult none = sensitivity(s, std::vector<std::string>{});
  CHECK(none.gradient.empty());
  CHECK(none.total_fuel > 0.0);
}

TEST_CASE("sensitivity: BDF and Adams reproducibly, auto is Adams but BDF with delta-v sensitivities", "[sensitivity]") {
  Scenario s = small_swarm(5, 15.0);
  SolverOptions bdf = tight();
  bdf.integrator = Integrator::BDF;
  const SensitivityResult a = sensitivity(s, bdf), b = sensitivity(s, bdf);
  CHECK(a.gradient == b.gradient);  // the same bits
  CHECK(a.result.stats.integrator == "bdf");
  SolverOptions adams = tight();
  adams.integrator = Integrator::Adams;
  CHECK(sensitivity(s, tight()).gradient == sensitivity(s, adams).gradient);  // auto: Adams here
  const SensitivityResult c = sensitivity(s, adams), d = sensitivity(s, adams);
  CHECK(c.result.stats.integrator == "adams");
  CHECK(c.gradient == d.gradient);
  CHECK(c.gradient_of("formation_error") == d.gradient_of("formation_error"));
  for (std::size_t k = 0; k < a.gradient.size(); ++k) CHECK(c.gradient[k] == Approx(a.gradient[k]).epsilon(1e-8));
  s.simulation.fuel_metric = FuelMetric::DeltaV;
  CHECK(sensitivity(s, {"C_h"}, tight()).result.stats.integrator == "bdf");  // auto, with delta-v sensitivities
  CHECK_THROWS_WITH(sensitivity(s, adams), Catch::StartsWith("integrator = \"adams\": the delta-v sensitivities"));
}

TEST_CASE("sensitivity: an unknown or repeated parameter is named", "[sensitivity]") {
  const Scenario s = small_swarm(2, 1.0);
  CHECK_THROWS_WITH(sensitivity(s, {"C_h", "zeta"}), Catch::StartsWith("wrt = zeta: unknown parameter (expected one of a, b"));
  CHECK_THROWS_WITH(sensitivity(s, {"r", "r"}), "wrt = r: listed twice");
  CHECK_THROWS_AS(check_sensitivity_parameters({"nope"}), ScenarioError);
}

// The work's gradient comes from the zeros of every a_i . v_i (the
// total-variation identity, work_gradient.hpp): a slalom between ten
// obstacles makes each craft's speed rise and fall about six times.
TEST_CASE("the work gradient matches differences where a . v changes sign often", "[sensitivity][slow]") {
  Scenario s = small_swarm(3, 30.0);
  s.field.obstacles.clear();
  for (int m = 0; m < 10; ++m) {
    Obstacle o;
    o.position = Vec3(4.0 + 3.0 * m, m % 2 ? 8.0 : -8.0, (m % 3 - 1) * 6.0);
    o.L = 1.0;
    s.field.obstacles.push_back(o);
  }
  const SensitivityResult r = sensitivity(s, {"mu", "L_r"}, tight());
  CHECK(r.work_zeros >= 15);
  // Convergence: the zeros are located on the interpolant, so a looser run
  // gives the same gradient to about its tolerance.
  SolverOptions looser = tight();
  looser.rtol = 1e-10;
  looser.atol = 1e-12;
  const SensitivityResult l = sensitivity(s, {"mu", "L_r"}, looser);
  for (std::size_t k = 0; k < 2; ++k) CHECK(l.gradient[k] == Approx(r.gradient[k]).epsilon(1e-8));
  // The sharp obstacles (L = 1) make the fuel's jitter from the step
  // sequence larger here: over h = 2e-4 it reaches 1e-5 of the gradient, over
  // 1e-3 a fifth of that, while the truncation (h^4) stays far below it.
  check_against_differences(s, {"a", "c", "C_h", "L_e", "r", "mu", "L_r", "u_x"}, 1e-3);
}
