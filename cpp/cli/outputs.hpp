// A command's output files, listed once: each declared with its flag, all of
// them checked before the work (given empty, not writable, a directory, or
// the same file as another -> std::invalid_argument, exit 2), and each written
// on its own after it: one that fails is reported on its line (exit 1) and
// the others are still written.
#pragma once

#include <limits.h>
#include <stdlib.h>
#include <sys/stat.h>

#include <CLI/CLI.hpp>
#include <deque>
#include <exception>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "common.hpp"
#include "swarmc/base/output_file.hpp"

namespace swarmc_cli {

class OutputFiles {
 public:
  // Adds `flag` PATH to cmd (no -- flag of a command is declared twice).
  CLI::Option* add(CLI::App& cmd, const std::string& flag, const std::string& help) {
    Entry& e = entries_.emplace_back();
    e.flag = flag;
    e.option = cmd.add_option(flag, e.path, help)->type_name("PATH");
    return e.option;
  }

  // Whether the flag was given (an empty path too: check() refuses it).
  bool given(const std::string& flag) const { return entry(flag).option->count() > 0; }
  const std::string& path(const std::string& flag) const { return entry(flag).path; }

  // Every given output, in declaration order: writable (check_output_path,
  // which refuses an empty path), then not the same file as an earlier one.
  void check() const {
    for (std::size_t k = 0; k < entries_.size(); ++k) {
      const Entry& e = entries_[k];
      if (e.option->count() == 0) continue;
      swarmc::check_output_path(e.flag, e.path);
      const std::string id = identity(e.path);
      if (id.empty()) continue;
      for (std::size_t j = 0; j < k; ++j)
        if (entries_[j].option->count() > 0 && identity(entries_[j].path) == id)
          throw std::invalid_argument(e.flag + " = " + e.path + ": the same file as " + entries_[j].flag + " = " +
                                      entries_[j].path + " (one would overwrite the other)");
    }
  }

  // After the work: writes the flag's output when it was given; a failure is
  // printed as its one line and remembered, so that the others still get written.
  void write(const std::string& flag, const std::function<void(const std::string& path)>& write_to) {
    if (!given(flag)) return;
    try {
      write_to(path(flag));
    } catch (const std::exception& e) {
      fail(kFailedExit, e.what());
      failed_ = true;
    }
  }

  // The given outputs, flag -> path (a job's "outputs", handover.hpp).
  nlohmann::ordered_json json() const {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (const Entry& e : entries_)
      if (e.option->count() > 0) j[e.flag] = e.path;
    return j;
  }

  // The work's own exit code when it is not 0 (an interruption), else kFailedExit once a write failed.
  int status(int code) const { return code == 0 && failed_ ? kFailedExit : code; }

 private:
  struct Entry {
    std::string flag, path;
    CLI::Option* option = nullptr;
  };

  const Entry& entry(const std::string& flag) const {
    for (const Entry& e : entries_)
      if (e.flag == flag) return e;
    throw std::logic_error("OutputFiles: no output " + flag);
  }

  // What a path writes to, the same for two spellings of one file: an
  // existing regular file's device and inode, or a new file's real directory
  // and name. Empty for a device or a pipe (streamed to: two outputs may share one).
  static std::string identity(const std::string& path) {
    struct stat st;
    if (stat(path.c_str(), &st) == 0) {
      if (!S_ISREG(st.st_mode)) return "";
      return "inode " + std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino);
    }
    const std::size_t slash = path.find_last_of('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    char real[PATH_MAX];
    const std::string name = slash == std::string::npos ? path : path.substr(slash + 1);
    return realpath(dir.c_str(), real) != nullptr ? std::string(real) + "/" + name : path;
  }

  std::deque<Entry> entries_;  // a deque: CLI11 holds each path's address
  bool failed_ = false;
};

}  // namespace swarmc_cli
