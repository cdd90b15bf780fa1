// The optimiser factories by method name: the one place that names the
// optimiser classes, so the base class and the method tables need none of them.
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "swarmc/optimize/optimizer.hpp"

namespace swarmc {

using MethodFactory = std::function<std::unique_ptr<Algorithm>(const SearchSpace&, const OptimizerSettings&)>;

// A run of the scenario's [optimizer] method with its options (docs/model.md#model-optimisation).
// Throws ScenarioError for a method not in optimizer_methods().
std::unique_ptr<Optimizer> make_optimizer(const SearchSpace& space, const OptimizerSettings& settings);

// The method names that have a factory (optimizer_methods() lists the same names).
std::vector<std::string> registered_optimizers();

}  // namespace swarmc
