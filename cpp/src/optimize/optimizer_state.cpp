// The exact JSON encodings of checkpoint.hpp and the base class's part of an
// optimiser's state (Optimizer::save_state / restore_state).
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "swarmc/optimize/checkpoint.hpp"

namespace swarmc {

namespace {

[[noreturn]] void bad_value(const std::string& what, const nlohmann::json& j) {
  throw CheckpointError("the state is corrupt: " + what + " = " + abbreviated(j.dump(), 40) +
                        ": expected an exact double (a hexadecimal float, \"inf\", \"-inf\" or \"nan:BITS\")");
}

const nlohmann::json& field(const nlohmann::json& j, const char* key) {
  expect_state(j.is_object() && j.contains(key), std::string("no \"") + key + "\"");
  return j.at(key);
}

template <class T>
T typed(const nlohmann::json& j, const char* key) {
  const nlohmann::json& v = field(j, key);
  if constexpr (std::is_same_v<T, bool>) expect_state(v.is_boolean(), std::string(key) + ": expected true or false");
  else if constexpr (std::is_same_v<T, std::string>) expect_state(v.is_string(), std::string(key) + ": expected a string");
  else expect_state(v.is_number_integer(), std::string(key) + ": expected an integer");
  return v.get<T>();
}


nlohmann::json record_json(const GenerationRecord& g) {
  return {{"generation", g.generation}, {"candidates", g.candidates}, {"evaluations", g.evaluations},
          {"best", exact_json(g.best)}, {"best_violation", exact_json(g.best_violation)},
          {"best_x", exact_json(g.best_x)}, {"mean", exact_json(g.mean)}, {"worst", exact_json(g.worst)},
          {"feasible", g.feasible}, {"failed", g.failed}, {"seconds", exact_json(g.seconds)}};
}

GenerationRecord record_from_json(const nlohmann::json& j, std::size_t dimension) {
  GenerationRecord g;
  g.generation = state_count(j, "generation");
  g.candidates = state_count(j, "candidates");
  g.evaluations = state_count(j, "evaluations");
  g.best = exact_double(field(j, "best"), "history.best");
  g.best_violation = exact_double(field(j, "best_violation"), "history.best_violation");
  g.best_x = exact_doubles(field(j, "best_x"), "history.best_x");
  expect_state(g.best_x.empty() || g.best_x.size() == dimension, "history.best_x: wrong size");
  g.mean = exact_double(field(j, "mean"), "history.mean");
  g.worst = exact_double(field(j, "worst"), "history.worst");
  g.feasible = state_count(j, "feasible");
  g.failed = state_count(j, "failed");
  g.seconds = exact_double(field(j, "seconds"), "history.seconds");
  return g;
}

}  // namespace

void expect_state(bool ok, const std::string& what) {
  if (!ok) throw CheckpointError("the state is corrupt: " + what);
}

long state_count(const nlohmann::json& j, const char* key) {
  const long n = typed<long>(j, key);
  expect_state(n >= 0, std::string(key) + " = " + std::to_string(n) + ": must not be negative");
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
  for (std::size_t k = 0; k < j.size(); ++k)
    out.push_back(exact_doubles(j[k], what + "[" + std::to_string(k) + "]", dimension));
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
  if (!j.is_string()) bad_value(what, j);
  const std::string& s = j.get_ref<const std::string&>();
  if (s == "inf") return std::numeric_limits<double>::infinity();
  if (s == "-inf") return -std::numeric_limits<double>::infinity();
  double x = 0;
  if (s.size() == 20 && s.compare(0, 4, "nan:") == 0) {
    std::uint64_t bits = 0;
    const auto [ptr, ec] = std::from_chars(s.data() + 4, s.data() + s.size(), bits, 16);
    if (ec != std::errc() || ptr != s.data() + s.size()) bad_value(what, j);
    std::memcpy(&x, &bits, sizeof x);
    if (!std::isnan(x)) bad_value(what, j);
    return x;
  }
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x, std::chars_format::hex);
  // Only the writer's own spelling: a finite value in its canonical form.
  if (ec != std::errc() || ptr != s.data() + s.size() || !std::isfinite(x) || exact_json(x) != j) bad_value(what, j);
  return x;
}

std::vector<double> exact_doubles(const nlohmann::json& j, const std::string& what, std::size_t size) {
  expect_state(j.is_array(), what + ": expected an array");
  expect_state(size == kAnySize || j.size() == size,
               what + ": " + std::to_string(j.size()) + " values, expected " + std::to_string(size));
  std::vector<double> out;
  for (std::size_t k = 0; k < j.size(); ++k) out.push_back(exact_double(j[k], what + "[" + std::to_string(k) + "]"));
  return out;
}

nlohmann::json candidate_json(const Candidate& c) {
  return {{"x", exact_json(c.x)}, {"fitness", exact_json(c.fitness)}, {"violation", exact_json(c.violation)}};
}

Candidate candidate_from_json(const nlohmann::json& j, const std::string& what, std::size_t dimension,
                              bool allow_empty) {
  Candidate c;
  c.x = exact_doubles(field(j, "x"), what + ".x");
  expect_state(c.x.size() == dimension || (allow_empty && c.x.empty()),
               what + ".x: " + std::to_string(c.x.size()) + " values, expected " + std::to_string(dimension));
  c.fitness = exact_double(field(j, "fitness"), what + ".fitness");
  c.violation = exact_double(field(j, "violation"), what + ".violation");
  expect_state(!(c.violation < 0.0), what + ".violation: must not be negative");
  return c;
}

nlohmann::json candidates_json(const std::vector<Candidate>& cs) {
  nlohmann::json out = nlohmann::json::array();
  for (const Candidate& c : cs) out.push_back(candidate_json(c));
  return out;
}

std::vector<Candidate> candidates_from_json(const nlohmann::json& j, const std::string& what, std::size_t dimension) {
  expect_state(j.is_array(), what + ": expected an array");
  std::vector<Candidate> out;
  for (std::size_t k = 0; k < j.size(); ++k)
    out.push_back(candidate_from_json(j[k], what + "[" + std::to_string(k) + "]", dimension));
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
          {"method_state", save_method_state()}};
  // Only methods that want gradients write these: other methods' states stay as they were.
  if (resimulated_ > 0) state["resimulated"] = resimulated_;
  if (!sensitivity_only_.empty())
    state["sensitivity_only"] = exact_json(std::vector<std::vector<double>>(sensitivity_only_.begin(), sensitivity_only_.end()));
  if (wants_gradients()) state["wants_gradients"] = true;
  return state;
}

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
  expect_state(static_cast<long>(seen.size()) + resimulated == evaluations, "seen: one entry per simulation expected");
  const bool done = typed<bool>(j, "done"), converged = typed<bool>(j, "converged"), started = typed<bool>(j, "started");
  const std::string message = typed<std::string>(j, "message");
  for (const std::vector<double>& x : pending)
    expect_state((gradients || !seen.count(x) || sensitivity_only.count(x)) && std::count(pending.begin(), pending.end(), x) == 1 &&
                     std::find(generation.begin(), generation.end(), x) != generation.end(),
                 "pending: a candidate simulated, repeated or not proposed");
  expect_state(done || !started || !generation.empty(), "generation: a running optimiser has one proposed");
  if (!done && !pending.empty())
    for (const std::vector<double>& x : generation)
      expect_state(seen.count(x) || std::find(pending.begin(), pending.end(), x) != pending.end(),
                   "generation: a candidate neither simulated nor pending");
  const nlohmann::json& history_json = field(j, "history");
  expect_state(history_json.is_array(), "history: expected an array");
  std::vector<GenerationRecord> history;
  for (const nlohmann::json& record : history_json) history.push_back(record_from_json(record, n));
  restore_method_state(field(j, "method_state"));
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
