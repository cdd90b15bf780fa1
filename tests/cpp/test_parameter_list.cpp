// The potential parameters' list (swarmc/model/parameter_list.hpp) against
// everything that reads it: Potential's members, the slots of
// FieldParameters and of the sensitivities, the terms each parameter enters
// in the templated field, the scenario's table (name, key, domain, default
// bound, accessor) and parameter_names(). The checks take a list, so that
// they are also shown to catch a list with a piece missing or wrong.
#include <catch2/catch.hpp>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "analysis/field_sensitivity.hpp"
#include "helpers.hpp"
#include "swarmc/model/formation_derivatives.hpp"
#include "swarmc/model/parameter_list.hpp"
#include "swarmc/scenario/parameters.hpp"

using namespace swarmc;

namespace {

using List = std::vector<ParameterEntry>;

// Where the field keeps the entry's parameter (written apart from model.hpp's
// parameter_value); a scratch value for an entry with no home.
double& home(Field& f, const ParameterEntry& e) {
  static double nowhere = 0.0;
  if (e.member) return f.potential.*e.member;
  if (e.velocity_axis >= 0 && e.velocity_axis < 3) return f.velocity[e.velocity_axis];
  return nowhere;
}

// The field with each listed parameter at its own value (1.25 + slot / 8, a
// valid value of every domain).
Field distinct_values(const List& list) {
  Field f = busy_field();
  for (std::size_t k = 0; k < list.size(); ++k) home(f, list[k]) = 1.25 + static_cast<double>(k) / 8;
  return f;
}

// The terms whose velocity changes when the entry's parameter does (the templated field).
unsigned terms_entered(const ParameterEntry& e) {
  const Field base = busy_field();
  const std::size_t n = 5;
  const std::vector<double> x = random_positions(n, 11, 7.0);
  unsigned entered = 0;
  for (unsigned term : {kFormationTerms, kPairTerms, kObstacleTerms}) {
    Field moved = base;
    home(moved, e) += 1e-3 * (1.0 + std::abs(home(moved, e)));
    std::vector<double> v0(3 * n), v1(3 * n);
    velocity_field(base, FieldParameters<double>(base), n, x.data(), 2.5, v0.data(), term);
    velocity_field(moved, FieldParameters<double>(moved), n, x.data(), 2.5, v1.data(), term);
    if (v0 != v1) entered |= term;
  }
  return entered;
}

NumberDomain expected_domain(ParameterDomain kind) {
  using Sign = NumberDomain::Sign;
  switch (kind) {
    case ParameterDomain::LengthScale: return {Sign::Positive, kMaxFieldParameter, kMinLengthScale};
    case ParameterDomain::Speed: return {Sign::Any, kMaxSpeed};
    case ParameterDomain::Value: break;
  }
  return {Sign::Any, kMaxFieldParameter};
}

// What is missing or wrong for `list` to be the list everything reads ("" entries: none).
std::vector<std::string> list_problems(const List& list) {
  std::vector<std::string> problems;
  const auto problem = [&](const std::string& name, const std::string& what) { problems.push_back(name + ": " + what); };

  // Every member of Potential once, in the members' order; each velocity component once.
  std::size_t members = 0;
  std::set<std::string> names;
  std::set<int> axes;
  Potential potential;
  const double* previous = nullptr;
  for (const ParameterEntry& e : list) {
    const std::string name(e.name);
    if (name.empty() || !names.insert(name).second) problem(name, "no name, or a name listed twice");
    if ((e.member != nullptr) == (e.velocity_axis >= 0)) problem(name, "not exactly one home (member or velocity axis)");
    if (e.velocity_axis > 2 || (e.velocity_axis >= 0 && !axes.insert(e.velocity_axis).second))
      problem(name, "not a velocity component, or one listed twice");
    if (e.member) {
      ++members;
      const double* at = &(potential.*e.member);
      if (previous && at <= previous) problem(name, "not in Potential's member order, or a member listed twice");
      previous = at;
    }
    if (e.terms == 0 || (e.terms & ~unsigned{kAllTerms})) problem(name, "enters no field term, or an unknown one");
    if (e.meaning.empty()) problem(name, "no meaning (its key's help)");
  }
  if (members * sizeof(double) != sizeof(Potential)) problems.push_back("Potential has a member the list does not have");

  // The slots: FieldParameters, the sensitivities', the scenario's table and names.
  const Field f = distinct_values(list);
  const FieldParameters<double> p(f);
  Scenario s;
  s.field = f;
  if (list.size() != kParameterCount || parameter_names().size() != list.size() ||
      parameter_table().size() != list.size() || differentiable_parameters().size() != list.size())
    problems.push_back("the slots, names and tables are not one per entry");
  for (std::size_t k = 0; k < list.size() && k < kParameterCount && k < parameter_table().size(); ++k) {
    const ParameterEntry& e = list[k];
    const std::string name(e.name);
    Field copy = f;
    if (p[k] != home(copy, e)) problem(name, "FieldParameters' slot holds another parameter");
    if (FieldSensitivity(f, 1, {k}).value(0) != home(copy, e)) problem(name, "the sensitivities' slot holds another");
    if (differentiable_parameters()[k].name != name || differentiable_parameters()[k].terms != e.terms)
      problem(name, "not the sensitivities' parameter of its slot, or other terms");
    if (is_formation_parameter(k) && e.terms != kFormationTerms)
      problem(name, "derived by hand as a formation term's parameter, and enters other terms");
    if (terms_entered(e) != e.terms) problem(name, "the templated field has it in other terms");

    const ParameterInfo& info = parameter_table()[k];
    if (parameter_names()[k] != name || info.name != name) problem(name, "not parameter_names()'s name of its slot");
    if (info.key != (e.member ? "potential." + name : std::string("motion.velocity"))) problem(name, "another key");
    if (&info.field(s) != &home(s.field, e)) problem(name, "the scenario's accessor reaches another value");
    const NumberDomain want = expected_domain(e.domain);
    if (info.domain.sign != want.sign || info.domain.most != want.most || info.domain.least != want.least)
      problem(name, "another domain");
    const bool bound_agrees = e.default_bound ? info.default_bound && info.default_bound->first == e.default_bound->lower &&
                                                    info.default_bound->second == e.default_bound->upper
                                              : !info.default_bound;
    if (!bound_agrees) problem(name, "another default bound");
  }
  return problems;
}

List the_list() { return List(std::begin(kParameterList), std::end(kParameterList)); }

bool mentions(const std::vector<std::string>& problems, const std::string& text) {
  for (const std::string& p : problems)
    if (p.find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST_CASE("every listed parameter has each of its pieces", "[parameters]") {
  const std::vector<std::string> problems = list_problems(the_list());
  for (const std::string& p : problems) FAIL_CHECK(p);
  CHECK(problems.empty());
}

TEST_CASE("the list's check finds a piece missing or wrong", "[parameters]") {
  SECTION("an entry missing: a member of Potential has none, and the slots after it are others'") {
    List list = the_list();
    list.erase(list.begin() + static_cast<std::ptrdiff_t>(param::mu));
    const std::vector<std::string> problems = list_problems(list);
    CHECK(mentions(problems, "Potential has a member the list does not have"));
    CHECK(mentions(problems, "C_r: FieldParameters' slot holds another parameter"));
    CHECK(mentions(problems, "C_r: not parameter_names()'s name of its slot"));
  }
  SECTION("a travel velocity component missing") {
    List list = the_list();
    list.pop_back();
    CHECK(mentions(list_problems(list), "the slots, names and tables are not one per entry"));
  }
  SECTION("the wrong terms") {
    List list = the_list();
    list[param::C_r].terms = kFormationTerms;
    list[param::mu].terms = kFormationTerms | kObstacleTerms;
    const std::vector<std::string> problems = list_problems(list);
    CHECK(mentions(problems, "C_r: the templated field has it in other terms"));
    CHECK(mentions(problems, "C_r: not the sensitivities' parameter of its slot"));
    CHECK(mentions(problems, "mu: the templated field has it in other terms"));
    CHECK(mentions(problems, "mu: derived by hand as a formation term's parameter"));
  }
  SECTION("two entries for one member, a name twice, no home, another domain or bound") {
    List list = the_list();
    list[param::b].member = &Potential::a;
    list[param::c].name = "a";
    list[param::u_x].velocity_axis = -1;
    list[param::L_r].domain = ParameterDomain::Value;
    list[param::r].default_bound = std::nullopt;
    const std::vector<std::string> problems = list_problems(list);
    CHECK(mentions(problems, "b: not in Potential's member order, or a member listed twice"));
    CHECK(mentions(problems, "a: no name, or a name listed twice"));
    CHECK(mentions(problems, "u_x: not exactly one home"));
    CHECK(mentions(problems, "L_r: another domain"));
    CHECK(mentions(problems, "r: another default bound"));
  }
}

TEST_CASE("slots by name are the list's", "[parameters]") {
  static_assert(parameter_index("a") == 0 && param::u_z == kParameterCount - 1);
  for (std::size_t k = 0; k < kParameterCount; ++k) CHECK(parameter_index(kParameterList[k].name) == k);
  CHECK_THROWS_AS(parameter_index("zeta"), std::invalid_argument);
}
