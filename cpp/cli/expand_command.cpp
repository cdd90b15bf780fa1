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
    std::string file, out;
    ScenarioEdits edits;
  };
  auto f = std::make_shared<Flags>();
  CLI::App* cmd = app.add_subcommand("expand", "write a scenario with its obstacle fields drawn as [[obstacles]]");
  cmd->add_option("FILE", f->file, "scenario TOML file")->required();
  cmd->add_option("--out", f->out, "the expanded scenario's TOML file")->required();
  f->edits.add_flags(*cmd);
  return {cmd, [f] {
            swarmc::Scenario expanded;
            try {
              swarmc::check_output_path("--out", f->out);
              expanded = f->edits.load(f->file).expanded();
            } catch (const std::exception& e) {
              return fail(kBadInputExit, e.what());
            }
            return guarded([&] {
              swarmc::write_file_atomically(f->out, "scenario",
                                            [&](std::ostream& out) { out << swarmc::to_toml(expanded); });
              return 0;
            });
          }};
}

}  // namespace swarmc_cli
