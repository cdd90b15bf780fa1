// Builders for the common kinds of key entry (a float, an integer, a
// 3-vector, ...). `field` is a generic lambda, [](auto& o) -> auto& { return
// o.member; }, so that one accessor serves both reading and writing.
// Internal to the scenario sources.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "number_domains.hpp"
#include "swarmc/scenario/key_entry.hpp"
#include "toml_reader.hpp"

namespace swarmc::tomlio {

// The rejected examples of a domain, for the docs and the completeness test.
inline std::vector<std::string> domain_counterexamples(const NumberDomain& domain) {
  std::vector<std::string> v = {"nan"};
  if (domain.sign == Sign::Positive) v.push_back("0.0");
  if (domain.sign == Sign::NonNegative) v.push_back("-1.0");
  if (std::isfinite(domain.most)) v.push_back(show(domain.most * 10.0));
  if (domain.least > 0.0) v.push_back(show(domain.least / 10.0));
  return v;
}

template <class Owner>
KeyEntry<Owner> key_entry(std::string path, std::string type, std::string help, std::string example) {
  KeyEntry<Owner> k;
  k.path = std::move(path);
  k.type = std::move(type);
  k.help = std::move(help);
  k.example = std::move(example);
  return k;
}

// Writes "name = " followed by the value.
template <class Owner, class Field, class Show>
auto value_writer(std::string name, Field field, Show show_value) {
  return [name = std::move(name), field, show_value](const Owner& o, std::ostream& os) {
    os << name << " = " << show_value(field(o)) << "\n";
  };
}

template <class Owner, class Field, class Read>
auto value_reader(Field field, Read read_value) {
  return [field, read_value](const toml::node* n, const toml::table*, const std::string& key, Owner& o) {
    if (n) field(o) = read_value(*n, key);
  };
}

inline std::string show_integer(std::int64_t i) { return std::to_string(i); }
inline std::string show_boolean(bool b) { return b ? "true" : "false"; }
inline std::string show_quoted(const std::string& s) { return "\"" + s + "\""; }

inline std::string show_float(double x) { return show(x); }
inline std::string show_vec3(const Vec3& v) { return show(v); }

// A key read by `read_value` and written by `show_value`.
template <class Owner, class Field, class Read, class Show>
KeyEntry<Owner> value_key(std::string path, std::string type, std::string help, std::string example, Field field,
                          Read read_value, Show show_value) {
  KeyEntry<Owner> k = key_entry<Owner>(std::move(path), std::move(type), std::move(help), std::move(example));
  k.read = value_reader<Owner>(field, read_value);
  k.write = value_writer<Owner>(k.name(), field, show_value);
  return k;
}

template <class Owner, class Field>
KeyEntry<Owner> number_key(std::string path, std::string help, std::string example, Field field,
                           NumberDomain domain) {
  KeyEntry<Owner> k = value_key<Owner>(std::move(path), "float", std::move(help), std::move(example), field,
                                       read_number, show_float);
  k.invalid_examples = domain_counterexamples(domain);
  k.check = [field, domain](const Owner& o, const std::string& key) { require_in(domain, key, field(o)); };
  return k;
}

// A 3-vector; `domain` bounds each component.
template <class Owner, class Field>
KeyEntry<Owner> vec3_key(std::string path, std::string help, std::string example, Field field,
                         NumberDomain domain) {
  KeyEntry<Owner> k = value_key<Owner>(std::move(path), "array of 3 floats", std::move(help), std::move(example),
                                       field, read_vec3, show_vec3);
  k.invalid_examples = {"[nan, 0.0, 0.0]"};
  if (std::isfinite(domain.most)) k.invalid_examples.push_back("[0.0, " + show(domain.most * 10.0) + ", 0.0]");
  k.check = [field, domain](const Owner& o, const std::string& key) { require_in(domain, key, field(o)); };
  return k;
}

template <class Owner, class Field>
KeyEntry<Owner> integer_key(std::string path, std::string help, std::string example, Field field) {
  return value_key<Owner>(std::move(path), "integer", std::move(help), std::move(example), field, read_integer,
                          show_integer);
}

template <class Owner, class Field>
KeyEntry<Owner> boolean_key(std::string path, std::string help, std::string example, Field field) {
  return value_key<Owner>(std::move(path), "boolean", std::move(help), std::move(example), field, read_boolean,
                          show_boolean);
}

template <class Owner, class Field>
KeyEntry<Owner> string_key(std::string path, std::string help, std::string example, Field field) {
  return value_key<Owner>(std::move(path), "string", std::move(help), std::move(example), field, read_string,
                          show_quoted);
}

// One of a table of names (`names`, "one of ..." in the help): `parse` gives
// std::nullopt for an unknown name, `name_of` a value's name.
template <class Owner, class Field, class Parse, class NameOf>
KeyEntry<Owner> choice_key(std::string path, const std::string& what, const std::vector<std::string>& all,
                           std::string example, Field field, Parse parse, NameOf name_of) {
  std::string names;
  for (std::size_t i = 0; i < all.size(); ++i)
    names += (i == 0 ? "" : i + 1 == all.size() ? " or " : ", ") + show_quoted(all[i]);
  KeyEntry<Owner> k = key_entry<Owner>(std::move(path), "string", what + ": one of " + names, std::move(example));
  k.read = [names, field, parse](const toml::node* n, const toml::table*, const std::string& key, Owner& o) {
    if (!n) return;
    const std::string name = read_string(*n, key);
    const auto value = parse(name);
    if (!value) fail(key, show_quoted(name), "expected " + names);
    field(o) = *value;
  };
  k.write = value_writer<Owner>(k.name(), field, [name_of](auto value) { return show_quoted(name_of(value)); });
  return k;
}

// A key that may be unset (`field` gives a std::optional): written only when set.
template <class Owner, class Field, class Read, class Show>
KeyEntry<Owner> optional_value_key(std::string path, std::string type, std::string help, std::string example,
                                   Field field, Read read_value, Show show_value) {
  KeyEntry<Owner> k = key_entry<Owner>(std::move(path), std::move(type), std::move(help), std::move(example));
  k.presence = Presence::Optional;
  k.read = value_reader<Owner>(field, read_value);
  k.write = [name = k.name(), field, show_value](const Owner& o, std::ostream& os) {
    if (const auto& value = field(o)) os << name << " = " << show_value(*value) << "\n";
  };
  return k;
}

template <class Owner, class Field>
KeyEntry<Owner> optional_integer_key(std::string path, std::string help, std::string example, Field field) {
  return optional_value_key<Owner>(std::move(path), "integer", std::move(help), std::move(example), field,
                                   read_integer, show_integer);
}

template <class Owner, class Field>
KeyEntry<Owner> optional_number_key(std::string path, std::string help, std::string example, Field field) {
  KeyEntry<Owner> k = optional_value_key<Owner>(std::move(path), "float", std::move(help), std::move(example), field,
                                                read_number, show_float);
  k.invalid_examples = {"nan"};
  return k;
}

// An integer key with the range [least, most].
template <class Owner, class Field>
KeyEntry<Owner> bounded_integer_key(std::string path, std::string help, std::string example, Field field,
                                    std::int64_t least, std::int64_t most) {
  KeyEntry<Owner> k = integer_key<Owner>(std::move(path), std::move(help), std::move(example), field);
  k.invalid_examples = {std::to_string(least - 1), "2.5"};
  if (most < std::numeric_limits<std::int64_t>::max()) k.invalid_examples.push_back(std::to_string(most + 1));
  k.check = [field, least, most](const Owner& o, const std::string& key) {
    const std::int64_t value = field(o);
    if (value < least) fail(key, std::to_string(value), "must be at least " + std::to_string(least));
    if (value > most) fail(key, std::to_string(value), "must be at most " + std::to_string(most));
  };
  return k;
}

// `k` (a key of the Table struct) as a key of a scenario's optional table,
// `member` its std::optional<Table> in the Scenario: any of the table's keys
// (or the table, empty) makes the scenario carry one, the rest at their
// defaults; without it, none is written or checked.
template <class Table, class Member>
ScenarioKey in_optional_table(KeyEntry<Table> k, Member member) {
  ScenarioKey lifted = key_entry<Scenario>(k.path, k.type, k.help, k.example);
  lifted.presence = k.presence;
  lifted.invalid_examples = k.invalid_examples;
  lifted.read = [read = k.read, member](const toml::node* n, const toml::table* table, const std::string& key,
                                        Scenario& s) {
    if (!table) return;  // no such table
    auto& slot = member(s);
    if (!slot) slot.emplace();
    read(n, table, key, *slot);
  };
  lifted.write = [write = k.write, member](const Scenario& s, std::ostream& os) {
    if (const auto& slot = member(s)) write(*slot, os);
  };
  if (k.check)
    lifted.check = [check = k.check, member](const Scenario& s, const std::string& key) {
      if (const auto& slot = member(s)) check(*slot, key);
    };
  return lifted;
}

// Keys that apply only while `applies(owner)`: written and checked only then.
template <class Owner, class Predicate>
KeyEntry<Owner> only_when(KeyEntry<Owner> k, Predicate applies) {
  if (k.write)
    k.write = [write = std::move(k.write), applies](const Owner& o, std::ostream& os) {
      if (applies(o)) write(o, os);
    };
  if (k.check)
    k.check = [check = std::move(k.check), applies](const Owner& o, const std::string& key) {
      if (applies(o)) check(o, key);
    };
  return k;
}

}  // namespace swarmc::tomlio
