// What the engine does with bad input at its boundary (docs/embedding.md,
// "Bad input"): missing returns are data (NaN, inf, negative, 0 and
// out-of-limit ranges are no return; a scan of none, of one row or of
// duplicated points is ingested for what it holds); a broken fan, an absurd
// pose or a scan past the memory budget is refused with std::invalid_argument
// and leaves no trace; an area or grid past the budget is refused up front.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "engine/api/simulated_robot.hpp"
#include "engine/api/vantage.hpp"

namespace vantage {
namespace {

struct Rig {
  Settings settings;
  SimulatedRobot robot{"simple", settings};
  Engine engine{settings, robot.area()};
  RawScan sweep(std::uint64_t k) { return robot.laser().acquire_sweep(robot.turret(), k); }
  PosePrior prior() { return robot.base().pose_prior(); }
};

std::string error_of(Engine& engine, const RawScan& raw, const PosePrior& prior) {
  try {
    engine.ingest(raw, prior);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(EngineInputs, UnusableRangesAreNoReturns) {
  Rig rig;
  RawScan raw = rig.sweep(0);
  std::size_t returns = 0;
  for (std::size_t i = 0; i < raw.range_m.size(); ++i) {
    float& r = raw.range_m[i];
    switch (i % 6) {
      case 0: r = std::numeric_limits<float>::quiet_NaN(); break;
      case 1: r = std::numeric_limits<float>::infinity(); break;
      case 2: r = -r; break;
      case 3: r = 1e30f; break;
      default: returns += r > raw.fan.min_range_m && r <= raw.fan.max_range_m;
    }
  }
  const IngestSummary s = rig.engine.ingest(raw, rig.prior());
  EXPECT_LE(s.valid_points, returns);
  EXPECT_GT(s.valid_points, returns / 2);
  EXPECT_EQ(rig.engine.state().scans, 1u);
}

TEST(EngineInputs, AScanWithoutReturnsOneRowOrDuplicatedPointsIsIngested) {
  Rig rig;
  RawScan none = rig.sweep(0);
  std::fill(none.range_m.begin(), none.range_m.end(), 0.0f);
  EXPECT_EQ(rig.engine.ingest(none, rig.prior()).valid_points, 0u);

  RawScan one_row = rig.sweep(1);
  for (std::size_t i = one_row.fan.cols; i < one_row.range_m.size(); ++i) one_row.range_m[i] = 0.0f;
  const IngestSummary row = rig.engine.ingest(one_row, rig.prior());
  EXPECT_GT(row.valid_points, 0u);
  EXPECT_LE(row.valid_points, one_row.fan.cols);

  RawScan same = rig.sweep(2);  // every profile the first one, at the same turret angle
  for (std::uint32_t r = 1; r < same.fan.rows; ++r) {
    same.turret_rad[r] = same.turret_rad[0];
    std::copy_n(same.range_m.begin(), same.fan.cols, same.range_m.begin() + r * same.fan.cols);
  }
  rig.engine.ingest(same, rig.prior());
  EXPECT_EQ(rig.engine.state().scans, 3u);
  rig.engine.plan();  // and the engine plans on from there
}

TEST(EngineInputs, BrokenFansAndAbsurdPosesAreRefusedAndLeaveNoTrace) {
  Rig rig;
  const RawScan good = rig.sweep(0);
  const PosePrior prior = rig.prior();
  struct Case {
    const char* field;
    RawScan raw;
    PosePrior prior;
  };
  std::vector<Case> cases;
  auto raw_case = [&](const char* field, auto change) {
    Case c{field, good, prior};
    change(c.raw);
    cases.push_back(c);
  };
  auto prior_case = [&](const char* field, auto change) {
    Case c{field, good, prior};
    change(c.prior);
    cases.push_back(c);
  };
  raw_case("fan.beam_step_rad", [](RawScan& r) { r.fan.beam_step_rad = 0.0; });
  raw_case("fan.max_range_m", [](RawScan& r) { r.fan.max_range_m = std::nan(""); });
  raw_case("fan.rows", [](RawScan& r) {
    r.fan.rows = 0;
    r.turret_rad.clear();
    r.range_m.clear();
    r.label.clear();
  });
  raw_case("turret_rad[3]", [](RawScan& r) { r.turret_rad[3] = std::numeric_limits<double>::infinity(); });
  raw_case("range_m.size()", [](RawScan& r) { r.range_m.pop_back(); });
  prior_case("T_world_sensor.translation", [](PosePrior& p) { p.T_world_sensor.translation().x() = 1e20; });
  prior_case("T_world_sensor", [](PosePrior& p) { p.T_world_sensor.translation().z() = std::nan(""); });
  prior_case("T_world_sensor.rotation", [](PosePrior& p) { p.T_world_sensor.linear()(0, 0) = 2.0; });
  prior_case("sigma_xy_m", [](PosePrior& p) { p.sigma_xy_m = 0.0; });
  for (const Case& c : cases) {
    const std::string e = error_of(rig.engine, c.raw, c.prior);
    EXPECT_NE(e.find(c.field), std::string::npos) << c.field << ": " << e;
  }
  EXPECT_EQ(rig.engine.state().scans, 0u);
  rig.engine.ingest(good, prior);  // none of them left a trace
  EXPECT_EQ(rig.engine.state().scans, 1u);
}

TEST(EngineInputs, TheMemoryBudgetRefusesAGridAScanAndStopsTheExploration) {
  Settings small;
  small.set("run.memory_budget_mb", 128.0);  // room for one simulated scan, not for the grid
  small.set("grid.cell_size_m", 0.02);
  small.set("run.max_grid_cells", std::int64_t{64'000'000});  // the memory bound alone
  SimulatedRobot robot("simple", Settings{});
  try {
    Engine engine(small, robot.area());
    ADD_FAILURE() << "a grid past the budget was made";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.cell_size_m"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("run.memory_budget_mb"), std::string::npos) << e.what();
  }

  // Room for the grid and two scans of the simulated sweep, not three.
  Settings tight;
  const double sweep = 360.0 * 541.0;
  tight.set("run.memory_budget_mb", (48e6 + 160.0 * 112 * 112 + 2 * (16e6 + 64 * sweep) + 48 * 2 * sweep) / 1e6 + 1.0);
  Engine engine(tight, robot.area());
  engine.ingest(robot.laser().acquire_sweep(robot.turret(), 0), robot.base().pose_prior());
  EXPECT_EQ(engine.plan().stop, StopReason::none);
  engine.ingest(robot.laser().acquire_sweep(robot.turret(), 1), robot.base().pose_prior());
  EXPECT_EQ(engine.plan().stop, StopReason::memory_budget);
  const std::string e = error_of(engine, robot.laser().acquire_sweep(robot.turret(), 2), robot.base().pose_prior());
  EXPECT_NE(e.find("run.memory_budget_mb"), std::string::npos) << e;
  EXPECT_EQ(engine.state().scans, 2u);
}

// The work bounds: a grid of more cells than run.max_grid_cells (a plan's
// cost grows with them) is refused up front; a scan of more beams than
// run.max_beams_per_scan is refused by ingest and leaves no trace, and a
// simulated rig that would make one is refused with its keys.
TEST(EngineInputs, TheWorkBudgetRefusesAGridOfTooManyCellsAndAScanOfTooManyBeams) {
  SimulatedRobot robot("simple", Settings{});
  Settings fine;
  fine.set("grid.cell_size_m", 0.05);  // 1120 x 1120 cells on simple's 56 m
  try {
    Engine engine(fine, robot.area());
    ADD_FAILURE() << "a grid past run.max_grid_cells was made";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("1.2544 million cells, over run.max_grid_cells = 400000"), std::string::npos)
        << e.what();
  }
  fine.set("run.max_grid_cells", std::int64_t{2'000'000});
  EXPECT_NO_THROW(Engine(fine, robot.area()));

  Settings few;  // a coarse rig of 90 x 136 beams fits; the simulated robot's sweep of 360 x 541 does not
  few.set("sensor.res_p_deg", 2.0);
  few.set("sensor.res_t_deg", 2.0);
  few.set("run.max_beams_per_scan", std::int64_t{100'000});
  Engine engine(few, robot.area());
  const std::string refused =
      error_of(engine, robot.laser().acquire_sweep(robot.turret(), 0), robot.base().pose_prior());
  EXPECT_NE(refused.find("360 x 541 beams, over run.max_beams_per_scan = 100000"), std::string::npos) << refused;
  EXPECT_EQ(engine.state().scans, 0u);

  try {
    Settings rig("[sensor]\nres_p_deg = 0.1\nres_t_deg = 0.1\n[sim]\nturret_sweep_deg = 360.0\n", "fine.toml");
    ADD_FAILURE() << "a rig past run.max_beams_per_scan was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("fine.toml: sensor.res_p_deg = 0.1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("over run.max_beams_per_scan = 5000000"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vantage
