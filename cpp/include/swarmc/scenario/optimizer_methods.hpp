// The optimiser methods a scenario may name and the [optimizer] options they
// read, as two tables, so that a method or option is described once:
// validation and the optimisers' defaults read them, and CLI flags and docs
// can be generated from them.
// Data only: this file names no optimiser class (the factories are in
// registry.hpp), so scenario validation can read it without the optimisers.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "swarmc/scenario/scenario.hpp"

namespace swarmc {

enum class OptionType { integer, real };

// A set option's value: integers exactly (a seed may exceed 2^53), reals as given.
using OptionValue = std::variant<std::int64_t, double>;

// One [optimizer] option. Its range is inclusive; an infinite bound is none.
struct OptimizerOption {
  std::string key;  // as in the scenario file, e.g. "population"
  OptionType type;
  double lower, upper;
  std::string help;  // one line
  // The scenario's value, if it sets one.
  std::optional<OptionValue> (*read)(const OptimizerSettings&);
  // Sets the option (a value of the option's type), as a CLI flag or keyword does.
  void (*write)(OptimizerSettings&, const OptionValue&);
};

// How a method defaults an option it reads.
enum class DefaultKind {
  value,          // `value`
  per_parameter,  // value / (number of free parameters)
  none,           // no default: the option is off unless set (the method reads 0)
};

struct OptionDefault {
  std::string key;
  DefaultKind kind;
  double value;
};

struct OptimizerMethod {
  std::string name;     // optimizer.method
  std::string summary;  // one line
  std::vector<OptionDefault> options;  // the options the method reads, with its defaults
};

// The methods, in the order the docs list them (the first is the default method).
const std::vector<OptimizerMethod>& optimizer_methods();
// Every [optimizer] option other than method and bounds, in the order they are validated.
const std::vector<OptimizerOption>& optimizer_options();

// The methods' names, in the table's order.
const std::vector<std::string>& optimizer_method_names();

// The table entries by name; nullptr if there is none.
const OptimizerMethod* find_optimizer_method(const std::string& name);
const OptimizerOption* find_optimizer_option(const std::string& key);

// A method's default as the docs show it: "16", "1/n" (per parameter) or "none".
std::string describe_default(const OptionDefault& d);

// Throws ScenarioError unless `method` is in the table.
void validate_optimizer_method(const std::string& method);
// Throws ScenarioError naming the first invalid [optimizer] key and its value.
void validate_optimizer_settings(const OptimizerSettings& settings);
// Throws ScenarioError ("optimizer.key = value: why") unless value is in key's range.
void check_option_range(const std::string& key, const OptionValue& value);

// An option as `method` runs it: the scenario's value if set, else the
// method's default for a search space of `dimension` free parameters. Throws
// std::logic_error if the method does not read the key (a table/code mismatch).
std::int64_t integer_option(const std::string& method, const OptimizerSettings& settings, const std::string& key,
                            std::size_t dimension);
double real_option(const std::string& method, const OptimizerSettings& settings, const std::string& key,
                   std::size_t dimension);

// The checks of a population-based method's resolved options that the ranges
// cannot make alone: elitism <= population, one generation (population times
// a candidate's simulations) within max_evaluations.
void check_population_options(std::int64_t population, std::int64_t elitism, std::int64_t max_evaluations,
                              std::int64_t simulations_per_candidate = 1);

// What one candidate costs of max_evaluations: 1, or [optimizer.robust]'s samples.
std::int64_t simulations_per_candidate(const OptimizerSettings& settings);

}  // namespace swarmc
