// swarmc_cli ensemble: samples of a scenario's [uncertainty] simulated and
// summarised (MODEL.md section 7), or one sample exported as a scenario file.
#include <cstdio>
#include <iostream>
#include <memory>

#include "cluster.hpp"
#include "commands.hpp"
#include "common.hpp"
#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/scenario/uncertainty.hpp"

namespace swarmc_cli {
namespace {

struct EnsembleFlags {
  std::string file, json, out;
  std::optional<std::int64_t> samples, seed, export_sample;
  std::optional<long long> threads;
  ScenarioEdits edits;
  SolverFlags solver;
};

int run(const EnsembleFlags& f) {
  swarmc::Scenario scenario;
  swarmc::SolverOptions options;
  try {
    if (f.threads) swarmc::checked_threads(*f.threads, "--threads");
    if (f.export_sample && f.out.empty()) throw std::invalid_argument("--export-sample needs --out SAMPLE.toml");
    if (!f.out.empty() && !f.export_sample) throw std::invalid_argument("--out needs --export-sample S");
    if (!f.json.empty()) swarmc::check_output_path("--json", f.json);
    if (!f.out.empty()) swarmc::check_output_path("--out", f.out);
    scenario = f.edits.load(f.file);
    if (!scenario.uncertainty) throw swarmc::ScenarioError(f.file + ": no [uncertainty] table to sample");
    if (f.samples) scenario.uncertainty->samples = *f.samples;
    if (f.seed) scenario.uncertainty->seed = *f.seed;
    scenario.validate();
    f.solver.apply(options);
  } catch (const std::exception& e) {
    return fail(kBadInputExit, e.what());
  }
  return guarded([&] {
    if (f.export_sample) {
      const swarmc::Scenario sample = swarmc::sample_scenario(scenario, *f.export_sample);
      swarmc::write_file_atomically(f.out, "scenario", [&](std::ostream& out) { out << swarmc::to_toml(sample); });
      return 0;
    }
    const swarmc::EnsembleProgress stop_on_interrupt = [](std::int64_t, std::int64_t) {
      if (interrupted()) throw swarmc::SimulationInterrupted("interrupted");
    };
    const swarmc::EnsembleResult e = swarmc::run_ensemble(scenario, std::nullopt, std::nullopt, {}, options,
                                                          static_cast<int>(f.threads.value_or(0)), stop_on_interrupt);
    if (!f.json.empty()) swarmc::write_json(swarmc::ensemble_json(e), f.json);
    std::fputs(swarmc::ensemble_summary(e).c_str(), stdout);
    return 0;
  });
}

}  // namespace

Command add_ensemble_command(CLI::App& app) {
  auto f = std::make_shared<EnsembleFlags>();
  CLI::App* cmd = app.add_subcommand("ensemble", "simulate samples of the scenario's [uncertainty] and summarise");
  cmd->add_option("FILE", f->file, "scenario TOML file with an [uncertainty] table")->required();
  f->edits.add_flags(*cmd);
  cmd->add_option("--samples", f->samples, "ensemble size (default: uncertainty.samples)");
  cmd->add_option("--seed", f->seed, "ensemble seed (default: uncertainty.seed)");
  cmd->add_option("--threads", f->threads, "OpenMP threads (default: OMP_NUM_THREADS)");
  f->solver.add(*cmd, SolverFlags::kMethod);  // no --outputs: a sample keeps no trajectory
  cmd->add_option("--json", f->json, "write the ensemble (per-sample arrays, statistics, provenance) here");
  cmd->add_option("--export-sample", f->export_sample, "write sample S as a scenario file (with --out) instead");
  cmd->add_option("--out", f->out, "where --export-sample writes");
  add_scheduler_flag(*cmd);
  return {cmd, [f] { return run(*f); }};
}

}  // namespace swarmc_cli
