// What every swarmc_cli command shares: the exit codes and the one-line
// error, Ctrl-C handling, the scenario file with --set/--bounds edits, the
// integration flags.
#pragma once

#include <CLI/CLI.hpp>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "swarmc/scenario/scenario.hpp"
#include "swarmc/simulate/simulate.hpp"
#include "swarmc/scenario/solver_options.hpp"

namespace swarmc_cli {

// Exit codes: bad input 2, a failed run 1, Ctrl-C/SIGTERM 130.
constexpr int kBadInputExit = 2;
constexpr int kFailedExit = 1;
constexpr int kInterruptedExit = 130;

// Ctrl-C and SIGTERM only raise a flag: a command stops at its next check and
// writes what it has; no output file is left half-written. Every batch of
// simulations asks the flag (set_batch_interrupt) and stops with
// SimulationInterrupted.
void install_signal_handlers();
bool interrupted();

// Prints "swarmc_cli: error: MESSAGE" as one line on stderr; returns code.
int fail(int code, const std::string& message);
// Runs a command's body, mapping what it throws to an exit code and one line:
// invalid input (std::invalid_argument) 2, an interruption 130, anything else 1.
int guarded(const std::function<int()>& body);

// The one parser of an integer flag's text (CLI11's own clamps at 64 bits and
// reads 010 as octal): the whole text in base 10, within [lo, hi]; else
// std::invalid_argument "FLAG = TEXT: expected an integer", "FLAG = TEXT:
// must be in [LO, HI]" or (no bounds given) "FLAG = TEXT: out of range ...",
// the text as typed.
constexpr std::int64_t kIntegerMin = std::numeric_limits<std::int64_t>::min();
constexpr std::int64_t kIntegerMax = std::numeric_limits<std::int64_t>::max();
std::int64_t parse_integer(const std::string& flag, const std::string& text, std::int64_t lo = kIntegerMin,
                           std::int64_t hi = kIntegerMax);

// An integer flag read by parse_integer; a bad value fails the command line
// (exit 2, one line). `text` keeps what was typed, for later checks' messages.
struct IntegerFlag {
  std::optional<std::int64_t> value;
  std::string flag, text;
  void add(CLI::App& cmd, const std::string& name, const std::string& help, std::int64_t lo = kIntegerMin,
           std::int64_t hi = kIntegerMax);
};

// The scenario file with the command line's edits: --set assignments in
// order, then --bounds replacing [optimizer.bounds]. They edit the parsed
// TOML, so the scenario's checks and messages are the file's.
struct ScenarioEdits {
  std::vector<std::string> settings, bounds;

  void add_flags(CLI::App& cmd);         // --set
  void add_bounds_flag(CLI::App& cmd);   // --bounds
  swarmc::Scenario load(const std::string& file) const;
};

// The integration flags, declared once for every command that takes them:
// --max-steps always, --outputs and the method flags (--integrator
// --linear-solver --rtol --atol --pair-search --pair-tolerance
// --obstacle-search --obstacle-tolerance) where `which` asks for them. A flag
// a command does not take keeps SolverOptions' default.
struct SolverFlags {
  enum Which : unsigned { kMaxSteps = 0, kOutputs = 1, kMethod = 2, kAll = kOutputs | kMethod };

  IntegerFlag outputs, max_steps;
  std::string integrator = "auto", linear_solver = "auto", pair_search = "auto", obstacle_search = "auto";
  std::optional<double> rtol, atol, pair_tolerance, obstacle_tolerance;

  void add(CLI::App& cmd, unsigned which);
  // The flags' values onto o; a bad choice throws std::invalid_argument
  // ("integrator = \"x\": expected ..."), as the engine's parsers do.
  void apply(swarmc::SolverOptions& o) const;
  // The flags given, as the Python keywords of the same names (a job's
  // "solver", handover.hpp); a flag not given is left out: the default.
  nlohmann::ordered_json json() const;
};

}  // namespace swarmc_cli
