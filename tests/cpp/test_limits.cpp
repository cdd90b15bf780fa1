// The input limits (scenario.hpp) and the run's memory budget (run_budget.hpp):
// what lies beyond them is refused naming the key, and the memory estimate
// is held against what a run really takes.
#include <catch2/catch.hpp>
#include <cstdio>
#include <fstream>
#include <string>
#include <sys/stat.h>
#include <unistd.h>

#include "swarmc/scenario/run_budget.hpp"
#include "swarmc/simulate/simulate.hpp"
#include "test_scenario_error_of.hpp"

using namespace swarmc;

namespace {

// A scratch path in /tmp, removed at the end.
struct TempPath {
  std::string path;
  explicit TempPath(const std::string& name)
      : path("/tmp/swarmc_test_limits_" + std::to_string(getpid()) + "_" + name) {}
  ~TempPath() { std::remove(path.c_str()); }
};

std::string load_error(const std::string& path) {
  try {
    load_scenario(path);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

std::string budget_error(const Scenario& s, const SolverOptions& options = {}) {
  try {
    validate(options, s);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the bounds are inclusive: a value at the limit loads, beyond it is refused", "[limits]") {
  CHECK(error_of("[potential]\nC_h = 1e6\n").empty());
  CHECK(error_of("[potential]\nC_h = -1e6\n").empty());
  CHECK_THAT(error_of("[potential]\nC_h = 1.0000001e6\n"), Catch::Contains("potential.C_h = 1000000.1"));
  CHECK(error_of("[swarm]\npositions = [[1e9, -1e9, 0.0]]\n").empty());
  CHECK(error_of("[simulation]\nt_final = 1e-6\noutputs = 2\n").empty());
  CHECK(error_of("[simulation]\nrtol = 1e-15\natol = 1e-300\n").empty());
  CHECK(error_of("[potential]\nL_r = 1e-6\n").empty());
}

TEST_CASE("a tiny launch normal keeps its direction; only zero is refused", "[limits]") {
  const Scenario tiny = parse_scenario("[swarm.launch]\nnormal = [1e-170, 0.0, 0.0]\n");
  CHECK(tiny.positions == Scenario::paper().positions);
  const Scenario denormal = parse_scenario("[swarm.launch]\nnormal = [0.0, 0.0, 4e-320]\n");
  CHECK(denormal.positions == parse_scenario("[swarm.launch]\nnormal = [0.0, 0.0, 1.0]\n").positions);
  CHECK_THAT(error_of("[swarm.launch]\nnormal = [0.0, -0.0, 0.0]\n"), Catch::Contains("must not be zero"));
}

TEST_CASE("long keys and values are abbreviated in messages", "[limits]") {
  const std::string key(200000, 'k');
  const std::string err = error_of("[potential]\n" + key + " = 1.0\n");
  CHECK_THAT(err, Catch::Contains("..."));
  CHECK(err.size() < 200);
  CHECK(abbreviated(std::string(80, 'a')) == std::string(80, 'a'));
  CHECK(abbreviated(std::string(81, 'a')) == std::string(77, 'a') + "...");
}

TEST_CASE("a positions list beyond the craft limit is refused before it is read", "[limits]") {
  std::string text = "[swarm]\npositions = [";
  text.reserve(static_cast<std::size_t>(8 * (kMaxCraft + 2)));
  for (std::int64_t i = 0; i <= kMaxCraft; ++i) text += "[0,0,0],";
  text += "]\n";
  CHECK_THAT(error_of(text),
             Catch::Contains("swarm.positions = [... 1000001 craft]: too many craft (at most 1000000)"));
}

TEST_CASE("scenario files: regular files only, of a bounded size", "[limits]") {
  CHECK(load_error("/dev/zero") == "/dev/zero: not a scenario file: a character device");
  CHECK(load_error("/tmp") == "/tmp: not a scenario file: a directory");
  TempPath fifo("fifo");
  REQUIRE(mkfifo(fifo.path.c_str(), 0600) == 0);
  CHECK(load_error(fifo.path) == fifo.path + ": not a scenario file: a FIFO");
  CHECK_THAT(load_error("/nonexistent/swarmc.toml"), Catch::StartsWith("/nonexistent/swarmc.toml: cannot open"));
  CHECK(load_error(std::string("paper.toml\0.txt", 15)) == "paper.toml\\0.txt: the path contains a NUL character");

  TempPath big("big.toml");
  {
    std::ofstream out(big.path);
  }
  REQUIRE(truncate(big.path.c_str(), static_cast<off_t>(kMaxScenarioFileBytes + 1)) == 0);  // sparse: no disk used
  CHECK(load_error(big.path) == big.path + ": the scenario file is 268435457 bytes (at most 268435456 bytes)");
  REQUIRE(truncate(big.path.c_str(), 0) == 0);
  CHECK(to_toml(load_scenario(big.path)) == to_toml(parse_scenario("")));
}

TEST_CASE("a run beyond the memory budget is refused naming the key that drives it", "[limits][slow]") {
  Scenario crowd = parse_scenario("[swarm]\ncount = 200000\n");
  CHECK_THAT(budget_error(crowd), Catch::StartsWith("swarm.count = 200000: needs about") &&
                                      Catch::Contains("the inter-craft pairs") &&
                                      Catch::Contains("above the budget of 8.0 GiB per run"));

  const Scenario paper = Scenario::paper();
  SolverOptions many;
  many.output_count = 16'000'000;
  CHECK_THAT(budget_error(paper, many), Catch::StartsWith("outputs = 16000000 samples x 20 craft: needs about"));
  const Scenario sampled = parse_scenario("[simulation]\noutputs = 16000000\n");
  CHECK_THAT(budget_error(sampled), Catch::StartsWith("simulation.outputs = 16000000 samples x 20 craft"));

  const Scenario spread =
      parse_scenario("[swarm]\ncount = 8000\n[swarm.launch]\nradius = 10000.0\n[potential]\nr = 10000.0\n"
                     "[simulation]\noutputs = 2\n");
  SolverOptions dense;
  dense.integrator = Integrator::BDF;
  dense.linear_solver = LinearSolver::Dense;
  CHECK_THAT(budget_error(spread, dense), Catch::StartsWith("linear_solver = \"dense\" with 8000 craft"));
  CHECK(budget_error(spread).empty());

  const Scenario wide = parse_scenario(
      "[swarm]\ncount = 20000\n[swarm.launch]\nradius = 100000.0\n[potential]\nr = 100000.0\n"
      "[simulation]\noutputs = 2\n");
  SolverOptions all_pairs;
  all_pairs.pair_search = PairSearch::AllPairs;
  CHECK_THAT(budget_error(wide, all_pairs), Catch::StartsWith("pair_search = \"all-pairs\" with 20000 craft"));
  CHECK(budget_error(wide).empty());
  CHECK_THROWS_WITH(simulate(crowd), Catch::StartsWith("swarm.count = 200000"));
}

// The peak resident memory (bytes) of `swarmc_cli simulate file args`, measured by swarmc_peak_rss.
double peak_rss_of_cli(const std::string& file, const std::vector<std::string>& args) {
  std::string command = std::string(SWARMC_PEAK_RSS) + " " + SWARMC_CLI + " simulate " + file;
  for (const std::string& a : args) command += " " + a;
  FILE* out = popen(command.c_str(), "r");
  REQUIRE(out);
  double bytes = 0;
  const bool read = std::fscanf(out, "%lf", &bytes) == 1;
  REQUIRE(pclose(out) == 0);
  REQUIRE(read);
  return bytes;
}

#ifndef SWARMC_SANITIZED  // measures the real allocator (CMakeLists.txt)
TEST_CASE("the memory estimate follows what a run takes", "[limits][memory]") {
  TempPath file("run.toml");
  const auto measure = [&](const std::string& text, const SolverOptions& options,
                           const std::vector<std::string>& args) {
    {
      std::ofstream(file.path) << text;
    }
    const Scenario s = parse_scenario(text);
    const RunSettings r = resolve(options, s);
    const RunFootprint f = run_footprint(s, r, r.outputs.size());
    // The CLI holds the outputs once (the estimate counts Python's copy too).
    const double estimate = f.total() - f.outputs / 2;
    return std::pair<double, double>(estimate, peak_rss_of_cli(file.path, args));
  };
  const double baseline = measure("[swarm]\ncount = 2\n[simulation]\noutputs = 2\nt_final = 1.0\n", {}, {}).second;
  SolverOptions bdf_dense;
  bdf_dense.integrator = Integrator::BDF;
  bdf_dense.linear_solver = LinearSolver::Dense;
  SolverOptions all_pairs;
  all_pairs.pair_search = PairSearch::AllPairs;
  const struct {
    std::string text;
    SolverOptions options;
    std::vector<std::string> args;
  } runs[] = {
      // The outputs; the pairs by cells; all pairs; BDF's dense Jacobian.
      {"[simulation]\noutputs = 400000\nt_final = 1.0\n", {}, {}},
      {"[swarm]\ncount = 5000\n[swarm.launch]\nradius = 500.0\n[potential]\nr = 500.0\n"
       "[simulation]\noutputs = 2\nt_final = 0.01\n",
       {}, {}},
      {"[swarm]\ncount = 3000\n[swarm.launch]\nradius = 100000.0\n[potential]\nr = 100000.0\n"
       "[simulation]\noutputs = 2\nt_final = 0.01\n",
       all_pairs, {"--pair-search", "all-pairs"}},
      {"[swarm]\ncount = 700\n[swarm.launch]\nradius = 1000.0\n[potential]\nr = 1000.0\n"
       "[simulation]\noutputs = 2\nt_final = 0.01\n",
       bdf_dense, {"--integrator", "bdf", "--linear-solver", "dense"}},
  };
  for (const auto& run : runs) {
    const auto [estimate, peak] = measure(run.text, run.options, run.args);
    const double grown = peak - baseline;
    INFO(run.text << "estimate " << show_bytes(estimate) << ", measured growth " << show_bytes(grown));
    // The estimate counts growing vectors at their largest capacity and
    // CVODES's vectors by their count; the allocator rounds up and the
    // process has a fixed part the baseline removes only approximately.
    CHECK(grown > 0.5 * estimate);
    CHECK(grown < 1.5 * estimate);
  }
}
#endif

