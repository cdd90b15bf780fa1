#include "swarmc/optimize/registry.hpp"

#include <map>
#include <stdexcept>

#include "swarmc/optimize/ga.hpp"
#include "swarmc/optimize/hybrid.hpp"
#include "swarmc/scenario/optimizer_methods.hpp"
#include "swarmc/optimize/paper_ga.hpp"

namespace swarmc {
namespace {

template <class Method>
std::unique_ptr<Algorithm> make(const SearchSpace& space, const OptimizerSettings& settings) {
  return std::make_unique<Method>(space, settings);
}

const std::map<std::string, MethodFactory>& factories() {
  static const std::map<std::string, MethodFactory> table = {
      {RealGA::kName, make<RealGA>},
      {PaperGA::kName, make<PaperGA>},
      {Hybrid::kName, make<Hybrid>},
  };
  return table;
}

}  // namespace

std::unique_ptr<Optimizer> make_optimizer(const SearchSpace& space, const OptimizerSettings& settings) {
  validate_optimizer_method(settings.method);
  const auto it = factories().find(settings.method);
  if (it == factories().end())
    throw std::logic_error("optimizer method \"" + settings.method + "\" is in the method table but has no factory");
  // The run's own checks first (the space, the budget), then the method's options.
  check_run(space, static_cast<long>(settings.max_evaluations));
  auto optimizer = std::make_unique<Optimizer>(space, static_cast<long>(settings.max_evaluations),
                                               static_cast<std::uint64_t>(settings.seed), it->second(space, settings));
  optimizer->set_simulations_per_candidate(static_cast<long>(simulations_per_candidate(settings)));
  return optimizer;
}

std::vector<std::string> registered_optimizers() {
  std::vector<std::string> names;
  for (const auto& [name, factory] : factories()) names.push_back(name);
  return names;
}

}  // namespace swarmc
