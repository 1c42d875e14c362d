#include "engine/config/config_file.hpp"

#include <set>
#include <sstream>

#include <toml++/toml.h>

namespace vantage {
namespace {

std::string where(const std::string& source, const toml::source_region* region) {
  if (region != nullptr && region->begin.line > 0) return source + ":" + std::to_string(region->begin.line);
  return source;
}

std::string type_name(const toml::node& n) {
  switch (n.type()) {
    case toml::node_type::string: return "a string";
    case toml::node_type::integer: return "an integer";
    case toml::node_type::floating_point: return "a number";
    case toml::node_type::boolean: return "a boolean";
    case toml::node_type::table: return "a table";
    case toml::node_type::array: return "an array";
    default: return "a date or time";
  }
}

// The node as the value a key of `kind` takes, or the type it must have.
bool value_of(const toml::node& node, KeyTable::Kind kind, KeyValue& out, const char*& expected) {
  switch (kind) {
    case KeyTable::Kind::real:
      expected = "a number";
      if (node.is_integer()) return out = *node.value<std::int64_t>(), true;
      if (node.is_floating_point()) return out = *node.value<double>(), true;
      return false;
    case KeyTable::Kind::integer:
      expected = "an integer";
      if (node.is_integer()) return out = *node.value<std::int64_t>(), true;
      return false;
    case KeyTable::Kind::boolean:
      expected = "true or false";
      if (node.is_boolean()) return out = *node.value<bool>(), true;
      return false;
    case KeyTable::Kind::choice:
      expected = "a string";
      if (node.is_string()) return out = *node.value<std::string>(), true;
      return false;
  }
  return false;
}

}  // namespace

void read_toml(const std::string& text, const std::string& source, const KeyTable& table) {
  toml::table root;
  try {
    root = toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(where(source, &e.source()) + ": " + std::string(e.description()));
  }
  std::set<std::string> sections;
  for (const auto& key : table.keys()) sections.insert(key.section);
  for (auto&& [sec_key, sec_node] : root) {
    const std::string sec(sec_key.str());
    if (!sections.count(sec)) throw ConfigError(where(source, &sec_key.source()) + ": unknown key " + sec);
    if (!sec_node.is_table())
      throw ConfigError(where(source, &sec_node.source()) + ": key " + sec + " must be a table [" + sec + "], got " +
                        type_name(sec_node));
    for (auto&& [name, node] : *sec_node.as_table()) {
      const KeyTable::Key* key = table.find(sec, name.str());
      if (key == nullptr)
        throw ConfigError(where(source, &name.source()) + ": unknown key " + sec + "." + std::string(name.str()));
      const std::string at = where(source, &node.source()) + ": key " + key->full_name();
      KeyValue value;
      const char* expected = "";
      if (!value_of(node, key->kind, value, expected))
        throw ConfigError(at + " must be " + expected + ", got " + type_name(node));
      const std::string problem = key->set(value);
      if (!problem.empty()) throw ConfigError(at + problem);
    }
  }
}

std::string write_toml(const KeyTable& table) {
  std::ostringstream out;
  out << "# vantage configuration. Every key is optional; the values below are the defaults\n"
         "# (the paper's Table I where it gives one). Unknown keys, wrong types and values\n"
         "# outside the range shown are errors naming the key.\n";
  std::string current;
  for (const auto& key : table.keys()) {
    if (key.section != current) {
      current = key.section;
      out << "\n[" << current << "]\n";
    }
    out << "# " << key.doc << "; " << key.allowed << "\n";
    out << key.name << " = " << key.text() << "\n";
  }
  return out.str();
}

std::string write_reference(const KeyTable& table) {
  std::ostringstream out;
  std::string current;
  for (const auto& key : table.keys()) {
    if (key.section != current) {
      current = key.section;
      out << "\n## [" << current << "]\n\n| key | default | allowed | meaning |\n|---|---|---|---|\n";
    }
    std::string doc = key.doc;
    for (std::size_t at = doc.find('|'); at != std::string::npos; at = doc.find('|', at + 2)) doc.replace(at, 1, "\\|");
    std::string allowed = key.allowed;
    for (std::size_t at = allowed.find('|'); at != std::string::npos; at = allowed.find('|', at + 2))
      allowed.replace(at, 1, "\\|");
    out << "| `" << key.name << "` | `" << key.text() << "` | " << allowed << " | " << doc << " |\n";
  }
  return out.str();
}

}  // namespace vantage
