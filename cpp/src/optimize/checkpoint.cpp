#include "swarmc/optimize/checkpoint.hpp"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/base/output_file.hpp"
#include "swarmc/scenario/scenario_toml.hpp"
#include "swarmc/scenario/solver_options.hpp"

namespace swarmc {
namespace {

constexpr const char* kFormat = "swarmc optimizer checkpoint";
constexpr int kFormatVersion = 1;

// The file's one serialisation; sorted keys (nlohmann::json), so that the
// text a file parses back to dumps the same bytes and its checksum can be checked.
std::string dumped(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

// FNV-1a, 64 bits: catches a damaged file that still parses.
std::string checksum(const std::string& text) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  std::ostringstream out;
  out << std::hex << h;
  return out.str();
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

}  // namespace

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
  std::ifstream in(path_, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) refuse("cannot be read");
  try {
    restore(text, optimizer);
  } catch (const nlohmann::json::exception& e) {
    refuse(std::string("corrupt (") + e.what() + ")");
  } catch (const CheckpointError& e) {
    refuse(e.what());
  }
  return true;
}

void Checkpoint::restore(const std::string& text, Optimizer& optimizer) {
  nlohmann::json file;
  try {
    file = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    reject(std::string("not a whole checkpoint (truncated or corrupt: ") + e.what() + ")");
  }
  if (!file.is_object() || file.value("format", "") != kFormat) reject("not a swarmc optimizer checkpoint");
  if (file.value("format_version", 0) != kFormatVersion)
    reject("format version " + file.value("format_version", nlohmann::json()).dump() + ", this swarmc reads " +
           std::to_string(kFormatVersion));
  const std::string stored_checksum = file.value("checksum", "");
  file.erase("checksum");
  if (stored_checksum != checksum(dumped(file))) reject("corrupt (its checksum does not match its contents)");
  check_fingerprint(file.at("fingerprint"));
  const std::string first_failure = file.at("first_failure").get<std::string>();
  optimizer.restore_state(file.at("state"));
  first_failure_ = first_failure;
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
  const std::string text = "{\"checksum\":\"" + checksum(body) + "\"," + body.substr(1);
  write_file_atomically(path_, "checkpoint", [&](std::ostream& out) { out << text << '\n'; });
}

}  // namespace swarmc
