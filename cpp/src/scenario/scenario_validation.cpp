// A scenario is valid when every key's check holds: the checks live with the
// keys (scenario_keys.cpp), so validating walks the key table.
#include "swarmc/scenario/scenario.hpp"
#include "swarmc/scenario/scenario_keys.hpp"

namespace swarmc {

void Scenario::validate() const {
  for (const ScenarioKey& k : scenario_keys())
    if (k.check) k.check(*this, k.path);
}

}  // namespace swarmc
