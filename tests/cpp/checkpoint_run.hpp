// What the checkpoint tests share: an analytic stand-in for the simulations
// that drives every method through every path of its state, and the files.
#pragma once

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "gradient_stand_in.hpp"
#include "swarmc/optimize/optimizer.hpp"

namespace checkpoint_test {
using namespace swarmc;

inline std::uint64_t bits_of(double x) {
  std::uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

inline double from_bits(std::uint64_t b) {
  double x;
  std::memcpy(&x, &b, sizeof x);
  return x;
}

// The free parameters of the paper scenario's [optimizer.bounds].
inline const Problem& paper_problem() {
  static const Problem problem(Scenario::paper());
  return problem;
}

inline OptimizerSettings small_settings(const std::string& method) {
  OptimizerSettings s = Scenario::paper().optimizer;
  s.method = method;
  s.seed = 3;
  s.population = 6;
  s.max_evaluations = 240;
  return s;
}

// An analytic stand-in for the simulations: a sphere in the unit box with a
// constraint, and a failed "simulation" in a corner, so that every path of the
// state (infeasible, failed, restarts, lookups) is taken within a few generations.
inline std::pair<double, double> analytic(const SearchSpace& space, const std::vector<double>& x) {
  double f = 0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const double u = (x[j] - space.lower[j]) / (space.upper[j] - space.lower[j]);
    f += (u - 0.3) * (u - 0.3);
  }
  const double u0 = (x[0] - space.lower[0]) / (space.upper[0] - space.lower[0]);
  if (u0 > 0.9) return {std::nan(""), std::nan("")};
  return {f, std::max(0.0, u0 - 0.6)};
}

// One ask/tell; returns the batch.
inline std::vector<std::vector<double>> step(Optimizer& opt) {
  const std::vector<std::vector<double>> xs = opt.ask();
  std::vector<double> f, v;
  for (const std::vector<double>& x : xs) {
    const auto [fx, vx] = analytic(opt.space(), x);
    f.push_back(fx);
    v.push_back(vx);
  }
  if (opt.wants_gradients()) opt.tell_gradients(analytic_gradients(opt.space(), xs, analytic));
  opt.tell(f, v);
  return xs;
}

inline std::vector<std::vector<std::vector<double>>> finish(Optimizer& opt) {
  std::vector<std::vector<std::vector<double>>> batches;
  while (!opt.done()) batches.push_back(step(opt));
  return batches;
}

inline std::vector<std::uint64_t> bits(const std::vector<double>& xs) {
  std::vector<std::uint64_t> out;
  for (double x : xs) out.push_back(bits_of(x));
  return out;
}

inline std::vector<std::vector<std::uint64_t>> bits(const std::vector<std::vector<double>>& xs) {
  std::vector<std::vector<std::uint64_t>> out;
  for (const std::vector<double>& x : xs) out.push_back(bits(x));
  return out;
}

// Two runs' outcomes bit for bit, the wall times apart.
inline void require_same_outcome(const Optimizer& a, const Optimizer& b) {
  REQUIRE(a.done() == b.done());
  CHECK(a.converged() == b.converged());
  CHECK(a.message() == b.message());
  CHECK(a.evaluations() == b.evaluations());
  CHECK(a.failures() == b.failures());
  CHECK(bits(a.best().x) == bits(b.best().x));
  CHECK(bits_of(a.best().fitness) == bits_of(b.best().fitness));
  CHECK(bits_of(a.best().violation) == bits_of(b.best().violation));
  REQUIRE(a.history().size() == b.history().size());
  for (std::size_t g = 0; g < a.history().size(); ++g) {
    const GenerationRecord &p = a.history()[g], &q = b.history()[g];
    CHECK(p.generation == q.generation);
    CHECK(p.candidates == q.candidates);
    CHECK(p.evaluations == q.evaluations);
    CHECK(p.feasible == q.feasible);
    CHECK(p.failed == q.failed);
    CHECK(bits({p.best, p.best_violation, p.mean, p.worst}) == bits({q.best, q.best_violation, q.mean, q.worst}));
    CHECK(bits(p.best_x) == bits(q.best_x));
  }
}

inline std::filesystem::path temp_path(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / ("swarmc_ckpt_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

inline std::string read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

inline void write(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary | std::ios::trunc) << text;
}

}  // namespace checkpoint_test
