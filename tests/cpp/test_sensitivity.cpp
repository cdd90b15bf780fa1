// The sensitivities against central differences of the fuel and the
// observables (a check only, never the method: MODEL.md section 10).
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "swarmc/parameters.hpp"
#include "swarmc/scenario.hpp"
#include "swarmc/sensitivity.hpp"

using namespace swarmc;

namespace {

SolverOptions tight() {
  SolverOptions o;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.output_count = 2;
  return o;
}

// Central difference of an observable of simulate() by parameter name.
template <class Observable>
double central_difference(const Scenario& s, const std::string& name, double h, Observable observe) {
  Scenario up = s, down = s;
  const double p = get_parameter(s, name);
  set_parameter(up, name, p + h);
  set_parameter(down, name, p - h);
  return (observe(simulate(up, tight())) - observe(simulate(down, tight()))) / (2 * h);
}

}  // namespace

TEST_CASE("explore", "[.explore]") {
  Scenario s = Scenario::paper();
  s.simulation.t_final = 20;
  const std::vector<std::string> wrt = {"a", "b", "c", "C_h", "C_e", "L_e", "r", "mu", "C_r", "L_r", "u_x", "u_y", "u_z"};
  const SensitivityResult r = sensitivity(s, wrt, tight());
  for (std::size_t k = 0; k < wrt.size(); ++k) {
    const double p = get_parameter(s, wrt[k]);
    for (double rel : {1e-3, 1e-4, 1e-5}) {
      const double h = rel * std::max(1.0, std::fabs(p));
      const double fd = central_difference(s, wrt[k], h, [](const SimulationResult& x) { return x.total_fuel; });
      WARN(wrt[k] << " h " << h << " exact " << r.gradient[k] << " fd " << fd << " rel " << (fd - r.gradient[k]) / r.gradient[k]);
    }
  }
}
