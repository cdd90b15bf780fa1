#include "toml_reader.hpp"

#include <charconv>
#include <cmath>
#include <sstream>

namespace swarmc {

std::string show_number(double x) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, x);
  std::string s(buf, res.ptr);
  if (s.find_first_of(".eEna") == std::string::npos) s += ".0";
  return s;
}

std::string abbreviated(std::string_view text, std::size_t max_chars) {
  if (text.size() <= max_chars) return std::string(text);
  return std::string(text.substr(0, max_chars > 3 ? max_chars - 3 : 0)) + "...";
}

std::string NumberDomain::violation(double x) const {
  if (!std::isfinite(x)) return "must be finite";
  if (sign == Sign::Positive && !(x > 0.0)) return "must be positive";
  if (sign == Sign::NonNegative && !(x >= 0.0)) return "must not be negative";
  if (std::abs(x) > most) return "must be at most " + show_number(most) + " in magnitude";
  if (sign == Sign::Positive && x < least) return "must be at least " + show_number(least);
  return "";
}

std::string NumberDomain::violation(const Vec3& v) const {
  for (int a = 0; a < 3; ++a) {
    std::string why = violation(v[a]);
    if (!why.empty()) return why + (std::isfinite(v[a]) ? " (each component)" : "");
  }
  return "";
}

namespace tomlio {

void fail(const std::string& key, const std::string& value, const std::string& why) {
  throw ScenarioError(abbreviated(key) + " = " + abbreviated(value) + ": " + why);
}

void type_fail(const std::string& key, const toml::node& node, const std::string& why) {
  throw ScenarioTypeError(abbreviated(key) + " = " + show(node) + ": " + why);
}

void require_in(const NumberDomain& domain, const std::string& key, double x) {
  const std::string why = domain.violation(x);
  if (!why.empty()) fail(key, show(x), why);
}

void require_in(const NumberDomain& domain, const std::string& key, const Vec3& v) {
  const std::string why = domain.violation(v);
  if (!why.empty()) fail(key, show(v), why);
}

std::string show(double x) { return show_number(x); }

std::string show(const Vec3& v) {
  return "[" + show(v.x()) + ", " + show(v.y()) + ", " + show(v.z()) + "]";
}

std::string show(const toml::node& node) {
  std::string s;
  if (const auto* a = node.as_array()) {
    s = "[";
    for (std::size_t i = 0; i < a->size(); ++i) s += (i ? ", " : "") + show(*a->get(i));
    s += "]";
  } else if (const auto* t = node.as_table()) {
    s = "{";
    bool first = true;
    for (auto&& [k, v] : *t) {
      s += (first ? "" : ", ") + std::string(k.str()) + " = " + show(v);
      first = false;
    }
    s += "}";
  } else if (const auto* str = node.as_string()) {
    s = "\"" + str->get() + "\"";
  } else if (const auto* f = node.as_floating_point()) {
    s = show(f->get());
  } else if (const auto* i = node.as_integer()) {
    s = std::to_string(i->get());
  } else if (const auto* b = node.as_boolean()) {
    s = b->get() ? "true" : "false";
  } else {
    std::ostringstream os;
    node.visit([&](auto&& v) { os << v; });
    s = os.str();
  }
  return abbreviated(s);
}

double read_number(const toml::node& node, const std::string& key) {
  double x;
  if (node.is_integer())
    x = static_cast<double>(node.as_integer()->get());
  else if (node.is_floating_point())
    x = node.as_floating_point()->get();
  else
    type_fail(key, node, "expected a number");
  if (!std::isfinite(x)) fail(key, show(node), "must be finite");
  return x;
}

std::int64_t read_integer(const toml::node& node, const std::string& key) {
  if (!node.is_integer()) type_fail(key, node, "expected an integer");
  return node.as_integer()->get();
}

bool read_boolean(const toml::node& node, const std::string& key) {
  if (!node.is_boolean()) type_fail(key, node, "expected true or false");
  return node.as_boolean()->get();
}

std::string read_string(const toml::node& node, const std::string& key) {
  if (!node.is_string()) type_fail(key, node, "expected a string");
  return node.as_string()->get();
}

Vec3 read_vec3(const toml::node& node, const std::string& key) {
  const toml::array* a = node.as_array();
  if (!a) type_fail(key, node, "expected an array of 3 numbers");
  if (a->size() != 3) fail(key, show(node), "expected an array of 3 numbers");
  Vec3 v;
  for (int i = 0; i < 3; ++i) v[i] = read_number(*a->get(i), key);
  return v;
}

const toml::node* TableReader::get(const std::string& name) {
  seen_.insert(name);
  return table_.get(name);
}

const toml::table* TableReader::subtable(const std::string& name) {
  const toml::node* n = get(name);
  if (!n) return nullptr;
  if (!n->is_table()) type_fail(key(name), *n, "expected a table");
  return n->as_table();
}

void TableReader::reject_unknown() const {
  for (auto&& [k, v] : table_) {
    const std::string name(k.str());
    if (!seen_.count(name)) fail(key(name), show(v), "unknown key");
  }
}

}  // namespace tomlio
}  // namespace swarmc
