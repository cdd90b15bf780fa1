#include "swarmc/scenario/solver_options.hpp"

#include "swarmc/scenario/run_budget.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace swarmc {
namespace {

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) {
  throw std::invalid_argument(key + " = " + abbreviated(value) + ": " + why);
}

// "a", "b" or "c"
std::string quoted_choices(const std::vector<std::string>& names) {
  std::string s;
  for (std::size_t i = 0; i < names.size(); ++i)
    s += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + ("\"" + names[i] + "\"");
  return s;
}

// The enum value whose name (its index in names) is `name`.
template <class Enum>
Enum parse_choice(const std::vector<std::string>& names, const std::string& key, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) fail(key, "\"" + name + "\"", "expected " + quoted_choices(names));
  return static_cast<Enum>(it - names.begin());
}

template <class Enum>
const char* name_of(const std::vector<std::string>& names, Enum value) {
  return names[static_cast<std::size_t>(value)].c_str();
}

// The options with the scenario's defaults and the Auto choices filled in.
RunSettings with_defaults(const SolverOptions& o, const Scenario& s) {
  const std::size_t n = s.count();
  RunSettings r;
  r.rtol = o.rtol.value_or(s.simulation.rtol);
  r.atol = o.atol.value_or(s.simulation.atol);
  // An even grid (a count) is left to checked(), which builds it once its memory is known to fit.
  if (o.outputs) r.outputs = *o.outputs;
  else if (!o.output_count && !s.simulation.output_times.empty()) r.outputs = s.simulation.output_times;
  r.integrator = o.integrator == Integrator::Auto ? Integrator::Adams : o.integrator;
  if (r.integrator == Integrator::BDF)
    r.linear_solver = o.linear_solver != LinearSolver::Auto ? o.linear_solver
                      : n <= 100                            ? LinearSolver::Dense
                                                            : LinearSolver::SPGMR;
  const bool cells = o.pair_search == PairSearch::Cells || (o.pair_search == PairSearch::Auto && n >= kCellListCraft);
  r.pair_search = cells ? PairSearch::Cells : PairSearch::AllPairs;
  r.pair_tolerance = o.pair_tolerance.value_or(1e-3 * r.atol);
  const bool indexed = o.obstacle_search == ObstacleSearch::Cells ||
                       (o.obstacle_search == ObstacleSearch::Auto && s.obstacle_count() >= kObstacleIndexCount);
  r.obstacle_search = indexed ? ObstacleSearch::Cells : ObstacleSearch::All;
  r.obstacle_tolerance = o.obstacle_tolerance.value_or(1e-3 * r.atol);
  r.max_steps = o.max_steps;
  return r;
}

}  // namespace

const std::vector<std::string>& integrator_names() {
  static const std::vector<std::string> names = {"auto", "bdf", "adams"};
  return names;
}
const std::vector<std::string>& linear_solver_names() {
  static const std::vector<std::string> names = {"auto", "dense", "spgmr"};
  return names;
}
const std::vector<std::string>& pair_search_names() {
  static const std::vector<std::string> names = {"auto", "all-pairs", "cells"};
  return names;
}

const char* to_string(Integrator integrator) { return name_of(integrator_names(), integrator); }
const char* to_string(LinearSolver solver) { return name_of(linear_solver_names(), solver); }
const std::vector<std::string>& obstacle_search_names() {
  static const std::vector<std::string> names = {"auto", "all", "cells"};
  return names;
}

const char* to_string(PairSearch search) { return name_of(pair_search_names(), search); }
const char* to_string(ObstacleSearch search) { return name_of(obstacle_search_names(), search); }

Integrator parse_integrator(const std::string& name) {
  return parse_choice<Integrator>(integrator_names(), "integrator", name);
}
LinearSolver parse_linear_solver(const std::string& name) {
  return parse_choice<LinearSolver>(linear_solver_names(), "linear_solver", name);
}
PairSearch parse_pair_search(const std::string& name) {
  return parse_choice<PairSearch>(pair_search_names(), "pair_search", name);
}

ObstacleSearch parse_obstacle_search(const std::string& name) {
  return parse_choice<ObstacleSearch>(obstacle_search_names(), "obstacle_search", name);
}

namespace {
// The run's settings, built once and checked (validate and resolve both ask).
RunSettings checked(const SolverOptions& options, const Scenario& scenario) {
  if (options.outputs && options.output_count)
    throw std::invalid_argument("outputs: give a sample count or a list of times, not both");
  if (options.output_count) {
    const std::int64_t count = *options.output_count;
    if (count < 2) fail("outputs", std::to_string(count), "needs at least 2 samples");
    if (count > kMaxOutputSamples)
      fail("outputs", std::to_string(count), "too many samples (at most " + std::to_string(kMaxOutputSamples) + ")");
  }
  RunSettings r = with_defaults(options, scenario);
  // The run's memory (outputs, pairs, Jacobian): refuse what cannot be held, before holding it
  // (a sample count far past the budget allocates nothing).
  const bool even = !options.outputs && (options.output_count || scenario.simulation.output_times.empty());
  const std::int64_t count = options.output_count.value_or(scenario.simulation.output_count);
  check_run_budget(scenario, r, even ? static_cast<std::size_t>(count) : r.outputs.size(),
                   options.outputs || options.output_count ? "outputs" : "simulation.outputs");
  if (even) r.outputs = even_output_times(scenario.simulation.t_final, count);
  if (!(r.rtol > 0.0) || !(r.rtol < 1.0) || !std::isfinite(r.rtol))
    fail("rtol", show_number(r.rtol), "must be in (0, 1)");
  if (r.rtol < kMinRelativeTolerance)
    fail("rtol", show_number(r.rtol), "must be at least " + show_number(kMinRelativeTolerance));
  if (!(r.atol > 0.0) || !std::isfinite(r.atol)) fail("atol", show_number(r.atol), "must be positive");
  if (r.atol < kMinAbsoluteTolerance)
    fail("atol", show_number(r.atol), "must be at least " + show_number(kMinAbsoluteTolerance));
  if (options.outputs) validate_output_times(*options.outputs, scenario.simulation.t_final, "outputs");
  if (r.max_steps < 1) fail("max_steps", std::to_string(r.max_steps), "must be at least 1");
  if (!(r.pair_tolerance > 0.0) || !std::isfinite(r.pair_tolerance))
    fail("pair_tolerance", show_number(r.pair_tolerance), "must be positive");
  if (!(r.obstacle_tolerance > 0.0) || !std::isfinite(r.obstacle_tolerance))
    fail("obstacle_tolerance", show_number(r.obstacle_tolerance), "must be positive");
  return r;
}
}  // namespace

void validate(const SolverOptions& options, const Scenario& scenario) { checked(options, scenario); }

RunSettings resolve(const SolverOptions& options, const Scenario& scenario) { return checked(options, scenario); }

}  // namespace swarmc
