// The shared parts of the swarmc_cli commands (common.hpp).
#include "common.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <iostream>

#include "swarmc/scenario/scenario_toml.hpp"
#include "swarmc/simulate/batch.hpp"

namespace swarmc_cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) { g_interrupted = 1; }

// `--set KEY=VALUE`: a dotted key of the scenario file set to VALUE, read as
// a TOML value (anything else is taken as a string, so that the scenario's
// own check names the key and the value); missing tables are created.
void set_dotted_key(toml::table& table, const std::string& assignment) {
  const auto eq = assignment.find('=');
  const std::string key = assignment.substr(0, eq);
  if (eq == std::string::npos || key.empty())
    throw std::invalid_argument("--set " + assignment + ": expected KEY=VALUE, e.g. potential.C_h=0.5");
  const std::string text = assignment.substr(eq + 1);
  toml::table* at = &table;
  std::size_t start = 0;
  for (auto dot = key.find('.'); dot != std::string::npos; start = dot + 1, dot = key.find('.', start)) {
    const std::string part = key.substr(0, dot);
    toml::node* next = at->get(key.substr(start, dot - start));
    if (next == nullptr) next = &at->insert_or_assign(key.substr(start, dot - start), toml::table{}).first->second;
    if (!next->is_table()) throw std::invalid_argument("--set " + assignment + ": " + part + " is not a table");
    at = next->as_table();
  }
  const std::string name = key.substr(start);
  if (name.empty()) throw std::invalid_argument("--set " + assignment + ": the key ends in a dot");
  try {
    toml::table parsed = toml::parse("value = " + text);
    if (parsed.size() == 1 && parsed.get("value") != nullptr) {
      at->insert_or_assign(name, std::move(*parsed.get("value")));
      return;
    }
  } catch (const toml::parse_error&) {
  }
  at->insert_or_assign(name, text);
}

// `--bounds NAME=LO:HI` as the [optimizer.bounds] entry NAME = [LO, HI].
std::pair<std::string, toml::array> bound_entry(const std::string& text) {
  const auto eq = text.find('='), colon = text.find(':', eq == std::string::npos ? 0 : eq);
  double lo = 0, hi = 0;
  if (eq != std::string::npos && colon != std::string::npos && eq > 0) {
    const char* first = text.data() + eq + 1;
    const char* mid = text.data() + colon;
    const char* last = text.data() + text.size();
    const auto a = std::from_chars(first, mid, lo);
    const auto b = std::from_chars(mid + 1, last, hi);
    if (a.ec == std::errc() && a.ptr == mid && b.ec == std::errc() && b.ptr == last)
      return {text.substr(0, eq), toml::array{lo, hi}};
  }
  throw std::invalid_argument("--bounds " + text + ": expected NAME=LO:HI, e.g. C_h=0.1:2");
}

// A choice's names as its help lists them: "auto, bdf or adams".
std::string one_of(const std::vector<std::string>& names) {
  std::string text;
  for (std::size_t k = 0; k < names.size(); ++k)
    text += (k == 0 ? "" : k + 1 == names.size() ? " or " : ", ") + names[k];
  return text;
}
}  // namespace

void install_signal_handlers() {
  struct sigaction sa = {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  // Every batch asks the flag too (simulate/batch.hpp: between and inside its simulations), so a long
  // one (a robust generation, a validation ensemble) stops within its check, not at its end.
  swarmc::set_batch_interrupt(interrupted);
}

bool interrupted() { return g_interrupted != 0; }

int fail(int code, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "swarmc_cli: error: " << line << "\n";
  return code;
}

int guarded(const std::function<int()>& body) {
  try {
    return body();
  } catch (const swarmc::SimulationInterrupted&) {
    return fail(kInterruptedExit, "interrupted");
  } catch (const std::invalid_argument& e) {
    return fail(kBadInputExit, e.what());
  } catch (const std::exception& e) {
    return fail(kFailedExit, e.what());
  }
}

std::int64_t parse_integer(const std::string& flag, const std::string& text, std::int64_t lo, std::int64_t hi) {
  const char* end = text.data() + text.size();
  const char* digits = text.data() + (!text.empty() && text[0] == '-' ? 1 : 0);
  std::int64_t v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  const bool integer = digits != end && ptr == end &&
                       std::all_of(digits, end, [](char c) { return c >= '0' && c <= '9'; });
  if (!integer) throw std::invalid_argument(flag + " = " + text + ": expected an integer");
  if (ec == std::errc::result_out_of_range && lo == kIntegerMin && hi == kIntegerMax)
    throw std::invalid_argument(flag + " = " + text + ": out of range (beyond 64-bit integers)");
  if (ec == std::errc::result_out_of_range || v < lo || v > hi)
    throw std::invalid_argument(flag + " = " + text + ": must be in [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return v;
}

void IntegerFlag::add(CLI::App& cmd, const std::string& name, const std::string& help, std::int64_t lo,
                      std::int64_t hi) {
  flag = name.substr(0, name.find(','));
  cmd.add_option_function<std::string>(
         name,
         [this, lo, hi](const std::string& given) {
           text = given;
           try {
             value = parse_integer(flag, given, lo, hi);
           } catch (const std::invalid_argument& e) {
             throw CLI::ValidationError(e.what());  // a parse error: exit 2, the message as is
           }
         },
         help)
      ->type_name("INT");
}

void ScenarioEdits::add_flags(CLI::App& cmd) {
  cmd.add_option("--set", settings, "set a scenario key, KEY=VALUE (dotted, e.g. potential.C_h=0.5); repeatable")
      ->type_name("KEY=VALUE")
      ->allow_extra_args(false);  // one assignment a flag: the FILE may follow
}

void ScenarioEdits::add_bounds_flag(CLI::App& cmd) {
  cmd.add_option("--bounds", bounds, "a free parameter and its range, NAME=LO:HI; repeatable, replaces the "
                 "scenario's [optimizer.bounds]")->type_name("NAME=LO:HI")->allow_extra_args(false);
}

swarmc::Scenario ScenarioEdits::load(const std::string& file) const {
  if (settings.empty() && bounds.empty()) return swarmc::load_scenario(file);
  toml::table table = swarmc::load_scenario_table(file);
  for (const std::string& s : settings) set_dotted_key(table, s);
  if (!bounds.empty()) {
    toml::table given;
    for (const std::string& b : bounds) {
      auto [name, range] = bound_entry(b);
      given.insert_or_assign(name, std::move(range));
    }
    set_dotted_key(table, "optimizer.bounds={}");  // makes [optimizer] where there is none
    table["optimizer"].as_table()->insert_or_assign("bounds", std::move(given));
  }
  return swarmc::scenario_from_table(table);
}

void SolverFlags::add(CLI::App& cmd, unsigned which) {
  if (which & kOutputs)
    outputs.add(cmd, "--outputs", "output samples on [0, t_final] (default: the scenario's)");
  max_steps.add(cmd, "--max-steps", "steps a simulation may take (default 1000000)");
  if (!(which & kMethod)) return;
  cmd.add_option("--integrator", integrator, one_of(swarmc::integrator_names()));
  cmd.add_option("--linear-solver", linear_solver, "BDF's linear solver: " + one_of(swarmc::linear_solver_names()));
  cmd.add_option("--rtol", rtol, "relative tolerance (default: the scenario's)");
  cmd.add_option("--atol", atol, "absolute tolerance (default: the scenario's)");
  cmd.add_option("--pair-search", pair_search, "inter-craft pairs: " + one_of(swarmc::pair_search_names()));
  cmd.add_option("--pair-tolerance", pair_tolerance, "velocity bound of the repulsion cutoff (default 1e-3 atol)");
  cmd.add_option("--obstacle-search", obstacle_search, "obstacle terms: " + one_of(swarmc::obstacle_search_names()));
  cmd.add_option("--obstacle-tolerance", obstacle_tolerance,
                 "velocity bound of the obstacle cutoffs (default 1e-3 atol)");
}

void SolverFlags::apply(swarmc::SolverOptions& o) const {
  o.output_count = outputs.value;
  o.max_steps = static_cast<long>(max_steps.value.value_or(swarmc::kDefaultMaxSteps));
  o.integrator = swarmc::parse_integrator(integrator);
  o.linear_solver = swarmc::parse_linear_solver(linear_solver);
  o.rtol = rtol;
  o.atol = atol;
  o.pair_search = swarmc::parse_pair_search(pair_search);
  o.pair_tolerance = pair_tolerance;
  o.obstacle_search = swarmc::parse_obstacle_search(obstacle_search);
  o.obstacle_tolerance = obstacle_tolerance;
}

nlohmann::ordered_json SolverFlags::json() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  auto put = [&j](const char* key, const auto& value) {
    if (value) j[key] = *value;
  };
  put("outputs", outputs.value);
  put("max_steps", max_steps.value);
  for (const auto& [key, name] : {std::pair<const char*, const std::string&>{"integrator", integrator},
                                  {"linear_solver", linear_solver},
                                  {"pair_search", pair_search},
                                  {"obstacle_search", obstacle_search}})
    if (name != "auto") j[key] = name;
  put("rtol", rtol);
  put("atol", atol);
  put("pair_tolerance", pair_tolerance);
  put("obstacle_tolerance", obstacle_tolerance);
  return j;
}

}  // namespace swarmc_cli
