// Checkpoints of an optimisation: the optimiser's whole state
// (Optimizer::save_state) in a JSON file with a fingerprint of the run that
// made it, written atomically after every generation, so that a run killed
// at any moment resumes from its last complete generation and ends with the
// same result and history, bit for bit (the wall-time fields excepted).
//
// JSON has no inf or NaN and its decimal numbers need care to round-trip, so
// every double is a string: finite values as hexadecimal floats (exact,
// locale-free), "inf", "-inf", and NaN as "nan:" and its 64 bits in hex.
#pragma once

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "swarmc/analysis/evaluate.hpp"
#include "swarmc/optimize/optimizer.hpp"

namespace swarmc {

// A checkpoint that cannot be used: corrupt, truncated, made for another
// run, or not matching the optimiser. Bad input (the CLI exits with 2).
class CheckpointError : public std::invalid_argument {
 public:
  // A damaged file's bytes may reach `why` (a parser's "last read"): whatever
  // is not UTF-8 is shown as \xNN, so that Python can decode the message.
  explicit CheckpointError(const std::string& why);
};

// The largest checkpoint read or written, as for scenario files: loading
// holds the parsed state, several times the text, in memory. A run's state
// grows by about 220 bytes a simulated candidate (7 parameters) and 400 a
// generation, so this is about a million simulations.
constexpr std::uintmax_t kMaxCheckpointBytes = std::uintmax_t{256} << 20;  // 256 MiB
// Nesting deeper than any state's (a hostile file's [[[[...]]]] is refused
// before it is parsed: the parsed value would be dumped recursively).
constexpr int kMaxCheckpointDepth = 64;

// The exact encodings (round-trip bit for bit). The readers throw
// CheckpointError naming `what` for anything the writers would not give.
nlohmann::json exact_json(double x);
nlohmann::json exact_json(const std::vector<double>& xs);
double exact_double(const nlohmann::json& j, const std::string& what);
// `size` values, unless size is kAnySize.
constexpr std::size_t kAnySize = static_cast<std::size_t>(-1);
std::vector<double> exact_doubles(const nlohmann::json& j, const std::string& what, std::size_t size = kAnySize);
// Points of `dimension` parameters each.
nlohmann::json exact_json(const std::vector<std::vector<double>>& points);
std::vector<std::vector<double>> exact_points(const nlohmann::json& j, const std::string& what, std::size_t dimension);
nlohmann::json candidate_json(const Candidate& c);
// A candidate of `dimension` parameters (an empty x too when allow_empty: the incumbent before any).
Candidate candidate_from_json(const nlohmann::json& j, const std::string& what, std::size_t dimension,
                              bool allow_empty = false);
std::vector<Candidate> candidates_from_json(const nlohmann::json& j, const std::string& what, std::size_t dimension);
nlohmann::json candidates_json(const std::vector<Candidate>& cs);
// Throws CheckpointError("the state is corrupt: WHAT") unless ok.
void expect_state(bool ok, const std::string& what);
// j[key], an integer >= 0 (else CheckpointError).
long state_count(const nlohmann::json& j, const char* key);

// What a run's results depend on, each as the exact text it compares by:
// swarmc's version, the method, the seed, the method's resolved options, the
// integration settings that change results (tolerances, integrator, linear
// solver, pair search, step budget) and the scenario as TOML.
nlohmann::ordered_json run_fingerprint(const Optimizer& optimizer, const Problem& problem);

// A checkpoint file for one run.
class Checkpoint {
 public:
  // Checks `path` as an output ("KEY = PATH: why", std::invalid_argument),
  // before any work; `key` names it in messages ("checkpoint", "--checkpoint").
  Checkpoint(std::string path, const Optimizer& optimizer, const Problem& problem,
             const std::string& key = "checkpoint");

  // When the file exists: checks it and restores the optimiser from it
  // (throws CheckpointError "checkpoint PATH: why", the optimiser unchanged,
  // when it is corrupt or made for another run); returns whether it did.
  bool resume(Optimizer& optimizer);
  // The generations the resumed checkpoint held (0 if nothing was resumed).
  long resumed_generations() const { return resumed_generations_; }
  // The first failed simulation's message the resumed checkpoint held ("" if none).
  const std::string& first_failure() const { return first_failure_; }

  // The optimiser's state now, written atomically (the old file or the new, whole).
  void write(const Optimizer& optimizer, const std::string& first_failure) const;

  const std::string& path() const { return path_; }

 private:
  [[noreturn]] void refuse(const std::string& why) const;  // "checkpoint PATH: why"
  // Throw CheckpointError(why) or nlohmann's exceptions; resume() adds the path.
  void restore(const std::string& text, Optimizer& optimizer);
  void check_fingerprint(const nlohmann::json& stored) const;

  std::string path_;
  nlohmann::ordered_json fingerprint_;
  std::string first_failure_;
  long resumed_generations_ = 0;
};

}  // namespace swarmc
