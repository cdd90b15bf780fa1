// The exact JSON encodings of checkpoint.hpp and the base class's part of an
// optimiser's state (Optimizer::save_state / restore_state).
//
// A checkpoint of a long run holds hundreds of thousands of values: the
// readers build a value's name (for a message) only when it is refused.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <optional>
#include <string_view>

#include "swarmc/optimize/checkpoint.hpp"

namespace swarmc {

namespace {

[[noreturn]] void corrupt(const std::string& what) { throw CheckpointError("the state is corrupt: " + what); }

[[noreturn]] void bad_value(const std::string& what, const nlohmann::json& j) {
  corrupt(what + " = " + abbreviated(j.dump(), 40) +
          ": expected an exact double (a hexadecimal float, \"inf\", \"-inf\" or \"nan:BITS\")");
}

const nlohmann::json& field(const nlohmann::json& j, const char* key) {
  if (j.is_object())
    if (const auto it = j.find(key); it != j.end()) return *it;
  corrupt(std::string("no \"") + key + "\"");
}

template <class T>
T typed(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = field(j, key);
  if constexpr (std::is_same_v<T, bool>) {
    if (!v.is_boolean()) corrupt(std::string(key) + ": expected true or false");
  } else if constexpr (std::is_same_v<T, std::string>) {
    if (!v.is_string()) corrupt(std::string(key) + ": expected a string");
  } else if (!v.is_number_integer()) {
    corrupt(std::string(key) + ": expected an integer");
  }
  return v.get<T>();
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The double j spells as the writer does, or none.
std::optional<double> spelled(const nlohmann::json& j) {
  if (!j.is_string()) return std::nullopt;
  const std::string& s = j.get_ref<const std::string&>();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  double x = 0;
  const char* end = s.data() + s.size();
  if (s.size() == 20 && s.compare(0, 4, "nan:") == 0) {
    std::uint64_t bits = 0;
    const auto [ptr, ec] = std::from_chars(s.data() + 4, end, bits, 16);
    if (ec != std::errc() || ptr != end) return std::nullopt;
    std::memcpy(&x, &bits, sizeof x);
    return std::isnan(x) ? std::optional<double>(x) : std::nullopt;
  }
  const auto [ptr, ec] = std::from_chars(s.data(), end, x, std::chars_format::hex);
  if (ec != std::errc() || ptr != end || !std::isfinite(x)) return std::nullopt;
  // Only the writer's own spelling: a finite value in its canonical form.
  char canonical[64];
  const auto written = std::to_chars(canonical, canonical + sizeof canonical, x, std::chars_format::hex);
  if (std::string_view(canonical, static_cast<std::size_t>(written.ptr - canonical)) != s) return std::nullopt;
  return x;
}

// The readers with the value's name as a callable (called only for a message).
template <class Name>
double exact_at(const nlohmann::json& j, const Name& name) {
  if (const std::optional<double> x = spelled(j)) return *x;
  bad_value(name(), j);
}

template <class Name>
std::vector<double> doubles_at(const nlohmann::json& j, const Name& name, std::size_t size) {
  if (!j.is_array()) corrupt(name() + ": expected an array");
  if (size != kAnySize && j.size() != size)
    corrupt(name() + ": " + std::to_string(j.size()) + " values, expected " + std::to_string(size));
  std::vector<double> out;
  out.reserve(j.size());
  for (std::size_t k = 0; k < j.size(); ++k)
    out.push_back(exact_at(j[k], [&] { return name() + "[" + std::to_string(k) + "]"; }));
  return out;
}

template <class Name>
Candidate candidate_at(const nlohmann::json& j, const Name& name, std::size_t dimension, bool allow_empty) {
  Candidate c;
  c.x = doubles_at(field(j, "x"), [&] { return name() + ".x"; }, kAnySize);
  if (!(c.x.size() == dimension || (allow_empty && c.x.empty())))
    corrupt(name() + ".x: " + std::to_string(c.x.size()) + " values, expected " + std::to_string(dimension));
  c.fitness = exact_at(field(j, "fitness"), [&] { return name() + ".fitness"; });
  c.violation = exact_at(field(j, "violation"), [&] { return name() + ".violation"; });
  if (c.violation < 0.0) corrupt(name() + ".violation: must not be negative");
  return c;
}

nlohmann::json record_json(const GenerationRecord& g) {
  return {{"generation", g.generation}, {"candidates", g.candidates}, {"evaluations", g.evaluations},
          {"best", exact_json(g.best)}, {"best_violation", exact_json(g.best_violation)},
          {"best_x", exact_json(g.best_x)}, {"mean", exact_json(g.mean)}, {"worst", exact_json(g.worst)},
          {"feasible", g.feasible}, {"failed", g.failed}, {"seconds", exact_json(g.seconds)}};
}

GenerationRecord record_from_json(const nlohmann::json& j, std::size_t index, std::size_t dimension) {
  const auto name = [index](const char* key) {
    return [index, key] { return "history[" + std::to_string(index) + "]." + key; };
  };
  GenerationRecord g;
  g.generation = state_count(j, "generation");
  g.candidates = state_count(j, "candidates");
  g.evaluations = state_count(j, "evaluations");
  g.best = exact_at(field(j, "best"), name("best"));
  g.best_violation = exact_at(field(j, "best_violation"), name("best_violation"));
  g.best_x = doubles_at(field(j, "best_x"), name("best_x"), kAnySize);
  if (!g.best_x.empty() && g.best_x.size() != dimension) corrupt(name("best_x")() + ": wrong size");
  g.mean = exact_at(field(j, "mean"), name("mean"));
  g.worst = exact_at(field(j, "worst"), name("worst"));
  g.feasible = state_count(j, "feasible");
  g.failed = state_count(j, "failed");
  g.seconds = exact_at(field(j, "seconds"), name("seconds"));
  return g;
}

}  // namespace

void expect_state(bool ok, const std::string& what) {
  if (!ok) corrupt(what);
}

long state_count(const nlohmann::json& j, const char* key) {
  const long n = typed<long>(j, key);
  if (n < 0) corrupt(std::string(key) + " = " + std::to_string(n) + ": must not be negative");
  return n;
}

nlohmann::json exact_json(const std::vector<std::vector<double>>& points) {
  nlohmann::json out = nlohmann::json::array();
  for (const std::vector<double>& x : points) out.push_back(exact_json(x));
  return out;
}

std::vector<std::vector<double>> exact_points(const nlohmann::json& j, const std::string& what,
                                              std::size_t dimension) {
  expect_state(j.is_array(), what + ": expected an array");
  std::vector<std::vector<double>> out;
  out.reserve(j.size());
  for (std::size_t k = 0; k < j.size(); ++k)
    out.push_back(doubles_at(j[k], [&] { return what + "[" + std::to_string(k) + "]"; }, dimension));
  return out;
}

nlohmann::json exact_json(double x) {
  if (std::isnan(x)) {
    std::uint64_t bits;
    std::memcpy(&bits, &x, sizeof bits);
    char hex[17];
    const auto r = std::to_chars(hex, hex + 16, bits, 16);
    return "nan:" + std::string(16 - static_cast<std::size_t>(r.ptr - hex), '0') + std::string(hex, r.ptr);
  }
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x, std::chars_format::hex);
  return std::string(buf, r.ptr);
}

nlohmann::json exact_json(const std::vector<double>& xs) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : xs) out.push_back(exact_json(x));
  return out;
}

double exact_double(const nlohmann::json& j, const std::string& what) {
  return exact_at(j, [&] { return what; });
}

std::vector<double> exact_doubles(const nlohmann::json& j, const std::string& what, std::size_t size) {
  return doubles_at(j, [&] { return what; }, size);
}

nlohmann::json candidate_json(const Candidate& c) {
  return {{"x", exact_json(c.x)}, {"fitness", exact_json(c.fitness)}, {"violation", exact_json(c.violation)}};
}

Candidate candidate_from_json(const nlohmann::json& j, const std::string& what, std::size_t dimension,
                              bool allow_empty) {
  return candidate_at(j, [&] { return what; }, dimension, allow_empty);
}

nlohmann::json candidates_json(const std::vector<Candidate>& cs) {
  nlohmann::json out = nlohmann::json::array();
  for (const Candidate& c : cs) out.push_back(candidate_json(c));
  return out;
}

std::vector<Candidate> candidates_from_json(const nlohmann::json& j, const std::string& what, std::size_t dimension) {
  expect_state(j.is_array(), what + ": expected an array");
  std::vector<Candidate> out;
  out.reserve(j.size());
  for (std::size_t k = 0; k < j.size(); ++k)
    out.push_back(candidate_at(j[k], [&] { return what + "[" + std::to_string(k) + "]"; }, dimension, false));
  return out;
}

nlohmann::json Optimizer::save_state() const {
  nlohmann::json seen = nlohmann::json::array();
  for (const auto& entry : seen_) seen.push_back(candidate_json(entry.second));
  nlohmann::json history = nlohmann::json::array();
  for (const GenerationRecord& g : history_) history.push_back(record_json(g));
  nlohmann::json state = {{"method", name()},
          {"random", rng_.state()},
          {"evaluations", evaluations_},
          {"failures", failures_},
          {"done", done_},
          {"converged", converged_},
          {"started", started_},
          {"handed_out", handed_out_},
          {"message", message_},
          {"best", candidate_json(best_)},
          {"generation", exact_json(generation_)},
          {"pending", exact_json(pending_)},
          {"seen", seen},
          {"history", history},
          {"method_state", method_->save_state()}};
  // Only methods that want gradients write these: other methods' states stay as they were.
  if (resimulated_ > 0) state["resimulated"] = resimulated_;
  if (!sensitivity_only_.empty())
    state["sensitivity_only"] = exact_json(std::vector<std::vector<double>>(sensitivity_only_.begin(), sensitivity_only_.end()));
  if (wants_gradients()) state["wants_gradients"] = true;
  return state;
}

namespace {

// What a state of a real run holds together, beyond each part's own form: a
// state edited (its file's checksum recomputed) so that it would resume into
// another run than the one that wrote it is refused. `per_candidate`: the
// simulations a candidate costs (a robust candidate's training samples).
void check_whole(long per_candidate, long evaluations, long failures, long resimulated, bool done, bool converged,
                 bool started, const std::string& message, const Candidate& best,
                 const std::vector<std::vector<double>>& pending, const std::map<std::vector<double>, Candidate>& seen,
                 const std::set<std::vector<double>>& sensitivity_only, const std::vector<GenerationRecord>& history) {
  if (evaluations % per_candidate != 0 || failures % per_candidate != 0)
    corrupt("evaluations, failures: not whole candidates of " + std::to_string(per_candidate) + " simulations");
  if (static_cast<long>(seen.size()) + resimulated != evaluations / per_candidate)
    corrupt("seen: one entry per simulated candidate expected (" + std::to_string(seen.size()) + " for " +
            std::to_string(evaluations / per_candidate) + ")");
  long failed = 0, told = 0;
  for (std::size_t g = 0; g < history.size(); ++g) {
    const GenerationRecord& r = history[g];
    const std::string at = "history[" + std::to_string(g) + "]";
    if (r.generation != static_cast<long>(g)) corrupt(at + ".generation = " + std::to_string(r.generation));
    if (r.evaluations < told) corrupt(at + ".evaluations: fewer than the generation before");
    if (r.candidates < 1 || r.feasible > r.candidates) corrupt(at + ": no candidates, or more feasible than there are");
    told = r.evaluations;
    failed += r.failed;
  }
  if (told != evaluations)
    corrupt("history: its last generation counts " + std::to_string(told) + " simulations, the state " +
            std::to_string(evaluations));
  if (failed != failures) corrupt("failures = " + std::to_string(failures) + ", the history's " + std::to_string(failed));
  if (!started && !history.empty()) corrupt("started = false after " + std::to_string(history.size()) + " generations");
  // prepare_generation() leaves a batch to simulate unless the run has ended; finish() clears it.
  if (started && !done && pending.empty()) corrupt("pending: empty while the run goes on");
  if (done && !pending.empty()) corrupt("pending: a batch left in a finished run");
  // finish() is the one way to end a run, and it says why.
  if (!done && (converged || message != "running")) corrupt("done = false with the message of an ended run");
  if (done && message == "running") corrupt("done = true with the message of a running one");
  if (history.empty()) {
    if (!best.x.empty()) corrupt("best: an incumbent before any generation");
    return;
  }
  // The incumbent: the last record's, a plain simulation's, and the best of all by the feasibility rules
  // (none while every candidate is known only from a sensitivity run).
  const GenerationRecord& last = history.back();
  if (last.best_x != best.x || !same_bits(last.best, best.fitness) || !same_bits(last.best_violation, best.violation))
    corrupt("best: not the last generation's incumbent");
  const auto entry = seen.find(best.x);
  if (!best.x.empty() && (entry == seen.end() || sensitivity_only.count(best.x) ||
                          !same_bits(entry->second.fitness, best.fitness) ||
                          !same_bits(entry->second.violation, best.violation)))
    corrupt("best: not a simulated candidate's record");
  for (const auto& [x, c] : seen)
    if (!sensitivity_only.count(x) && (best.x.empty() || better(c, best)))
      corrupt("best: a simulated candidate is better");
}

}  // namespace

void Optimizer::restore_state(const nlohmann::json& j) {
  const std::size_t n = space_.dimension();
  expect_state(j.is_object(), "expected an object");
  const std::string method = typed<std::string>(j, "method");
  expect_state(method == name(), "made by method \"" + method + "\", not \"" + name() + "\"");
  Random rng = rng_;
  try {
    rng.set_state(typed<std::string>(j, "random"));
  } catch (const std::invalid_argument&) {
    expect_state(false, "random: not a random engine state");
  }
  const long evaluations = state_count(j, "evaluations"), failures = state_count(j, "failures");
  expect_state(evaluations <= max_evaluations_ && failures <= evaluations, "the counters exceed the budget");
  const Candidate best = candidate_from_json(field(j, "best"), "best", n, true);
  const std::vector<std::vector<double>> generation = exact_points(field(j, "generation"), "generation", n);
  const std::vector<std::vector<double>> pending = exact_points(field(j, "pending"), "pending", n);
  std::map<std::vector<double>, Candidate> seen;
  for (const Candidate& c : candidates_from_json(field(j, "seen"), "seen", n)) seen.emplace(c.x, c);
  const long resimulated = j.contains("resimulated") ? state_count(j, "resimulated") : 0;
  std::set<std::vector<double>> sensitivity_only;
  if (j.contains("sensitivity_only"))
    for (const std::vector<double>& x : exact_points(field(j, "sensitivity_only"), "sensitivity_only", n)) {
      expect_state(seen.count(x) && !(best.x == x), "sensitivity_only: a candidate not simulated, or the incumbent");
      sensitivity_only.insert(x);
    }
  // A pending batch that wants gradients may hold candidates simulated before.
  const bool gradients = j.contains("wants_gradients") && typed<bool>(j, "wants_gradients");
  const bool done = typed<bool>(j, "done"), converged = typed<bool>(j, "converged"), started = typed<bool>(j, "started");
  const std::string message = typed<std::string>(j, "message");
  typed<bool>(j, "handed_out");  // not restored (a batch asked but not told is asked again), but part of the state
  // Sorted, so that a large batch is checked in n log n.
  std::set<std::vector<double>> proposed(generation.begin(), generation.end()), asked;
  for (const std::vector<double>& x : pending)
    expect_state((gradients || !seen.count(x) || sensitivity_only.count(x)) && asked.insert(x).second &&
                     proposed.count(x),
                 "pending: a candidate simulated, repeated or not proposed");
  expect_state(done || !started || !generation.empty(), "generation: a running optimiser has one proposed");
  // A method's stopping test ends the run in update(), after the generation was simulated whole.
  if ((!done && !pending.empty()) || converged)
    for (const std::vector<double>& x : generation)
      expect_state(seen.count(x) || asked.count(x), "generation: a candidate neither simulated nor pending");
  const nlohmann::json& history_json = field(j, "history");
  expect_state(history_json.is_array(), "history: expected an array");
  std::vector<GenerationRecord> history;
  history.reserve(history_json.size());
  for (std::size_t g = 0; g < history_json.size(); ++g) history.push_back(record_from_json(history_json[g], g, n));
  check_whole(simulations_per_candidate_, evaluations, failures, resimulated, done, converged, started, message, best,
              pending, seen, sensitivity_only, history);
  method_->restore_state(field(j, "method_state"));
  // Nothing throws from here on: the optimiser changes all at once.
  rng_ = rng;
  evaluations_ = evaluations;
  failures_ = failures;
  resimulated_ = resimulated;
  sensitivity_only_ = std::move(sensitivity_only);
  done_ = done;
  converged_ = converged;
  started_ = started;
  handed_out_ = false;  // a batch asked but not told is asked again
  message_ = message;
  best_ = best;
  generation_ = generation;
  pending_ = pending;
  seen_ = std::move(seen);
  history_ = std::move(history);
  asked_at_ = std::chrono::steady_clock::now();
}

}  // namespace swarmc
