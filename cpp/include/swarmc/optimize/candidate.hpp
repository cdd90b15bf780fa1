// What an optimisation run is made of (docs/model.md#model-optimisation): a
// candidate and its outcome, the feasibility rules that order candidates,
// and the record of one generation.
#pragma once

#include <limits>
#include <vector>

namespace swarmc {

struct Candidate {
  std::vector<double> x;
  double fitness = std::numeric_limits<double>::infinity();
  double violation = std::numeric_limits<double>::infinity();
  bool feasible() const { return violation == 0.0; }
};

// The feasibility rules: a feasible candidate beats an infeasible one, two
// feasible ones compare by fitness, two infeasible ones by violation.
bool better(const Candidate& a, const Candidate& b);

// One generation: the told batch and the incumbent after it.
struct GenerationRecord {
  long generation = 0;      // 0 is the initial population
  long candidates = 0;      // in this generation (repeats are looked up, not simulated)
  long evaluations = 0;     // cumulative simulations
  double best = 0;          // incumbent's fitness (best so far by the feasibility rules)
  double best_violation = 0;
  std::vector<double> best_x;
  double mean = 0, worst = 0;  // over the generation's finite fitnesses (NaN if none)
  long feasible = 0;        // candidates of this generation that are feasible
  long failed = 0;          // this generation's simulations that failed (a failed robust candidate: all its samples)
  double seconds = 0;       // wall time from ask() to tell()
};

}  // namespace swarmc
