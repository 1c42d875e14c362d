// The TOML configuration: Table I defaults, every key documented, and bad
// input rejected with a message naming the key, the value and the line.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "engine/config/config.hpp"

namespace vantage {
namespace {

std::string error_of(const std::string& text) {
  try {
    parse_config(text, "bad.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreTableI) {
  const Config c;
  EXPECT_DOUBLE_EQ(c.sensor.res_p_deg, 0.5);
  EXPECT_DOUBLE_EQ(c.sensor.res_t_deg, 0.5);
  EXPECT_DOUBLE_EQ(c.analysis.ground.w_local, 0.66);
  EXPECT_DOUBLE_EQ(c.analysis.ground.w_global, 0.33);
  EXPECT_DOUBLE_EQ(c.analysis.obstacle.w_local, 0.55);
  EXPECT_DOUBLE_EQ(c.analysis.obstacle.w_global, 0.45);
  EXPECT_DOUBLE_EQ(c.analysis.quality.w_area, 0.93);
  EXPECT_DOUBLE_EQ(c.analysis.quality.w_incidence, 0.07);
  EXPECT_DOUBLE_EQ(c.analysis.quality.max_point_area_m2, 0.0025);
  EXPECT_FLOAT_EQ(c.grid.projection.epsilon_f, 0.65f);
  EXPECT_FLOAT_EQ(c.grid.projection.epsilon_o, 0.83f);
  EXPECT_DOUBLE_EQ(c.grid.cell_size_m, 0.5);
  EXPECT_DOUBLE_EQ(c.planner.min_navigability, 0.6);
  EXPECT_DOUBLE_EQ(c.stop.coverage, 0.9);
  EXPECT_DOUBLE_EQ(c.stop.min_utility, 0.001);
  EXPECT_EQ(c.planner.utility.form, planning::UtilityForm::geometric);
  EXPECT_NO_THROW(validate(c, "defaults"));
}

TEST(Config, EmptyTextGivesDefaults) { EXPECT_TRUE(parse_config("", "empty.toml") == Config{}); }

TEST(Config, ReadsValuesOfEveryType) {
  const Config c = parse_config(
      "[run]\nseed = 42\n"
      "[grid]\ncell_size_m = 1\n"
      "[planner]\nkind = \"greedy\"\nw_A = 0.43\nw_Q = 0.35\nw_O = 0.22\ncandidates = 50\n"
      "[slam]\nloop_closure = false\n",
      "ok.toml");
  EXPECT_EQ(c.seed, 42u);
  EXPECT_DOUBLE_EQ(c.grid.cell_size_m, 1.0);  // an integer is a valid number
  EXPECT_EQ(c.planner.kind, PlannerKind::greedy);
  EXPECT_DOUBLE_EQ(c.planner.utility.w_A, 0.43);
  EXPECT_EQ(c.planner.candidates.count, 50u);
  EXPECT_FALSE(c.slam.loop_closure);
  EXPECT_DOUBLE_EQ(c.planner.utility.w_C, Config{}.planner.utility.w_C);  // untouched keys keep defaults
}

TEST(Config, RoundTripsThroughToml) {
  Config c;
  c.seed = 7;
  c.planner.utility.w_A = 0.36;
  c.planner.utility.form = planning::UtilityForm::additive;
  c.analysis.quality.max_point_area_m2 = 1.0 / 3.0;
  c.analysis.obstacle.steep_angle_rad = 0.6;  // a degree key: radians that are no round number of degrees
  c.slam.enabled = false;
  c.stop.max_scans = 12;
  const Config back = parse_config(to_toml(c), "roundtrip.toml");
  EXPECT_TRUE(back == c);
  EXPECT_EQ(back.analysis.quality.max_point_area_m2,
            c.analysis.quality.max_point_area_m2);  // shortest round-trip form is exact
  EXPECT_EQ(back.analysis.obstacle.steep_angle_rad, c.analysis.obstacle.steep_angle_rad);
  c.planner.utility.w_A = 0.37;
  EXPECT_FALSE(back == c);
}

TEST(Config, NegativeWeightNamesKeyValueAndLine) {
  const std::string e = error_of("[planner]\nw_A = 0.5\nw_C = -0.2\n");
  EXPECT_NE(e.find("bad.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("planner.w_C"), std::string::npos) << e;
  EXPECT_NE(e.find("-0.2"), std::string::npos) << e;
}

TEST(Config, ZeroCellSizeIsRejected) {
  const std::string e = error_of("[grid]\ncell_size_m = 0.0\n");
  EXPECT_NE(e.find("grid.cell_size_m = 0.0"), std::string::npos) << e;
  EXPECT_NE(e.find("out of range (0.0"), std::string::npos) << e;
}

TEST(Config, UnknownKeysAndSectionsAreRejected) {
  std::string e = error_of("[planner]\nw_a = 0.5\n");  // keys are case-sensitive: w_A
  EXPECT_NE(e.find("unknown key planner.w_a"), std::string::npos) << e;
  EXPECT_NE(e.find("bad.toml:2"), std::string::npos) << e;
  e = error_of("[planer]\nw_A = 0.5\n");
  EXPECT_NE(e.find("unknown key planer"), std::string::npos) << e;
  e = error_of("seed = 3\n");  // top-level keys belong in [run]
  EXPECT_NE(e.find("unknown key seed"), std::string::npos) << e;
}

TEST(Config, WrongTypesAndChoicesAreRejected) {
  std::string e = error_of("[planner]\ncandidates = 2.5\n");
  EXPECT_NE(e.find("planner.candidates must be an integer"), std::string::npos) << e;
  e = error_of("[planner]\nw_Q = \"high\"\n");
  EXPECT_NE(e.find("planner.w_Q must be a number, got a string"), std::string::npos) << e;
  e = error_of("[planner]\nkind = \"random\"\n");
  EXPECT_NE(e.find("planner.kind = \"random\" is not one of nbv, greedy, frontier"), std::string::npos) << e;
  e = error_of("[slam]\nenabled = 1\n");
  EXPECT_NE(e.find("slam.enabled must be true or false"), std::string::npos) << e;
  e = error_of("grid = 3\n");
  EXPECT_NE(e.find("key grid must be a table"), std::string::npos) << e;
}

TEST(Config, NonFiniteAndCrossKeyRulesAreRejected) {
  std::string e = error_of("[analysis]\na_max_m2 = nan\n");
  EXPECT_NE(e.find("analysis.a_max_m2 = nan"), std::string::npos) << e;
  e = error_of("[sensor]\nmin_range_m = 5.0\nmax_range_m = 4.0\n");
  EXPECT_NE(e.find("sensor.min_range_m = 5.0 must be below sensor.max_range_m = 4.0"), std::string::npos) << e;
  e = error_of("[planner]\nw_A = 0\nw_Q = 0\nw_O = 0\n");
  EXPECT_NE(e.find("all 0"), std::string::npos) << e;
  e = error_of("[analysis]\nsteep_angle_deg = 15.0\n");
  EXPECT_NE(e.find("analysis.steep_angle_deg = 15.0 must not be below robot.max_slope_deg"), std::string::npos) << e;
  e = error_of("[analysis]\nobstacle_reading = \"sideways\"\n");
  EXPECT_NE(e.find("obstacle_reading"), std::string::npos) << e;
}

TEST(Config, SyntaxErrorNamesTheLine) {
  const std::string e = error_of("[grid]\ncell_size_m = 0.5\nepsilon_f = = 3\n");
  EXPECT_NE(e.find("bad.toml:3"), std::string::npos) << e;
}

TEST(Config, WeightsOverride) {
  Config c;
  set_weights(c, "0.36,0.5,0.14,0.09", "--weights");
  EXPECT_DOUBLE_EQ(c.planner.utility.w_A, 0.36);
  EXPECT_DOUBLE_EQ(c.planner.utility.w_Q, 0.5);
  EXPECT_DOUBLE_EQ(c.planner.utility.w_O, 0.14);
  EXPECT_DOUBLE_EQ(c.planner.utility.w_C, 0.09);
  const Config before = c;
  try {
    set_weights(c, "0.3,-0.1,0.2,0.1", "--weights");
    FAIL() << "a negative weight was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("--weights: key planner.w_Q = -0.1"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(c == before);  // a rejected override changes nothing
  EXPECT_THROW(set_weights(c, "0.3,0.1,0.2", "--weights"), ConfigError);
  EXPECT_THROW(set_weights(c, "0.3,0.1,x,0.2", "--weights"), ConfigError);
  EXPECT_THROW(set_weights(c, "0.3,0.1,0.2,0.1,0.5", "--weights"), ConfigError);
}

}  // namespace
}  // namespace vantage
