// The vocabulary of configuration keys. A key binds one TOML `section.name` to
// one field of a parameter struct, with its unit, its valid range or choices
// and a line of documentation; a KeyTable is the list of those bindings over
// one object. The engine's table (engine/config) and the simulator's
// (drivers/sim) are written with it, so one reader, one writer and one
// generated reference serve both (engine/config/config_file.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

namespace vantage {

// Bad configuration: the message names the source (file or option), the line
// when known, the key and the offending value.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Closed [lo, hi] unless an end is marked open.
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
};

// An upper end meaning "no practical limit".
inline constexpr double unbounded = 1e9;

// One allowed spelling of an enum key and the value it stands for.
template <class E>
struct Choice {
  const char* name;
  E value;
};

// A value as a configuration file gives it: booleans, integers, numbers
// (reals), strings (choices).
using KeyValue = std::variant<bool, std::int64_t, double, std::string>;

class KeyTable {
 public:
  enum class Kind { real, integer, boolean, choice };

  struct Key {
    std::string section, name, doc;
    Kind kind = Kind::real;
    std::string allowed;          // "[0.0, 1.0]", "true | false", "nbv | greedy | frontier"
    const void* field = nullptr;  // the bound field's bytes, for tests of the binding
    std::size_t field_size = 0;
    std::function<std::string()> text;  // the field's value as a TOML literal
    // Sets the field from a value of the key's kind (a real also takes an
    // integer); returns "" or what is wrong (" = 2.0 is out of range [0.0,
    // 1.0]"), leaving the field as it was.
    std::function<std::string(const KeyValue&)> set;
    // "" when the field's current value is allowed, else what is wrong.
    std::function<std::string()> check;

    std::string full_name() const { return section + "." + name; }
  };

  void real(std::string_view section, std::string_view name, double& field, Range range, std::string_view doc);
  void real(std::string_view section, std::string_view name, float& field, Range range, std::string_view doc);
  // The key is in degrees, the field in radians; the range is in degrees.
  void degrees(std::string_view section, std::string_view name, double& field_rad, Range range_deg,
               std::string_view doc);
  template <class I>
  requires std::is_integral_v<I> &&
      (!std::is_same_v<I, bool>)void integer(std::string_view section, std::string_view name, I& field, Range range,
                                             std::string_view doc);
  void boolean(std::string_view section, std::string_view name, bool& field, std::string_view doc);
  template <class E>
  void choice(std::string_view section, std::string_view name, E& field, std::initializer_list<Choice<E>> choices,
              std::string_view doc);

  // The keys of `other` after these (e.g. the simulator's after the engine's).
  void append(const KeyTable& other);

  const std::vector<Key>& keys() const { return keys_; }
  const Key* find(std::string_view section, std::string_view name) const;

  // Throws ConfigError "source: key s.n = v is out of range [lo, hi]" for the
  // first field whose value its key does not allow.
  void validate(const std::string& source) const;

 private:
  void add(Key key);
  // A numeric key: a file value v (a double, or an integer for integer
  // keys) in `range` is stored as to_field(v); shown(field) gives the value
  // the range is checked on and its TOML text.
  template <class T, class V, class ToField, class Shown>
  void number(Kind kind, std::string_view section, std::string_view name, T& field, Range range, std::string_view doc,
              ToField to_field, Shown shown);
  std::vector<Key> keys_;
};

// Shortest text that reads back to the same double, with ".0" on integers.
std::string format_number(double v);
// The same for a float (the shortest text that reads back to the same float).
std::string format_number(float v);
std::string range_text(const Range& r);
bool in_range(double v, const Range& r);
inline std::string text_of(double v) { return format_number(v); }
inline std::string text_of(std::int64_t v) { return std::to_string(v); }

template <class T, class V, class ToField, class Shown>
void KeyTable::number(Kind kind, std::string_view section, std::string_view name, T& field, Range range,
                      std::string_view doc, ToField to_field, Shown shown) {
  Key k;
  k.kind = kind;
  k.section = section, k.name = name, k.doc = doc;
  k.allowed = range_text(range);
  k.field = &field, k.field_size = sizeof(T);
  T* f = &field;
  k.text = [f, shown] { return shown(*f).second; };
  k.set = [f, range, to_field](const KeyValue& value) -> std::string {
    V v;
    if constexpr (std::is_same_v<V, double>)
      v = std::holds_alternative<double>(value) ? std::get<double>(value)
                                                : static_cast<double>(std::get<std::int64_t>(value));
    else
      v = std::get<std::int64_t>(value);
    if (!in_range(static_cast<double>(v), range)) return " = " + text_of(v) + " is out of range " + range_text(range);
    *f = to_field(v);
    return "";
  };
  k.check = [f, range, shown]() -> std::string {
    const auto [v, text] = shown(*f);
    return in_range(v, range) ? "" : " = " + text + " is out of range " + range_text(range);
  };
  add(std::move(k));
}

template <class I>
requires std::is_integral_v<I> &&
    (!std::is_same_v<I, bool>)void KeyTable::integer(std::string_view section, std::string_view name, I& field,
                                                     Range range, std::string_view doc) {
  number<I, std::int64_t>(
      Kind::integer, section, name, field, range, doc, [](std::int64_t v) { return static_cast<I>(v); },
      [](I v) {
        return std::pair{static_cast<double>(v), std::to_string(v)};
      });
}

template <class E>
void KeyTable::choice(std::string_view section, std::string_view name, E& field,
                      std::initializer_list<Choice<E>> choices, std::string_view doc) {
  Key k;
  k.kind = Kind::choice;
  k.section = section, k.name = name, k.doc = doc;
  std::vector<Choice<E>> list(choices);
  std::string names;
  for (const auto& c : list) k.allowed += (k.allowed.empty() ? "" : " | ") + std::string(c.name);
  for (const auto& c : list) names += (names.empty() ? "" : ", ") + std::string(c.name);
  k.field = &field, k.field_size = sizeof(E);
  E* f = &field;
  k.text = [f, list] {
    for (const auto& c : list)
      if (c.value == *f) return "\"" + std::string(c.name) + "\"";
    return std::string("\"?\"");
  };
  k.set = [f, list, names](const KeyValue& v) -> std::string {
    const std::string& s = std::get<std::string>(v);
    for (const auto& c : list)
      if (s == c.name) {
        *f = c.value;
        return "";
      }
    return " = \"" + s + "\" is not one of " + names;
  };
  k.check = [f, list, names]() -> std::string {
    for (const auto& c : list)
      if (c.value == *f) return "";
    return " = " + std::to_string(static_cast<long long>(*f)) + " is not one of " + names;
  };
  add(std::move(k));
}

}  // namespace vantage
