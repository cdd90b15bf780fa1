// swarmc_cli gradient: the exact gradients of one scenario's fuel and
// constraints (swarmc/sensitivity.hpp), as a table or JSON.
#include <cstdio>
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "common.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/io/report.hpp"
#include "swarmc/analysis/sensitivity.hpp"

namespace swarmc_cli {
namespace {

// The observables' derivatives by name: the rows of the table and of the JSON.
struct Row {
  const char* name;
  const std::vector<double>* values;  // empty: nothing to measure
};

std::vector<Row> rows(const swarmc::SensitivityResult& r) {
  std::vector<Row> out = {{"total_fuel", &r.gradient}};
  for (const swarmc::ObservableInfo& info : swarmc::observable_table())
    if (info.differentiable) out.push_back({info.name, &r.gradient_of(info.name)});
  return out;
}

nlohmann::ordered_json by_name(const swarmc::SensitivityResult& r, const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  nlohmann::ordered_json out = nlohmann::ordered_json::object();
  for (std::size_t k = 0; k < r.wrt.size(); ++k) out[r.wrt[k]] = values[k];
  return out;
}

nlohmann::ordered_json gradient_json(const swarmc::SensitivityResult& r, const swarmc::Scenario& scenario,
                                     const swarmc::SolverOptions& options) {
  nlohmann::ordered_json constraints = nlohmann::ordered_json::object();
  for (const Row& row : rows(r))
    if (row.values != &r.gradient) constraints[row.name] = by_name(r, *row.values);
  return {{"wrt", r.wrt},
          {"total_fuel", r.total_fuel},
          {"gradient", by_name(r, r.gradient)},
          {"constraint_gradients", constraints},
          {"seconds", r.seconds},
          {"simulation", swarmc::simulation_json(r.result, scenario, options)}};
}

void print_table(const swarmc::SensitivityResult& r) {
  std::printf("%-18s", "d / d");
  for (const std::string& name : r.wrt) std::printf(" %16s", name.c_str());
  std::printf("\n");
  for (const Row& row : rows(r)) {
    std::printf("%-18s", row.name);
    for (std::size_t k = 0; k < r.wrt.size(); ++k)
      if (row.values->empty())
        std::printf(" %16s", "-");
      else
        std::printf(" %16.9g", (*row.values)[k]);
    std::printf("\n");
  }
  std::printf("total fuel %.10g, %.3g s\n", r.total_fuel, r.seconds);
}

}  // namespace

Command add_gradient_command(CLI::App& app) {
  struct Flags {
    std::string file;
    OutputFiles outputs;  // --json
    std::vector<std::string> wrt;
    ScenarioEdits edits;
    SolverFlags solver;
  };
  auto f = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand("gradient", "exact gradients of the fuel and the constraints (sensitivities)");
  cmd->add_option("FILE", f->file, "scenario TOML file")->required();
  f->edits.add_flags(*cmd);
  f->solver.add(*cmd, SolverFlags::kAll);
  cmd->add_option("--wrt", f->wrt, "parameters, comma-separated (default: the scenario's free parameters)")
      ->delimiter(',');
  f->outputs.add(*cmd, "--json", "write the gradients and the run's summary as JSON to this file");
  return {cmd, [f] {
            swarmc::SolverOptions options;
            swarmc::Scenario scenario;
            std::vector<std::string> wrt;
            try {
              f->solver.apply(options);
              f->outputs.check();
              scenario = f->edits.load(f->file);
              swarmc::validate(options, scenario);
              wrt = f->wrt.empty() ? swarmc::free_parameters(scenario) : f->wrt;
              swarmc::check_sensitivity_parameters(wrt);
            } catch (const std::exception& e) {
              return fail(kBadInputExit, e.what());
            }
            return guarded([&] {
              options.interrupted = interrupted;
              const swarmc::SensitivityResult r = swarmc::sensitivity(scenario, wrt, options);
              if (interrupted()) return fail(kInterruptedExit, "interrupted");
              f->outputs.write("--json", [&](const std::string& path) {
                swarmc::write_json(gradient_json(r, scenario, options), path);
              });
              print_table(r);
              return f->outputs.status(0);
            });
          }};
}

}  // namespace swarmc_cli
