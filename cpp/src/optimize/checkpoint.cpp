#include "swarmc/optimize/checkpoint.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string_view>

#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/scenario/scenario_toml.hpp"
#include "swarmc/scenario/solver_options.hpp"

namespace swarmc {
namespace {

constexpr const char* kFormat = "swarmc optimizer checkpoint";
constexpr int kFormatVersion = 1;
// Every file starts so (write() puts the checksum first).
constexpr std::string_view kChecksumStart = "{\"checksum\":\"";

// The length of the UTF-8 sequence (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF) at text[k], or 0 if none starts there.
std::size_t utf8_sequence(std::string_view text, std::size_t k) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(text[i]); };
  const unsigned char c = byte(k);
  if (c < 0x80) return 1;
  const std::size_t n = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
  if (n == 0 || k + n > text.size()) return 0;
  for (std::size_t i = 1; i < n; ++i)
    if ((byte(k + i) & 0xc0) != 0x80) return 0;
  const unsigned char d = byte(k + 1);
  if ((c == 0xe0 && d < 0xa0) || (c == 0xed && d > 0x9f) || (c == 0xf0 && d < 0x90) || (c == 0xf4 && d > 0x8f))
    return 0;
  return n;
}

// `text` with each byte that starts no UTF-8 sequence shown as \xNN.
std::string valid_utf8(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t k = 0; k < text.size();) {
    if (const std::size_t n = utf8_sequence(text, k)) {
      out.append(text, k, n);
      k += n;
      continue;
    }
    static const char* hex = "0123456789abcdef";
    const auto c = static_cast<unsigned char>(text[k++]);
    out += "\\x";
    out += hex[c >> 4];
    out += hex[c & 15];
  }
  return out;
}

// The file's one serialisation; sorted keys (nlohmann::json), so that the
// text a file parses back to dumps the same bytes and its checksum can be checked.
std::string dumped(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

// FNV-1a, 64 bits, of `text` after `h` (the hash so far): catches a damaged file that still parses.
constexpr std::uint64_t kFnvStart = 14695981039346656037ull;
std::uint64_t fnv1a(std::string_view text, std::uint64_t h = kFnvStart) {
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}
std::string hex(std::uint64_t h) {
  std::ostringstream out;
  out << std::hex << h;
  return out.str();
}
std::string checksum(const std::string& text) { return hex(fnv1a(text)); }

// Whether `text` is a file as write() writes it, `{"checksum":"HASH",` and
// the body whose hash that is: then the checksum holds without dumping the
// parsed file again (the costliest step of a load after the parse).
bool written_whole(std::string_view text) {
  if (text.substr(0, kChecksumStart.size()) != kChecksumStart) return false;
  const std::size_t close = text.find('"', kChecksumStart.size());
  if (close == std::string_view::npos || text.substr(close, 2) != "\",") return false;
  std::string_view body = text.substr(close + 2);
  if (!body.empty() && body.back() == '\n') body.remove_suffix(1);
  return hex(fnv1a(body, fnv1a("{"))) == text.substr(kChecksumStart.size(), close - kChecksumStart.size());
}

// Refuses a text nested deeper than kMaxCheckpointDepth before it is parsed
// (strings skipped): the parsed value would be dumped, and compared, recursively.
void check_depth(std::string_view text) {
  int depth = 0;
  bool in_string = false;
  for (std::size_t k = 0; k < text.size(); ++k) {
    const char c = text[k];
    if (in_string) {
      if (c == '\\') ++k;
      else if (c == '"') in_string = false;
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxCheckpointDepth)
        throw CheckpointError("not a swarmc optimizer checkpoint (nested deeper than " +
                              std::to_string(kMaxCheckpointDepth) + " levels at byte " + std::to_string(k) + ")");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

// How a fingerprint entry reads in a message: "seed 2", "swarmc 0.3.0", "optimizer.population = 8".
std::string described(const std::string& key, const std::string& value) {
  if (key == "swarmc_version") return "swarmc " + value;
  if (key == "method" || key == "seed") return key + " " + value;
  return key + " = " + value;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// The first line where two scenario files differ, as a message names it.
std::string first_difference(const std::string& there, const std::string& here) {
  const std::vector<std::string> a = lines_of(there), b = lines_of(here);
  std::size_t k = 0;
  while (k < a.size() && k < b.size() && a[k] == b[k]) ++k;
  auto line = [k](const std::vector<std::string>& v) {
    return k < v.size() ? "`" + abbreviated(v[k], 60) + "`" : std::string("the end of the file");
  };
  return "line " + std::to_string(k + 1) + ": " + line(a) + " there, " + line(b) + " here";
}

[[noreturn]] void reject(const std::string& why) { throw CheckpointError(why); }

// file[key], the state's count `value` written beside it.
void check_summary(const nlohmann::json& file, const char* key, long value) {
  const auto it = file.find(key);
  if (it != file.end() && it->is_number_integer() && it->get<long>() == value) return;
  reject(std::string("the state is corrupt: ") + key + " = " +
         (it == file.end() ? "(none)" : abbreviated(it->dump(), 40)) + ", the state's is " + std::to_string(value));
}

// The text of the file at `path`, at most kMaxCheckpointBytes (the file may grow while it is read).
std::string read_capped(const std::string& path) {
  const std::string limit = " (at most " + std::to_string(kMaxCheckpointBytes) + " bytes)";
  std::error_code ec;
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxCheckpointBytes) reject("the file is " + std::to_string(size) + " bytes" + limit);
  std::ifstream in(path, std::ios::binary);
  if (!in) reject("cannot be read");
  std::string text;
  if (!ec) text.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0) {
    text.append(chunk, static_cast<std::size_t>(in.gcount()));
    if (text.size() > kMaxCheckpointBytes) reject("the file is larger than allowed" + limit);
  }
  if (in.bad()) reject("cannot be read");
  return text;
}

}  // namespace

CheckpointError::CheckpointError(const std::string& why) : std::invalid_argument(valid_utf8(why)) {}

nlohmann::ordered_json run_fingerprint(const Optimizer& optimizer, const Problem& problem) {
  const Scenario& scenario = problem.scenario();
  const OptimizerSettings& settings = scenario.optimizer;
  const std::string method = optimizer.name();
  const OptimizerMethod* table = find_optimizer_method(method);
  if (!table) throw std::logic_error("optimizer method \"" + method + "\" is not in the method table");
  const std::size_t dimension = problem.space().dimension();
  nlohmann::ordered_json f;
  f["swarmc_version"] = SWARMC_VERSION;
  f["method"] = "\"" + method + "\"";
  f["seed"] = std::to_string(settings.seed);
  for (const OptionDefault& d : table->options) {
    if (d.key == "seed") continue;
    const OptimizerOption* o = find_optimizer_option(d.key);
    if (!o) throw std::logic_error("no [optimizer] option \"" + d.key + "\" in the option table");
    f["optimizer." + d.key] = o->type == OptionType::integer
                                  ? std::to_string(integer_option(method, settings, d.key, dimension))
                                  : show_number(real_option(method, settings, d.key, dimension));
  }
  const RunSettings run = resolve(problem.options(), scenario);
  f["rtol"] = show_number(run.rtol);
  f["atol"] = show_number(run.atol);
  f["integrator"] = to_string(run.integrator);
  f["linear_solver"] = to_string(run.linear_solver);
  f["pair_search"] = to_string(run.pair_search);
  f["pair_tolerance"] = show_number(run.pair_tolerance);
  f["max_steps"] = std::to_string(run.max_steps);
  f["scenario"] = to_toml(scenario);
  return f;
}

Checkpoint::Checkpoint(std::string path, const Optimizer& optimizer, const Problem& problem, const std::string& key)
    : path_(std::move(path)), fingerprint_(run_fingerprint(optimizer, problem)) {
  check_output_path(key, path_);
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path_, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
    throw std::invalid_argument(key + " = " + path_ + ": not a regular file");
}

void Checkpoint::refuse(const std::string& why) const { throw CheckpointError("checkpoint " + path_ + ": " + why); }

void Checkpoint::check_fingerprint(const nlohmann::json& stored) const {
  if (!stored.is_object()) reject("corrupt (no fingerprint)");
  std::string differences;
  for (const auto& [key, value] : fingerprint_.items()) {
    if (key == "scenario") continue;
    const std::string mine = value.get<std::string>();
    const auto it = stored.find(key);
    const std::string theirs = it != stored.end() && it->is_string() ? it->get<std::string>() : "(none)";
    if (theirs == mine) continue;
    differences += differences.empty() ? "" : "; ";
    differences += key == "swarmc_version"
                       ? "made by " + described(key, theirs) + ", this is " + described(key, mine)
                       : "made for " + described(key, theirs) + ", this run has " + described(key, mine);
  }
  if (!differences.empty()) reject(differences);
  const auto scenario = stored.find("scenario");
  const std::string here = fingerprint_["scenario"].get<std::string>();
  const std::string there = scenario != stored.end() && scenario->is_string() ? scenario->get<std::string>() : "";
  if (there != here) reject("made for another scenario (" + first_difference(there, here) + ")");
}

bool Checkpoint::resume(Optimizer& optimizer) {
  std::error_code ec;
  if (!std::filesystem::exists(path_, ec)) return false;
  try {
    restore(read_capped(path_), optimizer);
  } catch (const CheckpointError& e) {
    refuse(e.what());
  } catch (const nlohmann::json::exception& e) {
    refuse(std::string("corrupt (") + e.what() + ")");
  } catch (const std::bad_alloc&) {
    refuse("too large to load in the memory there is");
  } catch (const std::exception& e) {
    // Whatever else a damaged state makes a method's restore throw is still a damaged checkpoint.
    refuse(std::string("corrupt (") + e.what() + ")");
  }
  return true;
}

void Checkpoint::restore(const std::string& text, Optimizer& optimizer) {
  check_depth(text);
  nlohmann::json file;
  try {
    file = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    reject(std::string("not a whole checkpoint (truncated or corrupt: ") + e.what() + ")");
  }
  // Compared as JSON values: a wrong type is a mismatch, not a type error.
  if (!file.is_object() || file.value("format", nlohmann::json()) != kFormat) reject("not a swarmc optimizer checkpoint");
  const nlohmann::json version = file.value("format_version", nlohmann::json());
  if (version != kFormatVersion)
    reject("format version " + abbreviated(version.dump(), 40) + ", this swarmc reads " + std::to_string(kFormatVersion));
  if (!written_whole(text)) {
    // Not as write() spells it (reformatted, say): the checksum of its contents as write() would spell them.
    const auto stored = file.find("checksum");
    const std::string stored_checksum = stored != file.end() && stored->is_string() ? stored->get<std::string>() : "";
    file.erase("checksum");
    if (stored_checksum != checksum(dumped(file))) reject("corrupt (its checksum does not match its contents)");
  }
  check_fingerprint(file.at("fingerprint"));
  const nlohmann::json& failure = file.at("first_failure");
  if (!failure.is_string()) reject("the state is corrupt: first_failure: expected a string");
  // The summary beside the state must be the state's, checked before the state changes the optimiser.
  const nlohmann::json& state = file.at("state");
  const auto history = state.find("history"), evaluations = state.find("evaluations");
  if (history != state.end() && history->is_array())
    check_summary(file, "generations", static_cast<long>(history->size()));
  if (evaluations != state.end() && evaluations->is_number_integer())
    check_summary(file, "evaluations", evaluations->get<long>());
  optimizer.restore_state(state);
  first_failure_ = failure.get<std::string>();
  resumed_generations_ = optimizer.generations();
}

void Checkpoint::write(const Optimizer& optimizer, const std::string& first_failure) const {
  nlohmann::json file = {{"format", kFormat},
                         {"format_version", kFormatVersion},
                         {"fingerprint", nlohmann::json::parse(fingerprint_.dump())},
                         {"generations", optimizer.generations()},
                         {"evaluations", optimizer.evaluations()},
                         {"first_failure", first_failure},
                         {"state", optimizer.save_state()}};
  // The file is `file` with its checksum added: sorted first, so spliced in
  // rather than dumping the whole state twice.
  const std::string body = dumped(file);
  const std::string text = std::string(kChecksumStart) + checksum(body) + "\"," + body.substr(1);
  // Never a file that resume() refuses: the run stops here, the last checkpoint whole.
  if (text.size() + 1 > kMaxCheckpointBytes)
    refuse("the state after generation " + std::to_string(optimizer.generations() - 1) + " is " +
           std::to_string(text.size() + 1) + " bytes, more than a checkpoint may hold (" +
           std::to_string(kMaxCheckpointBytes) + ")");
  write_file_atomically(path_, "checkpoint", [&](std::ostream& out) { out << text << '\n'; });
}

}  // namespace swarmc
