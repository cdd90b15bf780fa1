#include "swarmc/simulate/batch.hpp"

#include <stdexcept>

#include "swarmc/scenario/parameters.hpp"
#include "swarmc/scenario/uncertainty.hpp"

namespace swarmc {

std::vector<BatchOutcome> simulate_batch(const std::vector<SimulationChunk>& chunks, const SolverOptions& options,
                                         int threads, const BatchProgress& progress) {
  struct Job {
    const SimulationChunk* chunk;
    const std::vector<double>* row;
    const std::int64_t* sample;  // nullptr: the scenario itself
  };
  std::vector<Job> jobs;
  for (const SimulationChunk& c : chunks) {
    if (!c.samples.empty() && c.samples.size() != c.rows.size())
      throw std::invalid_argument("a batch chunk has " + std::to_string(c.samples.size()) + " samples for " +
                                  std::to_string(c.rows.size()) + " rows (one per row, or none)");
    if (!c.samples.empty() && !c.scenario.uncertainty)
      throw std::invalid_argument("a batch chunk runs samples of a scenario without an [uncertainty] table");
    for (std::size_t r = 0; r < c.rows.size(); ++r) {
      const std::vector<double>& row = c.rows[r];
      if (row.size() != c.names.size())
        throw std::invalid_argument("a batch row has " + std::to_string(row.size()) + " values: expected " +
                                    std::to_string(c.names.size()) + " (one per name)");
      jobs.push_back({&c, &row, c.samples.empty() ? nullptr : &c.samples[r]});
    }
  }
  std::vector<BatchOutcome> out(jobs.size());
  parallel_for(jobs.size(), threads, [&](std::size_t k) {
    BatchOutcome& o = out[k];
    try {
      Scenario s = jobs[k].chunk->scenario;
      for (std::size_t j = 0; j < jobs[k].row->size(); ++j)
        set_parameter(s, jobs[k].chunk->names[j], (*jobs[k].row)[j], "params." + jobs[k].chunk->names[j]);
      s.validate();
      if (jobs[k].sample) s = sample_scenario(s, *jobs[k].sample, jobs[k].chunk->sample_seed);
      o.result = simulate(s, options);
      o.scenario = std::move(s);
    } catch (const std::exception& err) {
      o.error = err.what();
    }
  }, progress);
  return out;
}

}  // namespace swarmc
