// swarmc_cli optimize: the scenario's free parameters optimised for fuel.
#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>

#include "commands.hpp"
#include "handover.hpp"
#include "common.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/optimize/optimizer.hpp"
#include "swarmc/optimize/driver.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/command_text.hpp"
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

struct OptimizeFlags {
  std::string file;
  ScenarioEdits edits;
  SolverFlags solver;
  OptimizeOverrides overrides;
  OutputFiles outputs;
  IntegerFlag threads;
  bool quiet = false;
  Handover handover;
};

int optimize(OptimizeFlags& f) {
  swarmc::Scenario scenario;
  swarmc::SolverOptions options;
  std::unique_ptr<swarmc::Problem> problem;
  std::unique_ptr<swarmc::Optimizer> opt;
  std::unique_ptr<swarmc::Checkpoint> checkpoint;
  OutputFiles& outputs = f.outputs;
  const int threads = static_cast<int>(f.threads.value.value_or(0));
  try {
    f.handover.check();
    outputs.check();
    scenario = f.edits.load(f.file);
    f.overrides.apply(scenario.optimizer);
    scenario.validate();
    f.solver.apply(options);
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
  if (f.handover.given()) {
    nlohmann::ordered_json job = Handover::job("optimize", f.file, scenario, f.solver, f.threads, outputs);
    job["quiet"] = f.quiet;
    return f.handover.run(job);
  }
  return guarded([&] {
    const auto start = std::chrono::steady_clock::now();
    const swarmc::Evaluation initial = problem->evaluate(problem->space().initial);
    if (initial.failed) throw swarmc::SimulationError("the initial set: " + initial.error);
    const double f0 = initial.fitness;
    std::fputs(swarmc::optimize_start(*opt, *problem, f.file, f0, initial.violation, checkpoint.get()).c_str(), stdout);
    auto line = [&](const swarmc::Optimizer&, const swarmc::GenerationRecord& g) {
      if (interrupted()) {
        opt->stop("interrupted after generation " + std::to_string(g.generation));
        return false;
      }
      if (!f.quiet) {
        std::fputs(swarmc::generation_line(swarmc::generation_json(g, opt->space()), f0).c_str(), stdout);
        std::fflush(stdout);
      }
      return true;
    };
    swarmc::OptimizeReport report;
    try {
      report.first_failure = swarmc::run(*opt, *problem, line, threads, checkpoint.get());
    } catch (const swarmc::SimulationInterrupted&) {
      // Ctrl-C inside a generation's batch (install_signal_handlers): the batch is dropped, as Python's
      // optimize() drops it, and the generations before it stand.
      const long done = opt->generations();
      opt->stop(done > 0 ? "interrupted after generation " + std::to_string(done - 1)
                         : std::string("interrupted before generation 0 ended"));
    }
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.initial = initial;
    const swarmc::Candidate& best = opt->best();
    std::optional<swarmc::SimulationResult> nominal;
    swarmc::Scenario optimum;
    if (std::isfinite(best.violation) && !interrupted()) {
      optimum = problem->scenario_at(best.x);
      nominal = swarmc::simulate(optimum, options);
      // Nominal: what evaluate() would give, once; robust: the training samples' statistics.
      report.optimum = problem->robust() ? problem->evaluate(best.x)
                                         : swarmc::Evaluation{nominal->total_fuel, nominal->violation, false, "",
                                                              *nominal, {}};
      // A robust run's optimum on its validation ensemble (not in the run's budget: reported apart);
      // Ctrl-C in it leaves none, the message saying so.
      swarmc::validate_into(report, *problem, best.x, threads);
    }
    const nlohmann::ordered_json record = swarmc::optimize_json(*opt, *problem, report);
    std::fputs(swarmc::optimize_end(record, nominal ? &*nominal : nullptr).c_str(), stdout);
    if (nominal) {
      outputs.write("--csv", [&](const std::string& path) { swarmc::write_csv(*nominal, path); });
      outputs.write("--save-scenario", [&](const std::string& path) {
        swarmc::write_file_atomically(path, "scenario", [&](std::ostream& out) { out << swarmc::to_toml(optimum); });
      });
    }
    outputs.write("--json", [&](const std::string& path) { swarmc::write_json(record, path); });
    return outputs.status(interrupted() ? kInterruptedExit : 0);
  });
}

}  // namespace

Command add_optimize_command(CLI::App& app) {
  auto f = std::make_shared<OptimizeFlags>();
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
  f->handover.add_flags(*opt);
  return {opt, [f] { return optimize(*f); }};
}

}  // namespace swarmc_cli
