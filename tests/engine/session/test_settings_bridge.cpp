// The configuration's keys reach the stage structs the Session hands them to:
// a key read but never mapped would be a setting that does nothing.
#include <gtest/gtest.h>

#include "engine/session/settings_bridge.hpp"

namespace vantage {
namespace {

TEST(SettingsBridge, PlannerKeysReachThePlanner) {
  const Config c = parse_config(
      "[planner]\ngain_beam_spacing = false\ncandidate_widen_gain = 0.2\n", "bridge.toml");
  const NbvPlannerConfig p = planner_config(c);
  EXPECT_FALSE(p.gain_beam_spacing);
  EXPECT_EQ(p.candidate_widen_gain, 0.2);
  EXPECT_TRUE(planner_config(Config{}).gain_beam_spacing);
  EXPECT_EQ(planner_config(Config{}).candidate_widen_gain, NbvPlannerConfig{}.candidate_widen_gain);
}

TEST(SettingsBridge, RefusalKeysReachTheSession) {
  const Config c = parse_config("[planner]\nrefused_radius_m = 4.0\nrefused_step_m = 0.0\n", "bridge.toml");
  const SessionParams s = session_params(c);
  EXPECT_EQ(s.refused_radius_m, 4.0);
  EXPECT_EQ(s.refused_step_m, 0.0);
  const SessionParams d = session_params(Config{});  // the defaults are the struct's
  EXPECT_EQ(d.refused_radius_m, SessionParams{}.refused_radius_m);
  EXPECT_EQ(d.refused_step_m, SessionParams{}.refused_step_m);
  EXPECT_EQ(d.ground_radius_m, SessionParams{}.ground_radius_m);
}

}  // namespace
}  // namespace vantage
