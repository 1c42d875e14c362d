#include "engine/model/key_table.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "kernels/core/units.hpp"

namespace vantage {
namespace {

// The degrees the radian field `rad` came from: the shortest decimal whose
// conversion gives back exactly `rad` (so 20 stays 20, not 19.999999999999996).
double degrees_of(double rad) {
  const double approx = rad_to_deg(rad);
  if (!std::isfinite(approx)) return approx;
  for (int digits = 1; digits <= 17; ++digits) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "%.*g", digits, approx);
    const double d = std::strtod(buf, nullptr);
    if (deg_to_rad(d) == rad) return d;
  }
  return approx;
}

}  // namespace

std::string format_number(double v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  if (std::isfinite(v) && s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string format_number(float v) {
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof(buf), v);
  std::string s(buf, res.ptr);
  if (std::isfinite(v) && s.find_first_of(".eEn") == std::string::npos) s += ".0";
  return s;
}

std::string range_text(const Range& r) {
  std::string text(r.lo_open ? "(" : "[");
  text += format_number(r.lo);
  text += ", ";
  text += format_number(r.hi);
  text += r.hi_open ? ")" : "]";
  return text;
}

bool in_range(double v, const Range& r) {
  if (!std::isfinite(v)) return false;
  if (r.lo_open ? !(v > r.lo) : !(v >= r.lo)) return false;
  if (r.hi_open ? !(v < r.hi) : !(v <= r.hi)) return false;
  return true;
}

void KeyTable::add(Key key) { keys_.push_back(std::move(key)); }

void KeyTable::real(std::string_view section, std::string_view name, double& field, Range range, std::string_view doc) {
  number<double, double>(
      Kind::real, section, name, field, range, doc, [](double v) { return v; },
      [](double v) {
        return std::pair{v, format_number(v)};
      });
}

void KeyTable::real(std::string_view section, std::string_view name, float& field, Range range, std::string_view doc) {
  number<float, double>(
      Kind::real, section, name, field, range, doc, [](double v) { return static_cast<float>(v); },
      [](float v) {
        return std::pair{static_cast<double>(v), format_number(v)};
      });
}

void KeyTable::degrees(std::string_view section, std::string_view name, double& field_rad, Range range_deg,
                       std::string_view doc) {
  number<double, double>(
      Kind::real, section, name, field_rad, range_deg, doc, [](double deg) { return deg_to_rad(deg); },
      [](double rad) {
        const double deg = degrees_of(rad);
        return std::pair{deg, format_number(deg)};
      });
}

void KeyTable::boolean(std::string_view section, std::string_view name, bool& field, std::string_view doc) {
  Key k;
  k.kind = Kind::boolean;
  k.section = section, k.name = name, k.doc = doc;
  k.allowed = "true | false";
  k.field = &field, k.field_size = sizeof(bool);
  bool* f = &field;
  k.text = [f] { return std::string(*f ? "true" : "false"); };
  k.set = [f](const KeyValue& v) -> std::string {
    *f = std::get<bool>(v);
    return "";
  };
  k.check = [] { return std::string(); };
  add(std::move(k));
}

void KeyTable::append(const KeyTable& other) {
  for (const Key& k : other.keys_) keys_.push_back(k);
}

const KeyTable::Key* KeyTable::find(std::string_view section, std::string_view name) const {
  for (const Key& k : keys_)
    if (k.section == section && k.name == name) return &k;
  return nullptr;
}

void KeyTable::validate(const std::string& source) const {
  for (const Key& k : keys_) {
    const std::string problem = k.check();
    if (!problem.empty()) throw ConfigError(source + ": key " + k.full_name() + problem);
  }
}

}  // namespace vantage
