// swarmc_cli: the engine from the shell.
//   swarmc_cli simulate FILE [--set KEY=VALUE]... [--summary-json] [--csv PATH] [--outputs N] [--rtol X] ...
//   swarmc_cli optimize FILE [--set KEY=VALUE]... [--bounds NAME=LO:HI]... [--method M] [--seed N]
//                            [--json PATH] [--csv PATH] [--save-scenario PATH] [method options]
// Bad input: exit code 2 and one line on stderr; a failed integration: exit code 1.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <charconv>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "swarmc/evaluate.hpp"
#include "swarmc/optimize/methods.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/output_file.hpp"
#include "swarmc/report.hpp"
#include "swarmc/scenario.hpp"
#include "swarmc/scenario_toml.hpp"
#include "swarmc/simulate.hpp"

namespace {

// Ctrl-C and SIGTERM only raise this flag: an optimisation stops between
// generations and writes what it has; no output file is left half-written.
volatile std::sig_atomic_t g_interrupted = 0;
void on_signal(int) { g_interrupted = 1; }
constexpr int kInterruptedExit = 130;

void install_signal_handlers() {
  struct sigaction sa = {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int fail(int code, const std::string& message) {
  std::string line = message;
  for (char& c : line)
    if (c == '\n' || c == '\r') c = ' ';
  std::cerr << "swarmc_cli: error: " << line << "\n";
  return code;
}

void print_summary(const swarmc::SimulationResult& r) {
  auto num = [](double x) {
    if (!std::isfinite(x)) return std::string("inf (nothing to measure)");
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.10g", x);
    return std::string(buf);
  };
  std::printf("craft            %zu\n", r.craft);
  std::printf("total fuel       %.10g %s\n", r.total_fuel,
              r.fuel_metric == swarmc::FuelMetric::Work ? "J (work)" : "kg m/s (m * delta-v)");
  std::printf("total work       %.10g J\n", r.total_work);
  std::printf("total delta-v    %.10g m/s\n", r.total_delta_v);
  std::printf("min separation   %s m", num(r.min_separation.value).c_str());
  if (r.min_separation.i >= 0)
    std::printf("  (craft %d and %d at t = %.4g s)", r.min_separation.i, r.min_separation.j, r.min_separation.time);
  std::printf("\nmin clearance    %s m", num(r.min_clearance.value).c_str());
  if (r.min_clearance.i >= 0)
    std::printf("  (craft %d, obstacle %d at t = %.4g s)", r.min_clearance.i, r.min_clearance.j, r.min_clearance.time);
  std::printf("\nformation error  %.6g m\n", r.formation_error);
  std::printf("feasible         %s (violation %.3g)\n", r.feasible ? "yes" : "no", r.violation);
  const swarmc::SolverStats& s = r.stats;
  std::printf("solver           %s, %s: %ld steps, %ld rhs, %ld quadrature, %ld Jacobian evaluations, %.3f s\n",
              s.integrator.c_str(), s.linear_solver.c_str(), s.steps, s.rhs_evals, s.quad_evals, s.jac_evals,
              s.total_seconds);
}

// A flag's text as an option value of its type: the whole text, in range.
swarmc::OptionValue option_value(const std::string& flag, const swarmc::OptimizerOption& o, const std::string& text) {
  const char* end = text.data() + text.size();
  if (o.type == swarmc::OptionType::integer) {
    std::int64_t v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec == std::errc::result_out_of_range) throw std::invalid_argument(flag + " = " + text + ": out of range");
    if (ec != std::errc() || ptr != end) throw std::invalid_argument(flag + " = " + text + ": expected an integer");
    return v;
  }
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v))
    throw std::invalid_argument(flag + " = " + text + ": expected a finite number");
  return v;
}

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

// The scenario file with the command line's edits: --set assignments in
// order, then --bounds replacing [optimizer.bounds]. They edit the parsed
// TOML, so the scenario's checks and messages are the file's.
struct ScenarioEdits {
  std::vector<std::string> settings, bounds;

  void add_flags(CLI::App& cmd) {
    cmd.add_option("--set", settings, "set a scenario key, KEY=VALUE (dotted, e.g. potential.C_h=0.5); repeatable")
        ->type_name("KEY=VALUE")
        ->allow_extra_args(false);  // one assignment a flag: the FILE may follow
  }
  swarmc::Scenario load(const std::string& file) const {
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
};

// The run's integration flags shared by both commands.
struct RunFlags {
  std::optional<std::int64_t> outputs;
  long max_steps = swarmc::kDefaultMaxSteps;

  void add_flags(CLI::App& cmd) {
    cmd.add_option("--outputs", outputs, "output samples on [0, t_final] (default: the scenario's)");
    cmd.add_option("--max-steps", max_steps, "steps a simulation may take (default 1000000)");
  }
  void apply(swarmc::SolverOptions& o) const {
    o.output_count = outputs;
    o.max_steps = max_steps;
  }
};

// The [optimizer] options the command line overrides: one flag per entry of
// the option table (optimize/methods.hpp), and --method.
struct OptimizeOverrides {
  std::optional<std::string> method;
  std::vector<std::pair<std::string, const swarmc::OptimizerOption*>> given;  // flag text, option

  void add_flags(CLI::App& cmd) {
    for (const swarmc::OptimizerOption& o : swarmc::optimizer_options()) {
      std::string flag = "--" + o.key;
      std::replace(flag.begin(), flag.end(), '_', '-');
      if (o.key == "max_generations") flag += ",--generations";
      cmd.add_option_function<std::string>(flag, [this, &o](const std::string& text) { given.emplace_back(text, &o); },
                                           o.help);
    }
  }
  void apply(swarmc::OptimizerSettings& settings) const {
    if (method) settings.method = *method;
    for (const auto& [text, option] : given) {
      std::string flag = "--" + option->key;
      std::replace(flag.begin(), flag.end(), '_', '-');
      option->write(settings, option_value(flag, *option, text));
    }
  }
};

// Where the optimize command writes: each path checked before any work.
struct OptimizeOutputs {
  std::string json, csv, scenario;

  void add_flags(CLI::App& cmd) {
    cmd.add_option("--json", json, "write the result (x, fun, provenance, margins, history, ...) here");
    cmd.add_option("--csv", csv, "write the optimum's trajectories, one row per sample and craft, here");
    cmd.add_option("--save-scenario", scenario, "write the optimum as a scenario file here");
  }
  void check() const {
    if (!json.empty()) swarmc::check_output_path("--json", json);
    if (!csv.empty()) swarmc::check_output_path("--csv", csv);
    if (!scenario.empty()) swarmc::check_output_path("--save-scenario", scenario);
  }
};

int optimize(const std::string& file, const ScenarioEdits& edits, const OptimizeOverrides& overrides,
             const RunFlags& run_flags, std::optional<long long> threads, const OptimizeOutputs& outputs, bool quiet) {
  swarmc::Scenario scenario;
  swarmc::SolverOptions options;
  std::unique_ptr<swarmc::Problem> problem;
  std::unique_ptr<swarmc::Optimizer> opt;
  try {
    if (threads) swarmc::checked_threads(*threads, "--threads");
    outputs.check();
    scenario = edits.load(file);
    overrides.apply(scenario.optimizer);
    scenario.validate();
    run_flags.apply(options);
    swarmc::validate(options, scenario);
    problem = std::make_unique<swarmc::Problem>(scenario, options);
    opt = swarmc::make_optimizer(problem->space(), scenario.optimizer);
  } catch (const std::exception& e) {
    return fail(2, e.what());
  }
  try {
    const auto start = std::chrono::steady_clock::now();
    const swarmc::Evaluation initial = problem->evaluate(problem->space().initial);
    if (initial.failed) throw swarmc::SimulationError("the initial set: " + initial.error);
    const double f0 = initial.fitness;
    std::printf("%s on %s: %zu free parameters, budget %lld simulations; initial fuel %.10g (%s)\n", opt->name(),
                file.c_str(), problem->space().dimension(), static_cast<long long>(scenario.optimizer.max_evaluations),
                f0, initial.violation == 0.0 ? "feasible" : "infeasible");
    auto line = [&](const swarmc::Optimizer&, const swarmc::GenerationRecord& g) {
      if (g_interrupted) {
        opt->stop("interrupted after generation " + std::to_string(g.generation));
        return false;
      }
      if (!quiet) {
        std::printf("gen %4ld  sims %5ld  best %.8g", g.generation, g.evaluations, g.best);
        if (g.best_violation == 0.0)
          std::printf(" (cut %5.1f%%)", 100.0 * (1.0 - g.best / f0));
        else
          std::printf(" (infeasible, violation %.3g)", g.best_violation);
        std::printf("  mean %.6g  feasible %ld/%ld  failed %ld  %.2f s\n", g.mean, g.feasible, g.candidates,
                    g.failed, g.seconds);
        std::fflush(stdout);
      }
      return true;
    };
    swarmc::OptimizeReport report;
    report.first_failure = swarmc::run(*opt, *problem, line, static_cast<int>(threads.value_or(0)));
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.initial = initial;
    const swarmc::Candidate& best = opt->best();
    const std::string& first_failure = report.first_failure;
    std::printf("%s: %s\n", opt->name(), opt->message().c_str());
    std::printf("simulations %ld in %ld generations, %ld failed%s%s\n", opt->evaluations(), opt->generations(),
                opt->failures(), first_failure.empty() ? "" : " (first: ", first_failure.empty() ? "" : (first_failure + ")").c_str());
    if (std::isfinite(best.violation) && !g_interrupted) {
      {
        const swarmc::Scenario optimum = problem->scenario_at(best.x);
        const swarmc::SimulationResult r = swarmc::simulate(optimum, options);
        report.optimum = {r.total_fuel, r.violation, false, "", r};  // what evaluate() would give, once
        for (std::size_t j = 0; j < best.x.size(); ++j)
          std::printf("  %-4s = %.10g\n", problem->space().names[j].c_str(), best.x[j]);
        std::printf("fuel %.10g -> %.10g (cut %.1f%%), %s\n", f0, best.fitness, 100.0 * (1.0 - best.fitness / f0),
                    best.feasible() ? "feasible" : "INFEASIBLE");
        print_summary(r);
        if (!outputs.csv.empty()) swarmc::write_csv(r, outputs.csv);
        if (!outputs.scenario.empty())
          swarmc::write_file_atomically(outputs.scenario, "scenario",
                                        [&](std::ostream& out) { out << swarmc::to_toml(optimum); });
      }
    }
    if (!outputs.json.empty()) swarmc::write_json(swarmc::optimize_json(*opt, *problem, report), outputs.json);
    if (g_interrupted) return kInterruptedExit;
  } catch (const swarmc::SimulationInterrupted&) {
    return fail(kInterruptedExit, "interrupted");
  } catch (const std::invalid_argument& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"swarmc: spacecraft swarms in bifurcating potential fields", "swarmc_cli"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", SWARMC_VERSION);
  std::string file, csv, integrator = "auto", linear_solver = "auto", pair_search = "auto";
  std::optional<double> pair_tolerance;
  bool summary_json = false;
  std::optional<double> rtol, atol;
  ScenarioEdits edits;
  RunFlags run_flags;
  CLI::App* sim = app.add_subcommand("simulate", "simulate a scenario file and report its fuel");
  sim->add_option("FILE", file, "scenario TOML file")->required();
  edits.add_flags(*sim);
  run_flags.add_flags(*sim);
  sim->add_flag("--summary-json", summary_json, "print the summary as one JSON object");
  sim->add_option("--csv", csv, "write one row per sample and craft to this file");
  sim->add_option("--integrator", integrator, "auto, bdf or adams");
  sim->add_option("--linear-solver", linear_solver, "BDF's linear solver: auto, dense or spgmr");
  sim->add_option("--rtol", rtol, "relative tolerance (default: the scenario's)");
  sim->add_option("--atol", atol, "absolute tolerance (default: the scenario's)");
  sim->add_option("--pair-search", pair_search, "inter-craft pairs: auto, all-pairs or cells");
  sim->add_option("--pair-tolerance", pair_tolerance, "velocity bound of the repulsion cutoff (default 1e-3 atol)");
  OptimizeOverrides over;
  OptimizeOutputs outputs;
  std::optional<long long> threads;
  bool quiet = false;
  CLI::App* opt = app.add_subcommand("optimize", "optimise the scenario's free parameters for fuel");
  opt->add_option("FILE", file, "scenario TOML file")->required();
  edits.add_flags(*opt);
  opt->add_option("--bounds", edits.bounds, "a free parameter and its range, NAME=LO:HI; repeatable, replaces the "
                  "scenario's [optimizer.bounds]")->type_name("NAME=LO:HI")->allow_extra_args(false);
  run_flags.add_flags(*opt);
  std::string methods;
  for (const std::string& name : swarmc::optimizer_method_names()) methods += (methods.empty() ? "" : ", ") + name;
  opt->add_option("--method", over.method, "the optimiser: " + methods + " (default: the scenario's)");
  over.add_flags(*opt);
  opt->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS)");
  outputs.add_flags(*opt);
  opt->add_flag("--quiet", quiet, "no line per generation");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return fail(2, e.what());
  }

  install_signal_handlers();
  if (opt->parsed()) return optimize(file, edits, over, run_flags, threads, outputs, quiet);
  if (!sim->parsed()) {
    std::cout << app.help();
    return 0;
  }

  swarmc::SolverOptions options;
  swarmc::Scenario scenario;
  try {
    options.integrator = swarmc::parse_integrator(integrator);
    options.linear_solver = swarmc::parse_linear_solver(linear_solver);
    options.pair_search = swarmc::parse_pair_search(pair_search);
    options.pair_tolerance = pair_tolerance;
    options.rtol = rtol;
    options.atol = atol;
    run_flags.apply(options);
    if (!csv.empty()) swarmc::check_output_path("--csv", csv);
    scenario = edits.load(file);
    swarmc::validate(options, scenario);
  } catch (const std::exception& e) {
    return fail(2, e.what());
  }
  try {
    options.interrupted = [] { return g_interrupted != 0; };  // Ctrl-C stops the integration itself
    const swarmc::SimulationResult r = swarmc::simulate(scenario, options);
    if (g_interrupted) return fail(kInterruptedExit, "interrupted");
    if (!csv.empty()) swarmc::write_csv(r, csv);
    if (summary_json)
      std::cout << swarmc::simulation_json(r, scenario, options).dump() << "\n";
    else
      print_summary(r);
  } catch (const swarmc::SimulationInterrupted&) {
    return fail(kInterruptedExit, "interrupted");
  } catch (const std::invalid_argument& e) {
    return fail(2, e.what());
  } catch (const std::exception& e) {
    return fail(1, e.what());
  }
  return 0;
}
