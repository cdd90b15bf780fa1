// swarmc_cli expand: a scenario file with its obstacle fields drawn, written
// as explicit [[obstacles]] (it simulates to the same bits as the original).
#include <memory>
#include <ostream>

#include "commands.hpp"
#include "common.hpp"
#include "swarmc/base/output_file.hpp"

namespace swarmc_cli {

Command add_expand_command(CLI::App& app) {
  struct Flags {
    std::string file;
    OutputFiles outputs;  // --out
    ScenarioEdits edits;
  };
  auto f = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand("expand", "write a scenario with its obstacle fields drawn as [[obstacles]]");
  cmd->add_option("FILE", f->file, "scenario TOML file")->required();
  f->outputs.add(*cmd, "--out", "the expanded scenario's TOML file")->required();
  f->edits.add_flags(*cmd);
  return {cmd, [f] {
            swarmc::Scenario expanded;
            try {
              f->outputs.check();
              expanded = f->edits.load(f->file).expanded();
            } catch (const std::exception& e) {
              return fail(kBadInputExit, e.what());
            }
            return guarded([&] {
              f->outputs.write("--out", [&](const std::string& path) {
                swarmc::write_file_atomically(path, "scenario", [&](std::ostream& out) { out << swarmc::to_toml(expanded); });
              });
              return f->outputs.status(0);
            });
          }};
}

}  // namespace swarmc_cli
