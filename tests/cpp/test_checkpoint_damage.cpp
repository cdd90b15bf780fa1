// Damaged and edited checkpoints: every kind of damage is a CheckpointError
// naming what is wrong (in valid UTF-8), a state edited so that it would
// resume into another run is refused, and loading is linear in the history.
#include <catch2/catch.hpp>
#include <chrono>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include "checkpoint_run.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/registry.hpp"

using namespace swarmc;
using namespace checkpoint_test;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

namespace {

// The file as Checkpoint::write spells it, its checksum recomputed: FNV-1a
// (64 bits, in hex) of the sorted, compact dump without the checksum. An
// edit this way passes the checksum: only the state's own checks remain.
std::string rewritten(nlohmann::json file) {
  file.erase("checksum");
  const std::string body = file.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : body) h = (h ^ c) * 1099511628211ull;
  std::ostringstream hex;
  hex << std::hex << h;
  return "{\"checksum\":\"" + hex.str() + "\"," + body.substr(1) + "\n";
}

// Whether Python can decode the text (nlohmann refuses to dump ill-formed UTF-8).
bool valid_utf8(const std::string& text) {
  try {
    (void)nlohmann::json(text).dump();
    return true;
  } catch (const nlohmann::json::type_error&) {
    return false;
  }
}

// A checkpoint of `method` after `generations` generations at `path`, and its optimiser's settings.
nlohmann::json written(const std::filesystem::path& path, const std::string& method, int generations) {
  auto opt = make_optimizer(paper_problem().space(), small_settings(method));
  for (int g = 0; g < generations; ++g) step(*opt);
  Checkpoint(path.string(), *opt, paper_problem()).write(*opt, "");
  return nlohmann::json::parse(read(path));
}

// The CheckpointError's message resuming `text` gives (REQUIRE: one is thrown, nothing else).
std::string refusal(const std::filesystem::path& path, const std::string& method, const std::string& text) {
  write(path, text);
  auto opt = make_optimizer(paper_problem().space(), small_settings(method));
  Checkpoint c(path.string(), *opt, paper_problem());
  try {
    c.resume(*opt);
  } catch (const CheckpointError& e) {
    CHECK(opt->generations() == 0);
    return e.what();
  }
  FAIL("resumed: " << text.substr(0, 200));
  return "";
}

}  // namespace

TEST_CASE("a state edited into another run is refused, naming what, and changes nothing", "[checkpoint]") {
  const SearchSpace& space = paper_problem().space();
  auto opt = make_optimizer(space, small_settings("ga"));
  for (int g = 0; g < 4; ++g) step(*opt);
  const nlohmann::json good = opt->save_state();
  REQUIRE(!good["pending"].empty());
  auto fresh = make_optimizer(space, small_settings("ga"));
  const std::string before = fresh->save_state().dump();
  auto refused = [&](const nlohmann::json& state, const std::string& why) {
    INFO(why);
    CHECK_THROWS_WITH(fresh->restore_state(state), StartsWith("the state is corrupt: ") && Contains(why));
    CHECK(fresh->save_state().dump() == before);
  };
  nlohmann::json s = good;
  s["pending"] = nlohmann::json::array();
  refused(s, "pending: empty while the run goes on");
  s = good;
  s["history"] = nlohmann::json::array();
  refused(s, "history: its last generation counts 0 simulations");
  s = good;
  s["history"].erase(s["history"].size() - 1);
  refused(s, "history: its last generation counts");
  s = good;
  s["done"] = true;
  refused(s, "pending: a batch left in a finished run");
  s["pending"] = nlohmann::json::array();
  refused(s, "done = true with the message of a running one");
  s["converged"] = true;
  s["message"] = "converged";
  refused(s, "generation: a candidate neither simulated nor pending");
  s = good;
  s["converged"] = true;
  refused(s, "done = false with the message of an ended run");
  s = good;
  s["started"] = false;
  refused(s, "started = false after 4 generations");
  s = good;
  s["history"][1]["generation"] = 5;
  refused(s, "history[1].generation = 5");
  s = good;
  s["failures"] = good["failures"].get<long>() + 1;
  refused(s, "failures = ");
  // The incumbent edited: alone, with its last record, or beaten by another record.
  const double best = exact_double(good["best"]["fitness"], "best");
  s = good;
  s["best"]["fitness"] = exact_json(best / 2);
  refused(s, "best: not the last generation's incumbent");
  s["history"].back()["best"] = exact_json(best / 2);
  refused(s, "best: not a simulated candidate's record");
  s = good;
  for (nlohmann::json& c : s["seen"])
    if (c["x"] != good["best"]["x"]) {
      c["fitness"] = exact_json(best / 2);
      c["violation"] = exact_json(0.0);
      break;
    }
  refused(s, "best: a simulated candidate is better");
  // The unedited state restores (the checks above are not refusing everything).
  fresh->restore_state(good);
  CHECK(fresh->save_state().dump() == good.dump());
}

TEST_CASE("a robust run's state restores: a candidate counts its training samples", "[checkpoint]") {
  OptimizerSettings settings = small_settings("ga");
  settings.robust = RobustSettings{};
  settings.robust->samples = 3;
  const SearchSpace& space = paper_problem().space();
  auto reference = make_optimizer(space, settings);
  REQUIRE(reference->simulations_per_candidate() == 3);
  const auto all = finish(*reference);
  auto first = make_optimizer(space, settings);
  for (std::size_t g = 0; g < 3; ++g) step(*first);
  auto second = make_optimizer(space, settings);
  second->restore_state(first->save_state());
  CHECK(second->evaluations() == first->evaluations());
  finish(*second);
  require_same_outcome(*reference, *second);
}

TEST_CASE("every damage to a checkpoint file is a CheckpointError naming what, never a crash", "[checkpoint]") {
  const std::filesystem::path path = temp_path("damaged.ckpt");
  const std::string prefix = "checkpoint " + path.string() + ": ";
  for (const std::string& method : registered_optimizers()) {
    INFO(method);
    const nlohmann::json good = written(path, method, 3);
    // Every value replaced by one of another type, the checksum recomputed.
    const nlohmann::json leaves = good.flatten();
    std::size_t refused = 0;
    for (const auto& [pointer, value] : leaves.items()) {
      if (pointer == "/checksum") continue;
      INFO(pointer);
      nlohmann::json edited = good;
      edited[nlohmann::json::json_pointer(pointer)] =
          value.is_string() ? nlohmann::json(1) : value.is_boolean() ? nlohmann::json(0) : nlohmann::json("1");
      const std::string why = refusal(path, method, rewritten(edited));
      CHECK_THAT(why, StartsWith(prefix));
      // The base state's values and the summary are named (a method's own state may name its section).
      const std::string key = pointer.substr(pointer.find_last_of('/') + 1);
      if (pointer.rfind("/state/method_state", 0) != 0 && pointer.rfind("/fingerprint", 0) != 0 &&
          key.find_first_not_of("0123456789") != std::string::npos && key != "format_version" && key != "format")
        CHECK_THAT(why, Contains(key));
      ++refused;
    }
    CHECK(refused > 100);
  }
  const std::string good = read(path);
  // Random bytes, and bytes that are not UTF-8 where text is expected: named, in valid UTF-8.
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 50; ++trial) {
    std::string noise(1 + rng() % 2000, '\0');
    for (char& c : noise) c = static_cast<char>(rng());
    const std::string why = refusal(path, "paper-ga", trial % 2 ? noise : good.substr(0, 40) + noise);
    CHECK_THAT(why, StartsWith(prefix + "not a"));
    CHECK(valid_utf8(why));
  }
  std::string bad_text = good;
  const std::size_t at = bad_text.find("\"running\"");
  REQUIRE(at != std::string::npos);
  bad_text[at + 1] = '\xff';
  const std::string why = refusal(path, "paper-ga", bad_text);
  CHECK_THAT(why, Contains("ill-formed UTF-8") && Contains("\\xff"));
  CHECK(valid_utf8(why));
  // Nested deeper than any state: refused before it is parsed (its dump would recurse).
  const std::string deep = "{\"format\":" + std::string(200000, '[') + std::string(200000, ']') + "}";
  CHECK_THAT(refusal(path, "paper-ga", deep), Contains("nested deeper than 64 levels"));
  // Larger than the cap: refused before it is read (a sparse file: no disk used).
  write(path, good);
  std::filesystem::resize_file(path, kMaxCheckpointBytes + 1);
  auto opt = make_optimizer(paper_problem().space(), small_settings("paper-ga"));
  CHECK_THROWS_WITH(Checkpoint(path.string(), *opt, paper_problem()).resume(*opt),
                    prefix + "the file is " + std::to_string(kMaxCheckpointBytes + 1) + " bytes (at most " +
                        std::to_string(kMaxCheckpointBytes) + " bytes)");
  std::filesystem::remove_all(path.parent_path());
}

TEST_CASE("loading is linear: a 10,000-generation checkpoint resumes in seconds", "[checkpoint][slow]") {
  // ga with 16 candidates a generation, told analytic values: 10,000
  // generations hold about 145,000 simulated candidates, a 34 MB file. It
  // loads in under a second on a 2-core machine (BENCHMARKS.md#bench-checkpoint-load); at the
  // 0.8 ms a generation once measured for such files it would take 8 s.
  OptimizerSettings settings = small_settings("ga");
  settings.population = 16;
  settings.max_evaluations = 1'000'000'000;
  const SearchSpace& space = paper_problem().space();
  auto made = make_optimizer(space, settings);
  while (made->generations() < 10000) step(*made);
  const std::filesystem::path path = temp_path("long.ckpt");
  Checkpoint(path.string(), *made, paper_problem()).write(*made, "");
  auto resumed = make_optimizer(space, settings);
  const auto t0 = std::chrono::steady_clock::now();
  REQUIRE(Checkpoint(path.string(), *resumed, paper_problem()).resume(*resumed));
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK(resumed->generations() == 10000);
  CHECK(resumed->save_state() == made->save_state());
  INFO("loaded in " << seconds << " s, " << std::filesystem::file_size(path) << " bytes");
  CHECK(seconds < 5.0);
  std::filesystem::remove_all(path.parent_path());
}
