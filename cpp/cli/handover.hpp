// Commands that run in the Python package. Some flags need what only Python
// has (--scheduler: a Dask cluster). swarmc_cli still parses and validates
// the whole command line; then, instead of running, the command hands a
// normalised job (its own JSON: the scenario as TOML, the solver options, the
// output paths, ...; docs/architecture.md, "A command that runs in Python") to
// the package's runner, python -m swarmc.handover, which only runs it and
// prints and writes through the engine's own writers. A new such flag is one
// entry of python_flags() and its runner in python/swarmc/handover.py; a flag
// that only tunes the hand-over (--timeout) is one entry of handover_options().
#pragma once

#include <CLI/CLI.hpp>
#include <deque>
#include <nlohmann/json.hpp>
#include <string>

#include "common.hpp"
#include "outputs.hpp"
#include "swarmc/scenario/scenario.hpp"

namespace swarmc_cli {

// A flag that hands its command over: its name, value and help.
struct PythonFlag {
  const char* flag;
  const char* type_name;
  const char* help;
};
const std::vector<PythonFlag>& python_flags();

// A flag that only tunes a hand-over (a Python keyword of the runner's call,
// e.g. --timeout: optimize(..., timeout=)): refused without a python_flags()
// flag. Its name, value and help, its key in the job's "keywords", why it
// needs the hand-over (the refusal's reason), and its value from the flag's
// text (std::invalid_argument "FLAG = TEXT: ...").
struct HandoverOption {
  const char* flag;
  const char* type_name;
  const char* help;
  const char* keyword;
  const char* why;
  nlohmann::ordered_json (*parse)(const std::string& flag, const std::string& text);
};
const std::vector<HandoverOption>& handover_options();

class Handover {
 public:
  // Adds every python_flags() and handover_options() entry to cmd.
  void add_flags(CLI::App& cmd);
  bool given() const;
  // Before any work: a swarmc_cli built without Python refuses such a flag
  // (std::invalid_argument, exit 2), as do two of them at once, and a
  // handover_options() flag with a bad value or without one of them.
  void check() const;
  // A validated command's job: what every command hands over (its own
  // fields, e.g. optimize's "quiet", added by the command).
  static nlohmann::ordered_json job(const std::string& command, const std::string& file,
                                    const swarmc::Scenario& scenario, const SolverFlags& solver,
                                    const IntegerFlag& threads, const OutputFiles& outputs);
  // Hands the job over ("python": the flags given, and "keywords": the
  // handover_options() given, by keyword, added) and returns the
  // runner's exit code: the process becomes the runner, so this returns only
  // when that fails (exit 1, one line).
  int run(nlohmann::ordered_json job) const;

 private:
  struct Given {
    const PythonFlag* flag;
    std::string value;
    CLI::Option* option = nullptr;
  };
  struct GivenOption {
    const HandoverOption* option;
    std::string value;
    CLI::Option* cli = nullptr;
  };
  std::deque<Given> flags_;  // a deque: CLI11 holds each value's address
  std::deque<GivenOption> options_;
};

}  // namespace swarmc_cli
