// swarmc_cli ensemble: samples of a scenario's [uncertainty] simulated and
// summarised (docs/model.md#model-uncertainty), or one sample exported as a scenario file.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "handover.hpp"
#include "swarmc/analysis/ensemble.hpp"
#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/scenario/uncertainty.hpp"

namespace swarmc_cli {
namespace {

struct EnsembleFlags {
  std::string file;
  OutputFiles outputs;  // --json, --out
  IntegerFlag samples, seed, export_sample, threads;
  ScenarioEdits edits;
  SolverFlags solver;
  Handover handover;
};

int run(EnsembleFlags& f) {
  swarmc::Scenario scenario;
  swarmc::SolverOptions options;
  try {
    f.handover.check();
    f.outputs.check();
    const bool exporting = f.export_sample.value.has_value();
    if (exporting && !f.outputs.given("--out")) throw std::invalid_argument("--export-sample needs --out SAMPLE.toml");
    if (f.outputs.given("--out") && !exporting) throw std::invalid_argument("--out needs --export-sample S");
    if (exporting && f.outputs.given("--json"))
      throw std::invalid_argument("--json = " + f.outputs.path("--json") + ": --export-sample writes no ensemble");
    scenario = f.edits.load(f.file);
    if (!scenario.uncertainty) throw swarmc::ScenarioError(f.file + ": no [uncertainty] table to sample");
    if (f.samples.value) scenario.uncertainty->samples = *f.samples.value;
    if (f.seed.value) scenario.uncertainty->seed = *f.seed.value;
    scenario.validate();
    // A sample of the ensemble, as Python's EnsembleResult.scenario(s) takes it.
    if (exporting) parse_integer(f.export_sample.flag, f.export_sample.text, 0, scenario.uncertainty->samples - 1);
    f.solver.apply(options);
    swarmc::validate(options, scenario);
  } catch (const std::exception& e) {
    return fail(kBadInputExit, e.what());
  }
  // An exported sample is drawn here, wherever the ensemble would run; the job's scenario holds the samples and seed.
  if (f.handover.given() && !f.export_sample.value)
    return f.handover.run(Handover::job("ensemble", f.file, scenario, f.solver, f.threads, f.outputs));
  return guarded([&] {
    if (f.export_sample.value) {
      const swarmc::Scenario sample = swarmc::sample_scenario(scenario, *f.export_sample.value);
      f.outputs.write("--out", [&](const std::string& path) {
        swarmc::write_file_atomically(path, "scenario", [&](std::ostream& out) { out << swarmc::to_toml(sample); });
      });
      return f.outputs.status(0);
    }
    const swarmc::EnsembleProgress stop_on_interrupt = [](std::int64_t, std::int64_t) {
      if (interrupted()) throw swarmc::SimulationInterrupted("interrupted");
    };
    const swarmc::EnsembleResult e = swarmc::run_ensemble(scenario, std::nullopt, std::nullopt, {}, options,
                                                          static_cast<int>(f.threads.value.value_or(0)),
                                                          stop_on_interrupt);
    f.outputs.write("--json", [&](const std::string& path) { swarmc::write_json(swarmc::ensemble_json(e), path); });
    std::fputs(swarmc::ensemble_summary(e).c_str(), stdout);
    return f.outputs.status(0);
  });
}

}  // namespace

Command add_ensemble_command(CLI::App& app) {
  auto f = std::make_shared<EnsembleFlags>();
  CLI::App* cmd = app.add_subcommand("ensemble", "simulate samples of the scenario's [uncertainty] and summarise");
  cmd->add_option("FILE", f->file, "scenario TOML file with an [uncertainty] table")->required();
  f->edits.add_flags(*cmd);
  // Their ranges are the scenario's checks (uncertainty.samples, uncertainty.seed), as on a cluster.
  f->samples.add(*cmd, "--samples", "ensemble size (default: uncertainty.samples)");
  f->seed.add(*cmd, "--seed", "ensemble seed (default: uncertainty.seed)");
  f->threads.add(*cmd, "--threads", "OpenMP threads (default: OMP_NUM_THREADS)", 1, swarmc::kMaxThreads);
  f->solver.add(*cmd, SolverFlags::kMethod);  // no --outputs: a sample keeps no trajectory
  f->outputs.add(*cmd, "--json", "write the ensemble (per-sample arrays, statistics, provenance) here");
  f->export_sample.add(*cmd, "--export-sample", "write sample S as a scenario file (with --out) instead", 0);
  f->outputs.add(*cmd, "--out", "where --export-sample writes");
  f->handover.add_flags(*cmd);
  return {cmd, [f] { return run(*f); }};
}

}  // namespace swarmc_cli
