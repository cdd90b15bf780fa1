// Completeness of the scenario key table, generated from the table itself:
// every key reads a valid value, writes it back and rejects invalid ones
// with a message naming it.
#include <catch2/catch.hpp>
#include <regex>
#include <set>
#include <string>

#include "swarmc/scenario/scenario.hpp"
#include "test_scenario_error_of.hpp"
#include "swarmc/scenario/obstacle_keys.hpp"
#include "swarmc/scenario/scenario_keys.hpp"

using namespace swarmc;

namespace {

// A scenario text giving one key a value (TOML, as in the table's examples).
std::string text_with(const ScenarioKey& k, const std::string& value) {
  const std::string line = k.name() + " = " + value + "\n";
  // A robust table samples dispersions: it needs an [uncertainty] table beside it.
  const std::string needs = k.table() == "optimizer.robust" ? "[uncertainty]\n" : "";
  return k.table().empty() ? line : needs + "[" + k.table() + "]\n" + line;
}

constexpr const char* kObstacle = "[[obstacles]]\nposition = [5.0, 1.0, 2.0]\n";

std::string obstacle_text_with(const ObstacleKey& k, const std::string& value) {
  // The position is required: it is given once, by the key under test when that is it.
  const std::string line = k.path + " = " + value + "\n";
  return k.presence == Presence::Required ? "[[obstacles]]\n" + line : kObstacle + line;
}

std::string regex_escape(const std::string& s) {
  static const std::regex special(R"([.^$|()\[\]{}*+?\\])");
  return std::regex_replace(s, special, R"(\$&)");
}

// "key = ...", or an element's or an entry's own key ("key[1] = ...", "key.r = ...").
bool names_key(const std::string& message, const std::string& key) {
  const std::regex pattern(regex_escape(key) + R"((\[\d+\])?(\.\w+)? = )");
  return std::regex_search(message, pattern);
}

// The lines of one [table] (or [[table]]) section of a TOML text.
std::string section(const std::string& text, const std::string& header) {
  const auto start = text.find(header + "\n");
  if (start == std::string::npos) return "";
  const auto body = start + header.size() + 1;
  auto end = text.find("\n[", body);
  return text.substr(body, end == std::string::npos ? std::string::npos : end + 1 - body);
}

bool has_line_starting(const std::string& lines, const std::string& prefix) {
  return lines.rfind(prefix, 0) == 0 || lines.find("\n" + prefix) != std::string::npos;
}

}  // namespace

TEST_CASE("every scenario key round-trips a non-default value through to_toml", "[scenario][keys]") {
  const std::string defaults = to_toml(parse_scenario(""));
  for (const ScenarioKey& k : scenario_keys()) {
    INFO(k.path << " = " << k.example);
    REQUIRE(!k.example.empty());
    const Scenario s = parse_scenario(text_with(k, k.example));
    const std::string text = to_toml(s);
    CHECK(text != defaults);
    CHECK(to_toml(parse_scenario(text)) == text);
    switch (k.shape) {
      case KeyShape::Value: {
        const std::string header = k.table().empty() ? "" : "[" + k.table() + "]";
        CHECK(has_line_starting(section(text, header), k.name() + " = "));
        break;
      }
      case KeyShape::Table: CHECK(!section(text, "[" + k.path + "]").empty()); break;
      case KeyShape::ArrayOfTables: CHECK(!section(text, "[[" + k.path + "]]").empty()); break;
    }
  }
}

TEST_CASE("every scenario key with a domain rejects a value outside it, naming the key", "[scenario][keys]") {
  for (const ScenarioKey& k : scenario_keys()) {
    INFO(k.path);
    if (k.check) CHECK(!k.invalid_examples.empty());
    for (const std::string& bad : k.invalid_examples) {
      INFO(k.path << " = " << bad);
      const std::string err = error_of(text_with(k, bad));
      REQUIRE(!err.empty());
      CHECK(names_key(err, k.path));
    }
  }
}

TEST_CASE("every obstacle key round-trips and rejects invalid values", "[scenario][keys]") {
  const std::string plain = to_toml(parse_scenario(kObstacle));
  for (const ObstacleKey& k : obstacle_keys()) {
    INFO(k.path << " = " << k.example);
    const std::string text = to_toml(parse_scenario(obstacle_text_with(k, k.example)));
    CHECK(text != plain);
    CHECK(to_toml(parse_scenario(text)) == text);
    CHECK(has_line_starting(section(text, "[[obstacles]]"), k.path + " = "));
    if (k.check) CHECK(!k.invalid_examples.empty());
    for (const std::string& bad : k.invalid_examples) {
      INFO(k.path << " = " << bad);
      CHECK_THAT(error_of(obstacle_text_with(k, bad)), Catch::Contains("obstacles[0]." + k.path + " = "));
    }
    if (k.presence == Presence::Required)
      CHECK_THAT(error_of("[[obstacles]]\nC = 1.0\n"), Catch::Contains("obstacles[0]." + k.path + " = (missing)"));
  }
}

TEST_CASE("to_toml writes only keys of the table", "[scenario][keys]") {
  std::set<std::string> known;
  for (const ScenarioKey& k : scenario_keys()) known.insert(k.path);
  const Scenario s = parse_scenario(R"(
[[obstacles]]
position = [5.0, 1.0, 0.0]
[optimizer]
population = 7
bits = 12
mutation_rate = 0.02
elitism = 2
max_generations = 30
tolerance = 1e-4
)");
  const std::string text = to_toml(s);
  std::string table;
  std::size_t pos = 0, checked = 0;
  while (pos < text.size()) {
    const std::string line = text.substr(pos, text.find('\n', pos) - pos);
    pos += line.size() + 1;
    if (line.empty() || line[0] == ' ' || line[0] == ']') continue;
    if (line[0] == '[') {
      table = line.substr(line.find_first_not_of('['), line.find(']') - line.find_first_not_of('['));
      if (line.rfind("[[", 0) == 0) CHECK(known.count(table));  // [[obstacles]] is a key itself
      continue;
    }
    if (table == "obstacles" || table == "optimizer.bounds") continue;  // their entries have tables of their own
    const std::string path = table + "." + line.substr(0, line.find(" = "));
    INFO(path);
    CHECK(known.count(path));
    ++checked;
  }
  CHECK(checked > 30);
}

TEST_CASE("the key table is enumerable: unique paths, a type and one line of help each", "[scenario][keys]") {
  std::set<std::string> paths;
  for (const ScenarioKey& k : scenario_keys()) {
    INFO(k.path);
    CHECK(paths.insert(k.path).second);
    CHECK(!k.type.empty());
    CHECK(!k.help.empty());
    CHECK(k.help.find('\n') == std::string::npos);
    CHECK(k.read);
    CHECK(k.write);
  }
  CHECK(paths.count("potential.C_h"));
  CHECK(paths.count("simulation.rtol"));
  CHECK(paths.count("optimizer.population"));
}

TEST_CASE("fuel metrics by name", "[scenario][keys]") {
  for (const std::string& name : fuel_metric_names()) {
    const auto metric = parse_fuel_metric(name);
    REQUIRE(metric);
    CHECK(to_string(*metric) == name);
  }
  CHECK(fuel_metric_names().size() == 2);
  CHECK(to_string(FuelMetric::DeltaV) == std::string("delta_v"));
  CHECK(!parse_fuel_metric("joules"));
}

TEST_CASE("even output times", "[scenario]") {
  CHECK(even_output_times(3.0, 4) == std::vector<double>{0.0, 1.0, 2.0, 3.0});
  const std::vector<double> t = even_output_times(60.0, 601);
  CHECK(t == Scenario::paper().output_times());
  CHECK(t.back() == 60.0);
  CHECK(even_output_times(0.1 * 3, 7).back() == 0.1 * 3);  // exactly t_final, not a rounded product
}
