#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>

#include "checkpoint_run.hpp"
#include "swarmc/optimize/checkpoint.hpp"
#include "swarmc/optimize/ga.hpp"
#include "swarmc/optimize/driver.hpp"
#include "swarmc/optimize/registry.hpp"
#include "swarmc/scenario/scenario_toml.hpp"

using namespace swarmc;
using Catch::Matchers::Contains;
using Catch::Matchers::StartsWith;

using namespace checkpoint_test;

TEST_CASE("exact doubles round-trip bit for bit, specials and denormals included", "[checkpoint]") {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> values = {0.0, -0.0, 1.0, -1.5, 0.1, 1.0 / 3.0, inf, -inf,
                                std::numeric_limits<double>::quiet_NaN(), -std::numeric_limits<double>::quiet_NaN(),
                                from_bits(0x7ff0000000000001ull),  // a signalling NaN's bits
                                from_bits(0xfff8dead0000beefull),  // a NaN with a payload
                                std::numeric_limits<double>::denorm_min(), -std::numeric_limits<double>::denorm_min(),
                                from_bits(0x000fffffffffffffull),  // the largest denormal
                                std::numeric_limits<double>::min(), std::numeric_limits<double>::max(),
                                -std::numeric_limits<double>::max(), std::numeric_limits<double>::epsilon()};
  std::mt19937_64 rng(11);
  for (int k = 0; k < 20000; ++k) values.push_back(from_bits(rng()));
  for (double x : values) {
    const nlohmann::json j = exact_json(x);
    REQUIRE(j.is_string());
    // Through the file's text, as a checkpoint carries it.
    const double y = exact_double(nlohmann::json::parse(j.dump()), "x");
    INFO(j.get<std::string>());
    REQUIRE(bits_of(y) == bits_of(x));
  }
  CHECK(exact_json(-0.0) == "-0p+0");
  CHECK(exact_json(inf) == "inf");
  CHECK(exact_json(std::numeric_limits<double>::quiet_NaN()) == "nan:7ff8000000000000");
  // Only the writer's own spellings are read: anything else is refused, never guessed.
  for (const char* bad : {"", "1", "0x1p+0", "1P+0", "1.0p+0", "infinity", "nan", "nan:7ff0000000000000",
                          "nan:7ff800000000000", "1p+0 ", "1p+99999", "2p+0"})
    CHECK_THROWS_AS(exact_double(bad, "x"), CheckpointError);
  CHECK_THROWS_AS(exact_double(1.0, "x"), CheckpointError);
  CHECK_THROWS_AS(exact_double(nullptr, "x"), CheckpointError);
  CHECK_THROWS_WITH(exact_double("1", "best.x[0]"), StartsWith("the state is corrupt: best.x[0] = \"1\""));
}

TEST_CASE("every method's state mid-run restores to the same continuation bit for bit", "[checkpoint]") {
  const SearchSpace& space = paper_problem().space();
  for (const std::string& method : registered_optimizers()) {
    INFO(method);
    const OptimizerSettings settings = small_settings(method);
    auto reference = make_optimizer(space, settings);
    const auto all = finish(*reference);
    REQUIRE(all.size() > 6);
    REQUIRE(reference->failures() > 0);  // the failed path is in the state
    bool restarted = false;
    for (std::size_t cut : {std::size_t{0}, std::size_t{1}, std::size_t{2}, all.size() / 2, all.size() - 1,
                            all.size()}) {
      INFO("cut after generation " << cut);
      auto first = make_optimizer(space, settings);
      for (std::size_t g = 0; g < cut; ++g) REQUIRE(bits(step(*first)) == bits(all[g]));
      if (const auto* ga = dynamic_cast<const RealGA*>(&first->method())) restarted |= ga->restarts() > 0;
      const std::string saved = first->save_state().dump();
      auto second = make_optimizer(space, settings);
      second->restore_state(nlohmann::json::parse(saved));
      CHECK(second->save_state().dump() == saved);  // the state is whole: it saves back the same
      const auto rest = finish(*second);
      REQUIRE(rest.size() == all.size() - cut);
      for (std::size_t g = 0; g < rest.size(); ++g) REQUIRE(bits(rest[g]) == bits(all[cut + g]));
      require_same_outcome(*reference, *second);
      for (std::size_t g = 0; g < cut; ++g)  // the restored generations keep their wall times
        CHECK(bits_of(second->history()[g].seconds) == bits_of(first->history()[g].seconds));
    }
    if (method == RealGA::kName) CHECK(restarted);  // a restart's centre and radius were in a cut's state
  }
}

TEST_CASE("the random engine is part of the state: without it the continuation differs", "[checkpoint]") {
  // The test above can fail: a state whose engine is a fresh one continues differently.
  const SearchSpace& space = paper_problem().space();
  const OptimizerSettings settings = small_settings("ga");
  auto first = make_optimizer(space, settings);
  for (int g = 0; g < 3; ++g) step(*first);
  nlohmann::json state = first->save_state();
  auto reference = make_optimizer(space, settings);
  reference->restore_state(state);
  state["random"] = Random(99).state();
  auto other = make_optimizer(space, settings);
  other->restore_state(state);
  // The pending batch was proposed before the save: the engine shows in the next one.
  CHECK(bits(step(*reference)) == bits(step(*other)));
  CHECK(bits(reference->ask()) != bits(other->ask()));
}

TEST_CASE("a batch asked but not told is asked again after a restore", "[checkpoint]") {
  const SearchSpace& space = paper_problem().space();
  auto first = make_optimizer(space, small_settings("paper-ga"));
  step(*first);
  const auto asked = first->ask();
  auto second = make_optimizer(space, small_settings("paper-ga"));
  second->restore_state(first->save_state());
  CHECK(bits(second->ask()) == bits(asked));
}

TEST_CASE("a state that does not fit the optimiser is refused and changes nothing", "[checkpoint]") {
  const SearchSpace& space = paper_problem().space();
  auto opt = make_optimizer(space, small_settings("ga"));
  for (int g = 0; g < 3; ++g) step(*opt);
  const nlohmann::json good = opt->save_state();
  auto fresh = make_optimizer(space, small_settings("ga"));
  const std::string before = fresh->save_state().dump();
  auto refused = [&](nlohmann::json state, const std::string& why) {
    INFO(why);
    CHECK_THROWS_WITH(fresh->restore_state(state), Contains(why));
    CHECK(fresh->save_state().dump() == before);
  };
  nlohmann::json s = good;
  s["method"] = "paper-ga";
  refused(s, "made by method \"paper-ga\", not \"ga\"");
  s = good;
  s["random"] = "12 34";
  refused(s, "random: not a random engine state");
  s = good;
  s["evaluations"] = -1;
  refused(s, "evaluations = -1: must not be negative");
  s = good;
  s["best"]["x"][0] = "0x1p+0";
  refused(s, "best.x[0] = \"0x1p+0\"");
  s = good;
  s["seen"].erase(0);
  refused(s, "seen: one entry per simulated candidate expected");
  s = good;
  s["method_state"]["centre"] = nlohmann::json::array({"1p+0"});
  refused(s, "centre: wrong size");
  s = good;
  s.erase("history");
  refused(s, "no \"history\"");
  // A paper-ga's genomes must have the coding's length.
  auto pga = make_optimizer(space, small_settings("paper-ga"));
  step(*pga);
  s = pga->save_state();
  s["method_state"]["genomes"][0] = "0101";
  auto pga2 = make_optimizer(space, small_settings("paper-ga"));
  CHECK_THROWS_WITH(pga2->restore_state(s), Contains("genomes: expected strings of"));
}

TEST_CASE("a checkpoint made for another run is refused, naming what differs", "[checkpoint]") {
  const std::filesystem::path path = temp_path("run.ckpt");
  const Problem& problem = paper_problem();
  auto made = make_optimizer(problem.space(), problem.scenario().optimizer);
  const Checkpoint checkpoint(path.string(), *made, problem);
  CHECK_FALSE(Checkpoint(path.string(), *made, problem).resume(*made));  // no file yet: a fresh run
  for (int g = 0; g < 2; ++g) step(*made);
  checkpoint.write(*made, "");
  const std::string prefix = "checkpoint " + path.string() + ": ";

  auto refused = [&](Scenario scenario, SolverOptions options, const std::string& why) {
    INFO(why);
    const Problem other(scenario, options);
    auto opt = make_optimizer(other.space(), scenario.optimizer);
    Checkpoint c(path.string(), *opt, other);
    CHECK_THROWS_AS(c.resume(*opt), CheckpointError);
    CHECK_THROWS_WITH(c.resume(*opt), StartsWith(prefix) && Contains(why));
    CHECK(opt->generations() == 0);
  };
  Scenario s = Scenario::paper();
  s.optimizer.seed = 2;
  refused(s, {}, "made for seed 1, this run has seed 2");
  s = Scenario::paper();
  s.optimizer.method = "paper-ga";
  refused(s, {}, "made for method \"ga\", this run has method \"paper-ga\"");
  s = Scenario::paper();
  s.optimizer.population = 8;
  refused(s, {}, "made for optimizer.population = 16, this run has optimizer.population = 8");
  s = Scenario::paper();
  s.mass = 2.0;
  refused(s, {}, "made for another scenario (line ");
  refused(s, {}, "`mass = 2.0` here)");
  SolverOptions o;
  o.max_steps = 1000;
  refused(Scenario::paper(), o, "made for max_steps = 1000000, this run has max_steps = 1000");
  o = {};
  o.integrator = Integrator::BDF;
  refused(Scenario::paper(), o, "made for integrator = adams, this run has integrator = bdf");

  // The same run resumes, the incumbent and the history with it.
  auto same = make_optimizer(problem.space(), problem.scenario().optimizer);
  Checkpoint c(path.string(), *same, problem);
  REQUIRE(c.resume(*same));
  CHECK(c.resumed_generations() == 2);
  CHECK(same->save_state().dump() == made->save_state().dump());
  std::filesystem::remove_all(path.parent_path());
}

TEST_CASE("a corrupt or truncated checkpoint is refused, never a crash", "[checkpoint]") {
  const std::filesystem::path path = temp_path("corrupt.ckpt");
  const Problem& problem = paper_problem();
  auto made = make_optimizer(problem.space(), small_settings("paper-ga"));
  Checkpoint(path.string(), *made, problem).write(*made, "");
  for (int g = 0; g < 2; ++g) step(*made);
  Checkpoint(path.string(), *made, problem).write(*made, "");
  const std::string good = read(path);
  const std::string prefix = "checkpoint " + path.string() + ": ";
  auto refused = [&](const std::string& text, const std::string& why) {
    write(path, text);
    auto opt = make_optimizer(problem.space(), small_settings("paper-ga"));
    Checkpoint c(path.string(), *opt, problem);
    CHECK_THROWS_WITH(c.resume(*opt), StartsWith(prefix) && Contains(why));
    CHECK(opt->generations() == 0);
  };
  // Cut anywhere (as a full disk might leave a file written by other means).
  for (std::size_t len = 0; len + 1 < good.size(); len += 1 + good.size() / 150)
    refused(good.substr(0, len), "not a whole checkpoint (truncated or corrupt");
  refused("hello", "not a whole checkpoint");
  refused("{}", "not a swarmc optimizer checkpoint");
  refused("[1, 2]", "not a swarmc optimizer checkpoint");
  // One digit changed in the state: it still parses, the checksum catches it.
  std::string damaged = good;
  const std::size_t at = damaged.find("\"seen\":[{\"fitness\":\"");
  REQUIRE(at != std::string::npos);
  char& digit = damaged[at + 21];
  digit = digit == '1' ? '2' : '1';
  refused(damaged, "corrupt (its checksum does not match its contents)");
  nlohmann::json j = nlohmann::json::parse(good);
  j["format_version"] = 7;
  refused(j.dump(), "format version 7, this swarmc reads 1");
  j = nlohmann::json::parse(good);
  j.erase("fingerprint");
  refused(j.dump(), "corrupt (its checksum does not match");
  std::filesystem::remove_all(path.parent_path());
}

TEST_CASE("run() with a checkpoint: stopped and resumed, the same result as uninterrupted", "[checkpoint][simulate][slow]") {
  Scenario s = Scenario::paper();
  s.simulation.t_final = 20.0;
  s.constraints.formation_tolerance = 5.0;
  s.simulation.rtol = 1e-6;
  s.simulation.atol = 1e-8;
  s.optimizer.population = 4;
  s.optimizer.max_evaluations = 28;
  const Problem problem(s);
  auto reference = make_optimizer(problem.space(), s.optimizer);
  run(*reference, problem, {}, 1);

  const std::filesystem::path path = temp_path("run.ckpt");
  auto first = make_optimizer(problem.space(), s.optimizer);
  Checkpoint c1(path.string(), *first, problem);
  REQUIRE_FALSE(c1.resume(*first));
  run(*first, problem, [](const Optimizer&, const GenerationRecord& g) { return g.generation < 2; }, 2, &c1);
  CHECK(first->message() == "stopped by the caller after generation 2");

  auto second = make_optimizer(problem.space(), s.optimizer);
  Checkpoint c2(path.string(), *second, problem);
  REQUIRE(c2.resume(*second));
  CHECK(c2.resumed_generations() == 3);  // the checkpoint was written before the callback stopped the run
  run(*second, problem, {}, 1, &c2);
  require_same_outcome(*reference, *second);
  // A finished run's checkpoint resumes as finished.
  auto third = make_optimizer(problem.space(), s.optimizer);
  Checkpoint c3(path.string(), *third, problem);
  REQUIRE(c3.resume(*third));
  CHECK(third->done());
  require_same_outcome(*reference, *third);
  std::filesystem::remove_all(path.parent_path());
}
