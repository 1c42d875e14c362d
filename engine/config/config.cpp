#include "engine/config/config.hpp"

#include <charconv>
#include <cmath>
#include <set>
#include <sstream>
#include <string_view>
#include <type_traits>
#include <utility>

#include <toml++/toml.h>

#include "engine/config/config_keys.hpp"

namespace vantage {
namespace {

using config_detail::Choices;
using config_detail::Range;
using config_detail::visit_keys;

std::string format_number(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  if (std::isfinite(v) && s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string where(const std::string& source, const toml::source_region* region) {
  if (region != nullptr && region->begin.line > 0)
    return source + ":" + std::to_string(region->begin.line);
  return source;
}

std::string range_text(const Range& r) {
  return std::string(r.lo_open ? "(" : "[") + format_number(r.lo) + ", " + format_number(r.hi) +
         (r.hi_open ? ")" : "]");
}

bool in_range(double v, const Range& r) {
  if (!std::isfinite(v)) return false;
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return false;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return false;
  return true;
}

template <class T>
std::string value_text(const T& v) {
  if constexpr (std::is_same_v<T, std::string>) return "\"" + v + "\"";
  else if constexpr (std::is_same_v<T, bool>) return v ? "true" : "false";
  else if constexpr (std::is_floating_point_v<T>) return format_number(v);
  else return std::to_string(v);
}

// Throws when a field's value breaks its range or choice list.
template <class T, class Spec>
void check(const std::string& at, std::string_view section, std::string_view name, const T& value,
           const Spec& spec) {
  const std::string key = std::string(section) + "." + std::string(name);
  if constexpr (std::is_same_v<T, std::string>) {
    for (auto choice : spec)
      if (value == choice) return;
    std::string list;
    for (auto choice : spec) list += (list.empty() ? "" : ", ") + std::string(choice);
    throw ConfigError(at + ": key " + key + " = " + value_text(value) + " is not one of " + list);
  } else if constexpr (std::is_same_v<T, bool>) {
    (void)spec;
  } else {
    if (!in_range(static_cast<double>(value), spec))
      throw ConfigError(at + ": key " + key + " = " + value_text(value) + " is out of range " +
                        range_text(spec));
  }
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

// Reads one field from its TOML node, with the type and range checks.
template <class T, class Spec>
void assign(const std::string& source, std::string_view section, std::string_view name,
            const toml::node& node, T& field, const Spec& spec) {
  const std::string at = where(source, &node.source());
  const std::string key = std::string(section) + "." + std::string(name);
  auto wrong = [&](const char* expected) {
    return ConfigError(at + ": key " + key + " must be " + expected + ", got " + type_name(node));
  };
  if constexpr (std::is_same_v<T, std::string>) {
    if (!node.is_string()) throw wrong("a string");
    field = *node.value<std::string>();
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!node.is_boolean()) throw wrong("true or false");
    field = *node.value<bool>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (!node.is_number()) throw wrong("a number");
    const double v = *node.value<double>();
    if (!in_range(v, spec))
      throw ConfigError(at + ": key " + key + " = " + format_number(v) + " is out of range " +
                        range_text(spec));
    field = v;
  } else {
    if (!node.is_integer()) throw wrong("an integer");
    const std::int64_t v = *node.value<std::int64_t>();
    if (!in_range(static_cast<double>(v), spec))
      throw ConfigError(at + ": key " + key + " = " + std::to_string(v) + " is out of range " +
                        range_text(spec));
    field = static_cast<T>(v);
  }
  check(at, section, name, field, spec);
}

void check_cross_keys(const Config& c, const std::string& source) {
  if (!(c.sensor.min_range_m < c.sensor.max_range_m))
    throw ConfigError(source + ": key sensor.min_range_m = " + format_number(c.sensor.min_range_m) +
                      " must be below sensor.max_range_m = " + format_number(c.sensor.max_range_m));
  if (!(c.analysis.gamma_min < c.analysis.gamma_max))
    throw ConfigError(source + ": key analysis.gamma_min = " + format_number(c.analysis.gamma_min) +
                      " must be below analysis.gamma_max = " + format_number(c.analysis.gamma_max));
  if (c.analysis.steep_angle_deg < c.robot.max_slope_deg)
    throw ConfigError(source + ": key analysis.steep_angle_deg = " + format_number(c.analysis.steep_angle_deg) +
                      " must not be below robot.max_slope_deg = " + format_number(c.robot.max_slope_deg));
  if (c.analysis.omega_a + c.analysis.omega_n <= 0.0)
    throw ConfigError(source + ": keys analysis.omega_a and analysis.omega_n are both 0; (10) needs one");
  if (c.planner.candidate_min_radius_m >= c.planner.candidate_radius_m)
    throw ConfigError(source + ": key planner.candidate_min_radius_m = " + format_number(c.planner.candidate_min_radius_m) +
                      " must be below planner.candidate_radius_m = " + format_number(c.planner.candidate_radius_m));
  if (c.planner.w_A + c.planner.w_Q + c.planner.w_O <= 0.0)
    throw ConfigError(source + ": keys planner.w_A, w_Q and w_O are all 0; (1) would rate every target alike");
}

}  // namespace

void validate(const Config& config, const std::string& source) {
  visit_keys(config, [&](std::string_view section, std::string_view name, const auto& field,
                         const auto& spec, std::string_view) { check(source, section, name, field, spec); });
  check_cross_keys(config, source);
}

Config parse_config(const std::string& toml_text, const std::string& source) {
  toml::table root;
  try {
    root = toml::parse(toml_text, source);
  } catch (const toml::parse_error& e) {
    throw ConfigError(where(source, &e.source()) + ": " + std::string(e.description()));
  }
  Config c;
  std::set<std::string> sections;
  std::set<std::string> known;
  visit_keys(c, [&](std::string_view section, std::string_view name, auto& field, const auto& spec, std::string_view) {
    sections.emplace(section);
    known.emplace(std::string(section) + "." + std::string(name));
    const toml::node* table = root.get(section);
    if (table == nullptr || !table->is_table()) return;
    if (const toml::node* node = table->as_table()->get(name))
      assign(source, section, name, *node, field, spec);
  });
  for (auto&& [sec_key, sec_node] : root) {
    const std::string sec(sec_key.str());
    if (!sections.count(sec))
      throw ConfigError(where(source, &sec_key.source()) + ": unknown key " + sec);
    if (!sec_node.is_table())
      throw ConfigError(where(source, &sec_node.source()) + ": key " + sec + " must be a table [" + sec +
                        "], got " + type_name(sec_node));
    for (auto&& [key, node] : *sec_node.as_table()) {
      const std::string full = sec + "." + std::string(key.str());
      if (!known.count(full)) throw ConfigError(where(source, &key.source()) + ": unknown key " + full);
      (void)node;
    }
  }
  check_cross_keys(c, source);
  return c;
}

std::string to_toml(const Config& config) {
  std::ostringstream out;
  out << "# vantage configuration. Every key is optional; the values below are the defaults\n"
         "# (the paper's Table I where it gives one). Unknown keys, wrong types and values\n"
         "# outside the range shown are errors naming the key.\n";
  std::string current;
  visit_keys(config, [&](std::string_view section, std::string_view name, const auto& field,
                         const auto& spec, std::string_view doc) {
    if (section != current) {
      current = std::string(section);
      out << "\n[" << current << "]\n";
    }
    using T = std::decay_t<decltype(field)>;
    std::string allowed;
    if constexpr (std::is_same_v<T, std::string>) {
      for (auto choice : spec) allowed += (allowed.empty() ? "" : " | ") + std::string(choice);
    } else if constexpr (std::is_same_v<T, bool>) {
      allowed = "true | false";
    } else {
      allowed = range_text(spec);
    }
    out << "# " << doc << "; " << allowed << "\n";
    out << name << " = " << value_text(field) << "\n";
  });
  return out.str();
}

void set_weights(Config& config, const std::string& csv, const std::string& source) {
  double w[4];
  std::size_t begin = 0;
  for (int i = 0; i < 4; ++i) {
    const std::size_t end = csv.find(',', begin);
    const bool last = i == 3;
    if ((end == std::string::npos) != last)
      throw ConfigError(source + ": expected four weights wA,wQ,wO,wC, got \"" + csv + "\"");
    const std::string item = csv.substr(begin, last ? std::string::npos : end - begin);
    const char* first = item.data();
    const char* stop = item.data() + item.size();
    auto res = std::from_chars(first, stop, w[i]);
    if (item.empty() || res.ec != std::errc() || res.ptr != stop)
      throw ConfigError(source + ": weight " + std::to_string(i + 1) + " of \"" + csv +
                        "\" is not a number: \"" + item + "\"");
    begin = end + 1;
  }
  Config updated = config;
  updated.planner.w_A = w[0];
  updated.planner.w_Q = w[1];
  updated.planner.w_O = w[2];
  updated.planner.w_C = w[3];
  validate(updated, source);
  config = updated;
}

bool operator==(const Config& a, const Config& b) { return to_toml(a) == to_toml(b); }

}  // namespace vantage
