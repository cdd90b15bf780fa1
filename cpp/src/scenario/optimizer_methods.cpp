#include "swarmc/scenario/optimizer_methods.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace swarmc {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();

[[noreturn]] void fail(const std::string& key, const std::string& value, const std::string& why) {
  throw ScenarioError("optimizer." + key + " = " + abbreviated(value) + ": " + why);
}

// The option table's accessors of an OptimizerSettings field, optional or always set.
template <class T>
std::optional<OptionValue> as_option(const std::optional<T>& v) {
  if (!v) return std::nullopt;
  return OptionValue{*v};
}
std::optional<OptionValue> as_option(std::int64_t v) { return OptionValue{v}; }

template <class T>
void assign(std::optional<T>& field, const OptionValue& v) { field = std::get<T>(v); }
void assign(std::int64_t& field, const OptionValue& v) { field = std::get<std::int64_t>(v); }

template <auto Field>
std::optional<OptionValue> read_field(const OptimizerSettings& s) { return as_option(s.*Field); }
template <auto Field>
void write_field(OptimizerSettings& s, const OptionValue& v) { assign(s.*Field, v); }

// Range bounds read as integers where they are whole ("[0, 1]", "at least 2").
std::string show_bound(double b) {
  return b == std::floor(b) ? std::to_string(static_cast<long long>(b)) : show_number(b);
}

std::string show_value(const OptionValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return std::to_string(*i);
  return show_number(std::get<double>(v));
}

double as_double(const OptionValue& v) {
  if (const auto* i = std::get_if<std::int64_t>(&v)) return static_cast<double>(*i);
  return std::get<double>(v);
}

std::string range_rule(const OptimizerOption& o) {
  if (std::isinf(o.upper)) return o.lower == 0 ? "must not be negative" : "must be at least " + show_bound(o.lower);
  if (o.type == OptionType::integer) return "must be between " + show_bound(o.lower) + " and " + show_bound(o.upper);
  return "must be in [" + show_bound(o.lower) + ", " + show_bound(o.upper) + "]";
}

const OptimizerOption& option(const std::string& key) {
  const OptimizerOption* o = find_optimizer_option(key);
  if (!o) throw std::logic_error("no [optimizer] option \"" + key + "\" in the option table");
  return *o;
}

// The method's default for key, or the scenario's common default.
double method_default(const std::string& method, const std::string& key, std::size_t dimension) {
  const OptimizerMethod* m = find_optimizer_method(method);
  if (m)
    for (const OptionDefault& d : m->options)
      if (d.key == key) {
        switch (d.kind) {
          case DefaultKind::value: return d.value;
          case DefaultKind::per_parameter: return d.value / static_cast<double>(dimension);
          case DefaultKind::none: return 0.0;
        }
      }
  throw std::logic_error("optimizer method \"" + method + "\" does not read optimizer." + key);
}

}  // namespace

const std::vector<OptimizerOption>& optimizer_options() {
  using S = OptimizerSettings;
  using T = OptionType;
  static const std::vector<OptimizerOption> options = {
      {"seed", T::integer, 0, kNone, "random seed (the same seed gives the same history)",
       read_field<&S::seed>, write_field<&S::seed>},
      {"max_evaluations", T::integer, 1, kNone, "simulation budget",
       read_field<&S::max_evaluations>, write_field<&S::max_evaluations>},
      {"population", T::integer, 2, kNone, "population size",
       read_field<&S::population>, write_field<&S::population>},
      {"bits", T::integer, 1, 32, "bits per parameter",
       read_field<&S::bits>, write_field<&S::bits>},
      {"mutation_rate", T::real, 0, 1, "mutation probability (per bit or per gene)",
       read_field<&S::mutation_rate>, write_field<&S::mutation_rate>},
      {"elitism", T::integer, 0, kNone, "members kept from one generation (paper-ga) or restart (ga)",
       read_field<&S::elitism>, write_field<&S::elitism>},
      {"max_generations", T::integer, 1, kNone, "generation limit",
       read_field<&S::max_generations>, write_field<&S::max_generations>},
      {"tolerance", T::real, 0, kNone, "convergence / stagnation tolerance",
       read_field<&S::tolerance>, write_field<&S::tolerance>},
      {"ga_fraction", T::real, 0, 1, "share of max_evaluations for the GA phase before the local searches",
       read_field<&S::ga_fraction>, write_field<&S::ga_fraction>},
      {"local_runs", T::integer, 1, kNone, "local searches at most (the best GA point, then the next-best distinct)",
       read_field<&S::local_runs>, write_field<&S::local_runs>},
      {"local_parallel", T::integer, 1, kNone, "local searches at once (hybrid): their points form one batch",
       read_field<&S::local_parallel>, write_field<&S::local_parallel>},
  };
  return options;
}

const std::vector<OptimizerMethod>& optimizer_methods() {
  static const std::vector<OptimizerMethod> methods = [] {
    // seed and max_evaluations always have a value: their defaults are the scenario's.
    const OptimizerSettings common;
    const OptionDefault seed{"seed", DefaultKind::value, static_cast<double>(common.seed)};
    const OptionDefault budget{"max_evaluations", DefaultKind::value, static_cast<double>(common.max_evaluations)};
    return std::vector<OptimizerMethod>{
        {"ga",
         "real-coded GA: feasibility-rule tournaments, SBX, polynomial mutation, (mu + lambda), restarts",
         {{"population", DefaultKind::value, 16},
          {"mutation_rate", DefaultKind::per_parameter, 1},
          {"elitism", DefaultKind::value, 1},
          {"max_generations", DefaultKind::none, 0},
          {"tolerance", DefaultKind::value, 1e-3},
          seed,
          budget}},
        {"paper-ga",
         "the paper's binary GA: two fittest parents, single-point crossover, bit-flip mutation, elitism",
         {{"population", DefaultKind::value, 5},
          {"bits", DefaultKind::value, 16},
          {"mutation_rate", DefaultKind::value, 0.01},
          {"elitism", DefaultKind::value, 1},
          {"max_generations", DefaultKind::value, 200},
          // docs/model.md#model-paper-ga: with 1e-3 a low-order bit flip barely changes the fuel, so the
          // population looks equally fit long before the paper's 71 generations.
          {"tolerance", DefaultKind::value, 1e-6},
          seed,
          budget}},
        {"hybrid",
         "the ga for a share of the budget, then SLSQP (NLopt) with exact gradients from its best distinct points",
         {{"population", DefaultKind::value, 16},
          {"mutation_rate", DefaultKind::per_parameter, 1},
          {"elitism", DefaultKind::value, 1},
          {"tolerance", DefaultKind::value, 1e-3},
          // The GA is within 2 % of its final fuel after about 200 of 2,000 simulations;
          // two searches side by side fill two cores (BENCHMARKS.md#bench-hybrid).
          {"ga_fraction", DefaultKind::value, 0.1},
          {"local_runs", DefaultKind::value, 2},
          {"local_parallel", DefaultKind::value, 2},
          seed,
          budget}},
    };
  }();
  return methods;
}

const std::vector<std::string>& optimizer_method_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const OptimizerMethod& m : optimizer_methods()) out.push_back(m.name);
    return out;
  }();
  return names;
}

const OptimizerMethod* find_optimizer_method(const std::string& name) {
  for (const OptimizerMethod& m : optimizer_methods())
    if (m.name == name) return &m;
  return nullptr;
}

const OptimizerOption* find_optimizer_option(const std::string& key) {
  for (const OptimizerOption& o : optimizer_options())
    if (o.key == key) return &o;
  return nullptr;
}

std::string describe_default(const OptionDefault& d) {
  switch (d.kind) {
    case DefaultKind::per_parameter: return show_bound(d.value) + "/n";
    case DefaultKind::none: return "none";
    case DefaultKind::value: break;
  }
  return show_bound(d.value);
}

void validate_optimizer_method(const std::string& method) {
  if (find_optimizer_method(method)) return;
  const std::vector<OptimizerMethod>& methods = optimizer_methods();
  std::string expected;
  for (std::size_t k = 0; k < methods.size(); ++k)
    expected += (k == 0 ? "" : k + 1 == methods.size() ? " or " : ", ") + ("\"" + methods[k].name + "\"");
  fail("method", "\"" + method + "\"", "expected " + expected);
}

void check_option_range(const std::string& key, const OptionValue& value) {
  const OptimizerOption& o = option(key);
  const double x = as_double(value);
  if (!(x >= o.lower && x <= o.upper)) fail(key, show_value(value), range_rule(o));
}

void validate_optimizer_settings(const OptimizerSettings& s) {
  validate_optimizer_method(s.method);
  for (const OptimizerOption& o : optimizer_options()) {
    const std::optional<OptionValue> value = o.read(s);
    if (!value) continue;
    check_option_range(o.key, *value);
    if (o.key == "elitism" && s.population && *s.elitism > *s.population)
      fail("elitism", std::to_string(*s.elitism), "must not exceed the population");
  }
}

std::int64_t integer_option(const std::string& method, const OptimizerSettings& settings, const std::string& key,
                            std::size_t dimension) {
  if (const std::optional<OptionValue> v = option(key).read(settings)) return std::get<std::int64_t>(*v);
  return static_cast<std::int64_t>(method_default(method, key, dimension));
}

double real_option(const std::string& method, const OptimizerSettings& settings, const std::string& key,
                   std::size_t dimension) {
  if (const std::optional<OptionValue> v = option(key).read(settings)) return std::get<double>(*v);
  return method_default(method, key, dimension);
}

void check_population_options(std::int64_t population, std::int64_t elitism, std::int64_t max_evaluations,
                              std::int64_t simulations_per_candidate) {
  check_option_range("population", OptionValue{population});
  if (elitism < 0 || elitism > population)
    fail("elitism", std::to_string(elitism), "must be in [0, population = " + std::to_string(population) + "]");
  // Compared as a quotient: population times samples may exceed 64 bits.
  if (max_evaluations / simulations_per_candidate < population) {
    const std::string robust = simulations_per_candidate == 1 ? "" : " times optimizer.robust.samples = " +
                                                                         std::to_string(simulations_per_candidate);
    fail("max_evaluations", std::to_string(max_evaluations),
         "smaller than one generation (population = " + std::to_string(population) + robust + ")");
  }
}

std::int64_t simulations_per_candidate(const OptimizerSettings& settings) {
  return settings.robust ? settings.robust->samples : 1;
}

}  // namespace swarmc
