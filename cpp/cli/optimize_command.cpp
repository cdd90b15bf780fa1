// swarmc_cli optimize: the scenario's free parameters optimised for fuel.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "cluster.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/analysis/robust.hpp"

namespace swarmc_cli {
namespace {

// A flag's text as an option value of its type: the whole text, in range.
swarmc::OptionValue option_value(const std::string& flag, const swarmc::OptimizerOption& o, const std::string& text) {
  if (o.type == swarmc::OptionType::integer) return parse_integer(flag, text);
  const char* end = text.data() + text.size();
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (ec != std::errc() || ptr != end || !std::isfinite(v))
    throw std::invalid_argument(flag + " = " + text + ": expected a finite number");
  return v;
}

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
                                           o.help)
          ->type_name(o.type == swarmc::OptionType::integer ? "INT" : "FLOAT");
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

// Where the optimize command writes (checked before any work, outputs.hpp).
void add_output_flags(OutputFiles& outputs, CLI::App& cmd) {
  outputs.add(cmd, "--json", "write the result (x, fun, provenance, margins, history, ...) here");
  outputs.add(cmd, "--csv", "write the optimum's trajectories, one row per sample and craft, here");
  outputs.add(cmd, "--save-scenario", "write the optimum as a scenario file here");
  outputs.add(cmd, "--checkpoint",
              "write the optimiser's state here after every generation; resume from it when it exists");
}

// A robust run's optimum on its validation ensemble, and one line about it
// (those simulations are not in the run's budget: they are reported apart).
void validate_robust_optimum(const swarmc::Problem& problem, const std::vector<double>& x, int threads,
                             swarmc::OptimizeReport& report) {
  const auto start = std::chrono::steady_clock::now();
  report.validation = swarmc::validate_optimum(problem, x, threads);
  report.validation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!report.validation) return;
  const swarmc::SampleStatistics& v = *report.validation;
  std::printf("validation (%lld independent samples, %.2f s, not in the budget): mean fuel %.8g, quantile(%g) %.8g, "
              "CVaR %.8g, P(violation) %.4g [%.4g, %.4g]\n",
              static_cast<long long>(v.samples), report.validation_seconds, v.mean, v.alpha, v.quantile, v.cvar,
              v.p_violation.p, v.p_violation.lower, v.p_violation.upper);
}

int optimize(const std::string& file, const ScenarioEdits& edits, const OptimizeOverrides& overrides,
             const SolverFlags& solver_flags, const std::optional<std::int64_t>& threads, OutputFiles& outputs,
             bool quiet) {
  swarmc::Scenario scenario;
  swarmc::SolverOptions options;
  std::unique_ptr<swarmc::Problem> problem;
  std::unique_ptr<swarmc::Optimizer> opt;
  std::unique_ptr<swarmc::Checkpoint> checkpoint;
  try {
    outputs.check();
    scenario = edits.load(file);
    overrides.apply(scenario.optimizer);
    scenario.validate();
    solver_flags.apply(options);
    swarmc::validate(options, scenario);
    problem = std::make_unique<swarmc::Problem>(scenario, options);
    opt = swarmc::make_optimizer(problem->space(), scenario.optimizer);
    opt->check_problem(*problem);
    if (outputs.given("--checkpoint")) {
      checkpoint = std::make_unique<swarmc::Checkpoint>(outputs.path("--checkpoint"), *opt, *problem, "--checkpoint");
      checkpoint->resume(*opt);
    }
  } catch (const std::exception& e) {
    return fail(kBadInputExit, e.what());
  }
  return guarded([&] {
    const auto start = std::chrono::steady_clock::now();
    const swarmc::Evaluation initial = problem->evaluate(problem->space().initial);
    if (initial.failed) throw swarmc::SimulationError("the initial set: " + initial.error);
    const double f0 = initial.fitness;
    std::printf("%s on %s: %zu free parameters, budget %lld simulations; initial fuel %.10g (%s)\n", opt->name(),
                file.c_str(), problem->space().dimension(), static_cast<long long>(scenario.optimizer.max_evaluations),
                f0, initial.violation == 0.0 ? "feasible" : "infeasible");
    if (checkpoint && checkpoint->resumed_generations() > 0)
      std::printf("resumed from %s after generation %ld (%ld simulations)%s\n", checkpoint->path().c_str(),
                  checkpoint->resumed_generations() - 1, opt->evaluations(),
                  opt->done() ? ("; the run had ended: " + opt->message()).c_str() : "");
    auto line = [&](const swarmc::Optimizer&, const swarmc::GenerationRecord& g) {
      if (interrupted()) {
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
    report.first_failure =
        swarmc::run(*opt, *problem, line, static_cast<int>(threads.value_or(0)), checkpoint.get());
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.initial = initial;
    const swarmc::Candidate& best = opt->best();
    const std::string& first_failure = report.first_failure;
    std::printf("%s: %s\n", opt->name(), opt->message().c_str());
    std::printf("simulations %ld in %ld generations, %ld failed%s%s\n", opt->evaluations(), opt->generations(),
                opt->failures(), first_failure.empty() ? "" : " (first: ", first_failure.empty() ? "" : (first_failure + ")").c_str());
    if (std::isfinite(best.violation) && !interrupted()) {
      {
        const swarmc::Scenario optimum = problem->scenario_at(best.x);
        const swarmc::SimulationResult r = swarmc::simulate(optimum, options);
        // Nominal: what evaluate() would give, once; robust: the training samples' statistics.
        report.optimum = problem->robust() ? problem->evaluate(best.x)
                                           : swarmc::Evaluation{r.total_fuel, r.violation, false, "", r, {}};
        for (std::size_t j = 0; j < best.x.size(); ++j)
          std::printf("  %-4s = %.10g\n", problem->space().names[j].c_str(), best.x[j]);
        std::printf("fuel %.10g -> %.10g (cut %.1f%%), %s\n", f0, best.fitness, 100.0 * (1.0 - best.fitness / f0),
                    best.feasible() ? "feasible" : "INFEASIBLE");
        if (problem->robust()) std::printf("(robust: the fuel is the training objective; the nominal run:)\n");
        print_summary(r);
        validate_robust_optimum(*problem, best.x, static_cast<int>(threads.value_or(0)), report);
        outputs.write("--csv", [&](const std::string& path) { swarmc::write_csv(r, path); });
        outputs.write("--save-scenario", [&](const std::string& path) {
          swarmc::write_file_atomically(path, "scenario", [&](std::ostream& out) { out << swarmc::to_toml(optimum); });
        });
      }
    }
    outputs.write("--json", [&](const std::string& path) {
      swarmc::write_json(swarmc::optimize_json(*opt, *problem, report), path);
    });
    return outputs.status(interrupted() ? kInterruptedExit : 0);
  });
}

}  // namespace

Command add_optimize_command(CLI::App& app) {
  struct Flags {
    std::string file;
    ScenarioEdits edits;
    SolverFlags solver;
    OptimizeOverrides overrides;
    OutputFiles outputs;
    IntegerFlag threads;
    bool quiet = false;
  };
  auto f = std::make_shared<Flags>();
  CLI::App* opt = app.add_subcommand("optimize", "optimise the scenario's free parameters for fuel");
  opt->add_option("FILE", f->file, "scenario TOML file")->required();
  f->edits.add_flags(*opt);
  f->edits.add_bounds_flag(*opt);
  f->solver.add(*opt, SolverFlags::kOutputs);
  std::string methods;
  for (const std::string& name : swarmc::optimizer_method_names()) methods += (methods.empty() ? "" : ", ") + name;
  opt->add_option("--method", f->overrides.method, "the optimiser: " + methods + " (default: the scenario's)");
  f->overrides.add_flags(*opt);
  f->threads.add(*opt, "--threads", "OpenMP threads (default: OMP_NUM_THREADS)", 1, swarmc::kMaxThreads);
  add_output_flags(f->outputs, *opt);
  opt->add_flag("--quiet", f->quiet, "no line per generation");
  add_scheduler_flag(*opt);
  return {opt, [f] {
            return optimize(f->file, f->edits, f->overrides, f->solver, f->threads.value, f->outputs, f->quiet);
          }};
}

}  // namespace swarmc_cli
