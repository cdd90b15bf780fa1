// Handing a command to the Python package (handover.hpp).
#include "handover.hpp"

#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "common.hpp"

namespace swarmc_cli {

const std::vector<PythonFlag>& python_flags() {
  static const std::vector<PythonFlag> flags = {
      {"--scheduler", "ADDRESS",
       "run on the Dask cluster of the scheduler at ADDRESS (e.g. tcp://host:8786), through the swarmc Python "
       "package: the same flags, summary, JSON and exit codes"},
  };
  return flags;
}

namespace {

// A positive, finite number of seconds, the whole text (Python's checked_timeout).
nlohmann::ordered_json seconds(const std::string& flag, const std::string& text) {
  const char* end = text.data() + text.size();
  double v = 0;
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end || !std::isfinite(v) || !(v > 0))
    throw std::invalid_argument(flag + " = " + text + ": expected a positive number of seconds");
  return v;
}

}  // namespace

const std::vector<HandoverOption>& handover_options() {
  static const std::vector<HandoverOption> options = {
      {"--timeout", "SECONDS",
       "with --scheduler: seconds to wait for each chunk in turn (default: no limit), Python's timeout=; past "
       "it the run stops with exit 1 (optimize: the best so far in --json)",
       "timeout", "a local run has no chunks to wait for", seconds},
  };
  return options;
}

void Handover::add_flags(CLI::App& cmd) {
  for (const PythonFlag& f : python_flags()) {
    Given& g = flags_.emplace_back();
    g.flag = &f;
    g.option = cmd.add_option(f.flag, g.value, f.help)->type_name(f.type_name);
  }
  for (const HandoverOption& o : handover_options()) {
    GivenOption& g = options_.emplace_back();
    g.option = &o;
    g.cli = cmd.add_option(o.flag, g.value, o.help)->type_name(o.type_name);
  }
}

bool Handover::given() const {
  for (const Given& g : flags_)
    if (g.option->count() > 0) return true;
  return false;
}

void Handover::check() const {
  const Given* first = nullptr;
  for (const Given& g : flags_) {
    if (g.option->count() == 0) continue;
#ifndef SWARMC_PYTHON
    throw std::invalid_argument(std::string(g.flag->flag) + " = " + g.value +
                                ": this swarmc_cli was built without Python; install the swarmc package "
                                "(pip install 'swarmc[dask]') and use its swarmc_cli");
#endif
    if (first != nullptr)
      throw std::invalid_argument(std::string(g.flag->flag) + " = " + g.value + ": not with " + first->flag->flag);
    first = &g;
  }
  for (const GivenOption& o : options_) {
    if (o.cli->count() == 0) continue;
    o.option->parse(o.option->flag, o.value);
    if (first == nullptr) {
      std::string with;
      for (const PythonFlag& f : python_flags()) with += (with.empty() ? "" : " or ") + std::string(f.flag);
      throw std::invalid_argument(std::string(o.option->flag) + " = " + o.value + ": only with " + with + " (" +
                                  o.option->why + ")");
    }
  }
}

nlohmann::ordered_json Handover::job(const std::string& command, const std::string& file,
                                    const swarmc::Scenario& scenario, const SolverFlags& solver,
                                    const IntegerFlag& threads, const OutputFiles& outputs) {
  return {{"command", command},
          {"file", file},
          {"scenario", swarmc::to_toml(scenario)},
          {"solver", solver.json()},
          {"threads", threads.value ? nlohmann::ordered_json(*threads.value) : nlohmann::ordered_json()},
          {"outputs", outputs.json()}};
}

int Handover::run(nlohmann::ordered_json job) const {
  nlohmann::ordered_json python = nlohmann::ordered_json::object();
  for (const Given& g : flags_)
    if (g.option->count() > 0) python[g.flag->flag] = g.value;
  job["python"] = python;
  nlohmann::ordered_json keywords = nlohmann::ordered_json::object();
  for (const GivenOption& o : options_)
    if (o.cli->count() > 0) keywords[o.option->keyword] = o.option->parse(o.option->flag, o.value);
  job["keywords"] = keywords;
#ifdef SWARMC_PYTHON
  // The job goes on the runner's stdin through an unnamed temporary file: no
  // size limit as a pipe has, and nothing left behind whatever happens.
  std::FILE* file = std::tmpfile();
  const std::string text = job.dump() + "\n";
  if (file == nullptr || std::fwrite(text.data(), 1, text.size(), file) != text.size() || std::fflush(file) != 0 ||
      lseek(fileno(file), 0, SEEK_SET) != 0 || dup2(fileno(file), STDIN_FILENO) < 0)
    return fail(kFailedExit, "cannot hand the command to Python: " + std::string(std::strerror(errno)));
  const std::string python_exe = SWARMC_PYTHON;
  std::vector<char*> args = {const_cast<char*>(python_exe.c_str()), const_cast<char*>("-m"),
                             const_cast<char*>("swarmc.handover"), nullptr};
  std::fflush(stdout);
  execv(python_exe.c_str(), args.data());
  return fail(kFailedExit, "cannot run " + python_exe + ": " + std::strerror(errno));
#else
  return fail(kBadInputExit, "this swarmc_cli was built without Python");  // check() refused it already
#endif
}

}  // namespace swarmc_cli
