// The configuration's keys reach the stage structs the Session hands them to:
// a key read but never mapped would be a setting that does nothing.
#include <gtest/gtest.h>

#include "engine/session/settings_bridge.hpp"

namespace vantage {
namespace {

TEST(SettingsBridge, PlannerKeysReachThePlanner) {
  const Config c = parse_config(
      "[planner]\ngain_beam_spacing = false\nquality_incidence = false\ncandidate_widen_gain = 0.2\n"
      "quality_reading = \"score\"\nview_spacing_m = 8.0\n"
      "gain_skips_walled_in = false\nwalled_in_margin_m = 0.5\nwalled_in_reach_m = 12.0\n",
      "bridge.toml");
  const NbvPlannerConfig p = planner_config(c);
  EXPECT_FALSE(p.gain_beam_spacing);
  EXPECT_FALSE(p.quality_incidence);
  EXPECT_TRUE(planner_config(Config{}).quality_incidence);
  EXPECT_EQ(p.candidate_widen_gain, 0.2);
  EXPECT_TRUE(planner_config(Config{}).gain_beam_spacing);
  EXPECT_EQ(planner_config(Config{}).candidate_widen_gain, NbvPlannerConfig{}.candidate_widen_gain);
  EXPECT_EQ(p.quality_reading, planning::QualityReading::score);
  EXPECT_EQ(p.view_spacing_m, 8.0);
  EXPECT_EQ(planner_config(Config{}).quality_reading, NbvPlannerConfig{}.quality_reading);
  EXPECT_EQ(planner_config(Config{}).view_spacing_m, NbvPlannerConfig{}.view_spacing_m);
  EXPECT_FALSE(p.gain_skips_walled_in);
  EXPECT_TRUE(planner_config(Config{}).gain_skips_walled_in);
  EXPECT_EQ(p.walled_in_margin_m, 0.5);
  EXPECT_EQ(p.walled_in_reach_m, 12.0);
  EXPECT_EQ(planner_config(parse_config("[planner]\nquality_reading = \"new_cells\"\n", "b.toml")).quality_reading,
            planning::QualityReading::new_cells);
}

TEST(SettingsBridge, RelaxEveryScanReachesTheRegistrar) {
  EXPECT_TRUE(registration_params(parse_config("[slam]\nrelax_every_scan = true\n", "b.toml")).relax_every_scan);
  EXPECT_EQ(registration_params(Config{}).relax_every_scan, RegistrationParams{}.relax_every_scan);
}

TEST(SettingsBridge, RefusalKeysReachTheSession) {
  const Config c = parse_config(
      "[planner]\nrefused_radius_m = 4.0\nrefused_step_m = 0.0\n[robot]\nbackup_m = 0.5\n", "bridge.toml");
  const SessionParams s = session_params(c);
  EXPECT_EQ(s.refused_radius_m, 4.0);
  EXPECT_EQ(s.refused_step_m, 0.0);
  EXPECT_EQ(s.base_backup_m, 0.5);
  const SessionParams d = session_params(Config{});  // the defaults are the struct's
  EXPECT_EQ(d.refused_radius_m, SessionParams{}.refused_radius_m);
  EXPECT_EQ(d.refused_step_m, SessionParams{}.refused_step_m);
  EXPECT_EQ(d.base_backup_m, SessionParams{}.base_backup_m);
  EXPECT_EQ(d.ground_radius_m, SessionParams{}.ground_radius_m);
}

TEST(SettingsBridge, AnalysisKeysReachTheKernels) {
  const Config c = parse_config(
      "[robot]\nmax_step_m = 0.4\n"
      "[analysis]\nsteep_chord_m = 0.1\nobstacle_creases = false\ncrease_min_face_m = 0.06\n"
      "skip_raised_cells = false\nobstacle_ledges = false\nledge_cells = 3\nground_chord_spacing_m = 0.05\n"
      "ground_reachable = false\nreachable_span_m = 2.0\nreachable_gap_m = 3.0\nreachable_tolerance_m = 0.02\n"
      "reachable_slope_chord_m = 0.2\n",
      "bridge.toml");
  const AnalysisConfig a = analysis_config(c);
  EXPECT_EQ(a.obstacle.steep_chord_m, 0.1);
  EXPECT_FALSE(a.obstacle.read_creases);
  EXPECT_EQ(a.obstacle.crease_min_face_m, 0.06);
  EXPECT_FALSE(a.obstacle.skip_raised_cells);
  EXPECT_FALSE(a.obstacle.read_ledges);
  EXPECT_EQ(a.obstacle.ledge_step_m, 0.4);
  EXPECT_EQ(a.obstacle.ledge_cells, 3);
  EXPECT_EQ(a.ground.normal_min_spacing_m, 0.05);
  EXPECT_FALSE(a.ground.reachable.on);
  EXPECT_EQ(a.ground.reachable.span_m, 2.0);
  EXPECT_EQ(a.ground.reachable.gap_m, 3.0);
  EXPECT_EQ(a.ground.reachable.tolerance_m, 0.02);
  EXPECT_EQ(a.ground.reachable.slope_chord_m, 0.2);
  // The defaults are the kernels' own.
  const AnalysisConfig d = analysis_config(Config{});
  const ObstacleParams o;
  EXPECT_EQ(d.obstacle.steep_chord_m, o.steep_chord_m);
  EXPECT_EQ(d.obstacle.read_creases, o.read_creases);
  EXPECT_EQ(d.obstacle.crease_min_face_m, o.crease_min_face_m);
  EXPECT_EQ(d.obstacle.skip_raised_cells, o.skip_raised_cells);
  EXPECT_EQ(d.obstacle.read_ledges, o.read_ledges);
  EXPECT_EQ(d.obstacle.ledge_step_m, o.ledge_step_m);
  EXPECT_EQ(d.obstacle.ledge_cells, o.ledge_cells);
  EXPECT_EQ(d.ground.normal_min_spacing_m, GroundParams{}.normal_min_spacing_m);
  const ReachableGroundParams r;
  EXPECT_EQ(d.ground.reachable.on, r.on);
  EXPECT_EQ(d.ground.reachable.span_m, r.span_m);
  EXPECT_EQ(d.ground.reachable.gap_m, r.gap_m);
  EXPECT_EQ(d.ground.reachable.tolerance_m, r.tolerance_m);
  EXPECT_EQ(d.ground.reachable.slope_chord_m, r.slope_chord_m);
}

}  // namespace
}  // namespace vantage
