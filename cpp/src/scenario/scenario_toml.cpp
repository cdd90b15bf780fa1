// Reading and writing a scenario's TOML by walking scenario_keys(): the
// tables opened and closed in the key list's order, each key's reader and
// writer, and the checks of the scenario read.
#include "swarmc/scenario/scenario_toml.hpp"

#include <algorithm>
#include <map>
#include <memory>
#include <sstream>

#include "swarmc/scenario/scenario_keys.hpp"
#include "toml_reader.hpp"

namespace swarmc {

namespace {
using tomlio::TableReader;

std::string parent_of(const std::string& table) {
  const auto dot = table.rfind('.');
  return dot == std::string::npos ? std::string() : table.substr(0, dot);
}

// The tables the keys live in, opened as the first key inside each is read
// and closed (their unknown keys rejected) after the last one, so that errors
// come in the order of the key list.
class OpenTables {
 public:
  OpenTables(const toml::table& root, const std::vector<ScenarioKey>& keys) {
    readers_[""] = std::make_unique<TableReader>(root, "");
    for (std::size_t i = 0; i < keys.size(); ++i) {
      std::string table = keys[i].table();
      for (;; table = parent_of(table)) {
        last_key_[table] = i;
        if (table.empty()) break;
      }
    }
  }

  // The reader of a table, or nullptr when the TOML has no such table.
  TableReader* reader(const std::string& table) {
    auto it = readers_.find(table);
    if (it != readers_.end()) return it->second.get();
    TableReader* parent = reader(parent_of(table));
    const toml::table* t = parent ? parent->subtable(table.substr(table.rfind('.') + 1)) : nullptr;
    auto& slot = readers_[table];
    if (t) slot = std::make_unique<TableReader>(*t, table);
    return slot.get();
  }

  // Rejects the unknown keys of the tables whose last key is key `i`, innermost first.
  void close_after(std::size_t i) {
    std::vector<std::string> done;
    for (const auto& [table, last] : last_key_)
      if (last == i) done.push_back(table);
    std::sort(done.begin(), done.end(), [](const std::string& a, const std::string& b) { return a.size() > b.size(); });
    for (const std::string& table : done)
      if (TableReader* r = reader(table)) r->reject_unknown();
  }

 private:
  std::map<std::string, std::unique_ptr<TableReader>> readers_;
  std::map<std::string, std::size_t> last_key_;
};

void read_keys(const toml::table& root, Scenario& s) {
  const std::vector<ScenarioKey>& keys = scenario_keys();
  OpenTables tables(root, keys);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const ScenarioKey& k = keys[i];
    TableReader* table = tables.reader(k.table());
    const toml::node* value = table ? table->get(k.name()) : nullptr;
    k.read(value, table ? &table->table() : nullptr, k.path, s);
    tables.close_after(i);
  }
}

// Writes the keys, each table's header before its first written key.
class TomlWriter {
 public:
  void write(const ScenarioKey& k, const Scenario& s) {
    std::ostringstream value;
    k.write(s, value);
    const std::string text = value.str();
    switch (k.shape) {
      case KeyShape::Value:
        if (text.empty()) return;
        if (k.table() != current_) header(k.table());
        break;
      case KeyShape::Table:
        header(k.path);
        break;
      case KeyShape::ArrayOfTables:  // the writer writes each [[path]] itself
        if (!text.empty()) current_ = k.path;
        break;
    }
    os_ << text;
  }
  std::string text() const { return os_.str(); }

 private:
  void header(const std::string& table) {
    const bool top_level = table.find('.') == std::string::npos;
    if (top_level && os_.tellp() > 0) os_ << "\n";
    os_ << "[" << table << "]\n";
    current_ = table;
  }

  std::ostringstream os_;
  std::string current_;
};

}  // namespace

Scenario scenario_from_table(const toml::table& table) {
  Scenario s = Scenario::paper();
  read_keys(table, s);
  if (!s.explicit_positions) {
    // Validate the circle before placing craft on it.
    for (const ScenarioKey& k : scenario_keys())
      if (k.check && k.path.rfind("swarm.launch.", 0) == 0) k.check(s, k.path);
    s.positions = launch_positions(s.launch, s.positions.size());
  }
  s.validate();
  return s;
}

toml::table parse_scenario_table(std::string_view text, std::string_view source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream os;
    os << source << ":" << e.source().begin.line << ":" << e.source().begin.column
       << ": TOML syntax error: " << e.description();
    throw ScenarioError(os.str());
  }
}

Scenario parse_scenario(std::string_view text, std::string_view source) {
  return scenario_from_table(parse_scenario_table(text, source));
}

toml::table load_scenario_table(const std::string& path) {
  return parse_scenario_table(read_scenario_file(path), path);
}

Scenario load_scenario(const std::string& path) { return scenario_from_table(load_scenario_table(path)); }

std::string to_toml(const Scenario& s) {
  TomlWriter writer;
  for (const ScenarioKey& k : scenario_keys()) writer.write(k, s);
  return writer.text();
}

}  // namespace swarmc
