// The key table is the one source of every parameter: each key binds one
// field and nothing else, its TOML round-trips, the stages' shared values
// follow [sensor] and [robot], and the shipped defaults and the configuration
// reference are generated from it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "engine/config/config_file.hpp"
#include "engine/simulation/run_config.hpp"
#include "kernels/core/units.hpp"

namespace vantage {
namespace {

static_assert(std::is_trivially_copyable_v<RunConfig>, "the sentinel test compares configurations byte by byte");

RunConfig copy_of(const RunConfig& c) {
  RunConfig out;
  std::memcpy(static_cast<void*>(&out), &c, sizeof out);  // padding too, so bytes compare
  return out;
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Values in the key's range other than its current one, as TOML literals.
std::vector<std::string> sentinels(const KeyTable::Key& key) {
  std::vector<std::string> out;
  const std::string now = key.text();
  switch (key.kind) {
    case KeyTable::Kind::boolean: out.push_back(now == "true" ? "false" : "true"); break;
    case KeyTable::Kind::choice: {
      std::string allowed = key.allowed;
      for (std::size_t at = 0; at <= allowed.size();) {
        std::size_t end = allowed.find(" | ", at);
        if (end == std::string::npos) end = allowed.size();
        std::string name(1, '"');
        name += allowed.substr(at, end - at);
        name += '"';
        if (name != now) out.push_back(name);
        at = end + 3;
      }
      break;
    }
    case KeyTable::Kind::integer:
    case KeyTable::Kind::real: {
      // allowed is "[lo, hi]" with either end open: "(" or ")".
      const bool lo_open = key.allowed.front() == '(', hi_open = key.allowed.back() == ')';
      const std::size_t comma = key.allowed.find(", ");
      const double lo = std::stod(key.allowed.substr(1, comma - 1));
      const double hi = std::stod(key.allowed.substr(comma + 2, key.allowed.size() - comma - 3));
      const double v = std::stod(now);
      std::vector<double> tries = {v * 1.5, v * 0.5, v + 1.0, v - 1.0, lo + 0.25 * (hi - lo), 0.5 * (lo + hi)};
      if (!lo_open) tries.push_back(lo);
      if (!hi_open) tries.push_back(hi);
      for (double t : tries) {
        if (key.kind == KeyTable::Kind::integer) t = std::round(t);
        if (!(lo_open ? t > lo : t >= lo) || !(hi_open ? t < hi : t <= hi) || t == v) continue;
        if (key.kind == KeyTable::Kind::integer) {
          out.push_back(std::to_string(static_cast<long long>(t)));
        } else {
          out.push_back(format_number(t));
        }
      }
      break;
    }
  }
  return out;
}

// Every key: a sentinel value read from TOML changes the bytes of the field
// the key binds and no other byte of the configuration, and the result
// round-trips through to_toml. Keys bind distinct fields inside it.
TEST(ConfigKeys, EverySentinelReachesItsFieldAndOnlyIt) {
  RunConfig base;
  derive(base);
  base = copy_of(base);
  RunConfig probe = copy_of(base);
  const KeyTable table = run_config_keys(probe);
  ASSERT_GT(table.keys().size(), 90u);
  std::set<std::string> names;
  std::set<std::size_t> offsets;
  const auto* begin = reinterpret_cast<const unsigned char*>(&probe);
  for (const KeyTable::Key& key : table.keys()) {
    SCOPED_TRACE(key.full_name());
    EXPECT_TRUE(names.insert(key.full_name()).second) << "key listed twice";
    const auto* field = static_cast<const unsigned char*>(key.field);
    ASSERT_GE(field, begin);
    ASSERT_LE(field + key.field_size, begin + sizeof probe);
    const std::size_t offset = static_cast<std::size_t>(field - begin);
    EXPECT_TRUE(offsets.insert(offset).second) << "two keys bind one field";
    bool reached = false;
    for (const std::string& literal : sentinels(key)) {
      RunConfig c = copy_of(base);
      try {
        read_toml("[" + key.section + "]\n" + key.name + " = " + literal + "\n", "sentinel.toml", run_config_keys(c));
        validate(c, "sentinel.toml");
      } catch (const ConfigError&) {
        continue;  // a rule between keys refuses this one; try the next
      }
      const auto* a = reinterpret_cast<const unsigned char*>(&base);
      const auto* b = reinterpret_cast<const unsigned char*>(&c);
      std::size_t changed = 0, outside = 0;
      for (std::size_t i = 0; i < sizeof c; ++i)
        if (a[i] != b[i]) {
          ++changed;
          if (i < offset || i >= offset + key.field_size) ++outside;
        }
      EXPECT_GT(changed, 0u) << literal << " left every byte as it was";
      EXPECT_EQ(outside, 0u) << literal << " changed bytes outside the key's field";
      RunConfig back = copy_of(base);
      read_toml(to_toml(c), "roundtrip.toml", run_config_keys(back));
      EXPECT_EQ(std::memcmp(&back, &c, sizeof c), 0) << literal << " does not round-trip through TOML";
      reached = true;
      break;
    }
    EXPECT_TRUE(reached) << "no sentinel value was accepted (allowed " << key.allowed << ")";
  }
}

// A default-constructed configuration is already derived: no shared value has
// a second default that disagrees with [sensor] or [robot].
TEST(ConfigKeys, DefaultsAreDerived) {
  RunConfig a;
  RunConfig b = copy_of(a);
  derive(b);
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0);
}

TEST(ConfigKeys, SharedValuesFollowTheSensorAndTheRobot) {
  const RunConfig c = parse_run_config(
      "[sensor]\nheight_m = 1.5\nmax_range_m = 30.0\nmin_range_m = 0.7\nres_p_deg = 0.25\nfan_deg = 180.0\n"
      "[robot]\nmax_slope_deg = 25.0\nheight_m = 1.6\nmax_step_m = 0.3\nbackup_m = 0.5\n"
      "[analysis]\na_max_m2 = 0.004\nomega_a = 0.8\n[planner]\nmin_navigability = 0.7\nwalled_in_margin_m = 0.5\n"
      "[sim]\nturret_sweep_deg = 360.0\n",
      "shared.toml");
  const Config& e = c.engine;
  EXPECT_EQ(e.analysis.sensor_height_m, 1.5);
  EXPECT_EQ(e.planner.view.sensor_height_m, 1.5);
  EXPECT_EQ(e.planner.walled_in.wall_height_m, 2.0);
  EXPECT_EQ(c.sim.base.sensor_height_m, 1.5);
  EXPECT_EQ(e.planner.view.range_m, 30.0);
  EXPECT_EQ(e.slam.icp.source_voxel.max_range_m, 30.0);
  EXPECT_EQ(e.slam.icp.target_voxel.min_range_m, 0.7);
  EXPECT_EQ(c.sim.laser.max_range_m, 30.0);
  EXPECT_EQ(e.analysis.profile_step_rad, deg_to_rad(0.25));
  EXPECT_EQ(e.analysis.mesh.angular_step_rad, deg_to_rad(0.5));  // the larger of the two steps
  EXPECT_EQ(e.planner.view.res_p_rad, deg_to_rad(0.25));
  EXPECT_EQ(c.sim.turret.step_deg, 0.25);
  EXPECT_EQ(c.sim.turret.sweep_deg, 360.0);
  EXPECT_EQ(e.planner.view.fan_min_elevation_rad, deg_to_rad(0.0));
  EXPECT_EQ(c.sim.laser.fan_deg, 180.0);
  EXPECT_EQ(e.analysis.ground.climb_angle_rad, deg_to_rad(25.0));
  EXPECT_EQ(e.analysis.obstacle.flat_angle_rad, deg_to_rad(25.0));
  EXPECT_EQ(e.planner.path.theta_max_rad, deg_to_rad(25.0));
  EXPECT_EQ(c.sim.base.max_slope_deg, 25.0);
  EXPECT_EQ(e.analysis.obstacle.robot_height_m, 1.6);
  EXPECT_EQ(e.analysis.obstacle.ledge_step_m, 0.3);
  EXPECT_EQ(c.sim.base.max_step_m, 0.3);
  EXPECT_EQ(e.session.base_backup_m, 0.5);
  EXPECT_EQ(c.sim.base.backup_m, 0.5);
  EXPECT_EQ(e.planner.view.a_max_m2, 0.004);
  EXPECT_EQ(e.planner.view.omega_a, 0.8);
  EXPECT_EQ(e.planner.candidates.min_navigability, 0.7f);
  EXPECT_EQ(e.planner.path.min_navigability, 0.7f);
}

TEST(ConfigKeys, DegreeKeysKeepTheirDegrees) {
  RunConfig c;
  KeyTable t = run_config_keys(c);
  EXPECT_EQ(t.find("analysis", "steep_angle_deg")->text(), "30.0");
  EXPECT_EQ(t.find("analysis", "steep_angle_deg")->set(KeyValue{34.2}), "");
  EXPECT_EQ(c.engine.analysis.obstacle.steep_angle_rad, deg_to_rad(34.2));
  EXPECT_EQ(t.find("analysis", "steep_angle_deg")->text(), "34.2");
  EXPECT_NE(t.find("analysis", "steep_angle_deg")->set(KeyValue{0.0}), "");  // (0, 90]
  EXPECT_EQ(c.engine.analysis.obstacle.steep_angle_rad, deg_to_rad(34.2));   // a refused value changes nothing
}

TEST(ConfigKeys, ShippedDefaultsFileIsTheGeneratedOne) {
  const std::string text = read_file(std::string(VANTAGE_SOURCE_DIR) + "/engine/config/defaults.toml");
  RunConfig defaults;
  EXPECT_EQ(text, to_toml(defaults)) << "regenerate it: vantage config > engine/config/defaults.toml";
  // Read back, every key holds its default again (the texts print each value exactly).
  EXPECT_EQ(to_toml(parse_run_config(text, "defaults.toml")), text);
}

TEST(ConfigKeys, ConfigurationReferenceIsTheGeneratedOne) {
  const std::string doc = read_file(std::string(VANTAGE_SOURCE_DIR) + "/docs/configuration.md");
  RunConfig defaults;
  const std::string tables = write_reference(run_config_keys(defaults));
  EXPECT_NE(doc.find(tables), std::string::npos)
      << "regenerate the tables of docs/configuration.md: vantage config --reference";
}

}  // namespace
}  // namespace vantage
