#include "swarmc/analysis/robust.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "swarmc/simulate/observables.hpp"
#include "swarmc/scenario/uncertainty.hpp"

namespace swarmc {

SampleStatistics sample_statistics(const std::vector<Evaluation>& samples, double alpha, const Constraints& c) {
  if (samples.empty()) throw std::invalid_argument("sample_statistics: no samples");
  const std::vector<ConstraintRule>& rules = constraint_rules();
  SampleStatistics st;
  st.samples = static_cast<std::int64_t>(samples.size());
  st.alpha = alpha;
  st.by_constraint.assign(rules.size(), 0);
  double violation_sum = 0;
  for (const Evaluation& e : samples) {
    st.fuel.push_back(e.fitness);
    st.violation.push_back(e.violation);
    if (e.failed) {
      ++st.failed;
      ++st.violating;
      if (st.first_error.empty()) st.first_error = e.error;
      continue;
    }
    if (e.violation > 0.0) ++st.violating;
    violation_sum += e.violation;
    for (std::size_t r = 0; r < rules.size(); ++r) st.by_constraint[r] += rules[r].violation(c, e.observables) > 0.0;
  }
  const std::int64_t ran = st.samples - st.failed;
  st.mean_violation = ran > 0 ? violation_sum / static_cast<double>(ran) : std::nan("");
  st.mean = mean(st.fuel);
  st.quantile = quantile(st.fuel, alpha);
  st.cvar = cvar(st.fuel, alpha);
  st.p_violation = wilson_interval(st.violating, st.samples);
  return st;
}

Observables worst_observables(const std::vector<Evaluation>& samples) {
  Observables worst;
  bool any = false;
  for (const Evaluation& e : samples) {
    if (e.failed) continue;
    const Observables& o = e.observables;
    if (!any) {
      worst = o;
      any = true;
      continue;
    }
    for (const ObservableInfo& info : observable_table()) {
      const Approach candidate = info.get(o);
      if (worse(info, candidate.value, info.get(worst).value)) info.set(worst, candidate);
    }
  }
  return worst;
}

double robust_fitness(const SampleStatistics& stats, RobustObjective objective) {
  switch (objective) {
    case RobustObjective::Mean: return stats.mean;
    case RobustObjective::Quantile: return stats.quantile;
    case RobustObjective::Cvar: return stats.cvar;
  }
  throw std::logic_error("robust objective " + std::to_string(static_cast<int>(objective)) + ": no such objective");
}

Evaluation robust_evaluation(const std::vector<Evaluation>& samples, const RobustSettings& robust,
                             const Constraints& c) {
  Evaluation e;
  SampleStatistics st = sample_statistics(samples, robust.alpha, c);
  if (st.failed == st.samples) {
    e.error = st.first_error;
    e.statistics = std::move(st);
    return e;
  }
  e.failed = false;
  e.fitness = robust_fitness(st, robust.objective);
  const double p = st.p_violation.p;
  e.violation = p <= robust.chance ? 0.0 : (p - robust.chance) + st.mean_violation;
  e.observables = worst_observables(samples);
  e.statistics = std::move(st);
  return e;
}

}  // namespace swarmc
