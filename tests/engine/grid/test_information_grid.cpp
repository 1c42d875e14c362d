#include <gtest/gtest.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/grid/information_grid.hpp"
#include "engine/grid/planner.hpp"
#include "kernels/planning/view_terms.hpp"
#include "synthetic.hpp"
#include "tests/support/grid_compare.hpp"

namespace vantage {
namespace {

using test::same_bits;

void expect_identical(const InformationGrid& x, const InformationGrid& y) { test::expect_identical_grids(x, y); }

struct TwoScans {
  test::SyntheticScan first, second;
  TwoScans() {
    first.ground(-5, 5, -5, 5, 0.0, 0.6f);
    first.zone_patch(1, 2, 1, 2, 0.5, {1, 0, 0});
    second.ground(0, 9, -2, 3, 0.1, 0.9f);
    second.wall(6.1, -2, 3, 2.0);
    second.zone_patch(3, 4, 0, 1, 0.5, {0, 1, 0});
  }
};

TEST(InformationGrid, ProjectionTouchesOnlyTheScansCells) {
  TwoScans s;
  InformationGrid grid(grid_covering(-10, -10, 10, 10));
  grid.project(s.first.make(1, test::pose(0, 0, 1)));
  const std::vector<std::uint32_t> before(grid.view().count.begin(), grid.view().count.end());
  const std::vector<float> hmax_before(grid.view().h_max.begin(), grid.view().h_max.end());
  const auto touched = grid.project(s.second.make(2, test::pose(3, 0, 1.1, 0.3)));
  EXPECT_EQ(touched, grid.summary(2)->cell);
  ASSERT_FALSE(touched.empty());
  const planning::CellsView v = grid.view();
  std::size_t t = 0, changed_outside = 0;
  for (std::uint32_t c = 0; c < v.size(); ++c) {
    const bool in = t < touched.size() && touched[t] == c;
    if (in) ++t;
    if (!in && (v.count[c] != before[c] || v.h_max[c] != hmax_before[c])) ++changed_outside;
  }
  EXPECT_EQ(changed_outside, 0u);
  // Wall cells: obstacles pull C_nc down, the ground-only cells stay at 1.
  EXPECT_LT(v.nav[v.geometry.cell_at(6.1, 0.1)], 0.6f);
  EXPECT_NEAR(v.nav[v.geometry.cell_at(-3.1, -3.1)], 1.0f, 1e-6f);
  EXPECT_EQ(v.count[v.geometry.cell_at(-9.9, -9.9)], 0u);
  EXPECT_EQ(v.nav[v.geometry.cell_at(-9.9, -9.9)], 0.0f);
  EXPECT_EQ(v.zones.size(), 8u);  // 2 x 2 zone cells per scan
}

TEST(InformationGrid, ReprojectionEqualsAFreshBuildAtTheNewPose) {
  TwoScans s;
  const Eigen::Isometry3d old_pose = test::pose(0, 0, 1), new_pose = test::pose(0.4, -0.3, 1.05, 0.05);
  const Scan a = s.first.make(1, old_pose), b = s.second.make(2, test::pose(3, 0, 1.1));
  InformationGrid moved(grid_covering(-10, -10, 10, 10));
  moved.project(a);
  moved.project(b);
  moved.reproject(a, new_pose);  // the pose graph moved scan 1
  Scan a_new = a;
  a_new.T_world_scan = new_pose;
  InformationGrid fresh(grid_covering(-10, -10, 10, 10));
  fresh.project(a_new);
  fresh.project(b);
  expect_identical(moved, fresh);
  // Different from the grid before the correction.
  InformationGrid stale(grid_covering(-10, -10, 10, 10));
  stale.project(a);
  stale.project(b);
  EXPECT_FALSE(same_bits(stale.view().sum_z, moved.view().sum_z));
}

TEST(InformationGrid, RemovingAScanRestoresTheOthers) {
  TwoScans s;
  const Scan a = s.first.make(1, test::pose(0, 0, 1)), b = s.second.make(2, test::pose(3, 0, 1.1));
  InformationGrid both(grid_covering(-10, -10, 10, 10));
  both.project(a);
  both.project(b);
  both.remove(1);  // not the newest
  InformationGrid only_b(grid_covering(-10, -10, 10, 10));
  only_b.project(b);
  expect_identical(both, only_b);
  both.project(a);  // re-added out of id order: folds back in id order
  InformationGrid again(grid_covering(-10, -10, 10, 10));
  again.project(a);
  again.project(b);
  expect_identical(both, again);
}

TEST(InformationGrid, BadUseIsAClearError) {
  TwoScans s;
  InformationGrid grid(grid_covering(-10, -10, 10, 10));
  const Scan a = s.first.make(7, test::pose(0, 0, 1));
  grid.project(a);
  try {
    grid.project(a);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("scan 7 is already projected"), std::string::npos);
  }
  EXPECT_THROW(grid.remove(8), std::invalid_argument);
  EXPECT_THROW(grid_covering(0, 0, -1, 5), std::invalid_argument);
  Scan broken = s.first.make(9, test::pose(0, 0, 1));
  broken.points.quality.pop_back();  // no longer "analysed": F, B, AP ignored
  EXPECT_NO_THROW(grid.project(broken));
  Scan bad = s.first.make(10, test::pose(0, 0, 1));
  bad.interest_zones.nz.pop_back();
  EXPECT_THROW(grid.project(bad), std::invalid_argument);
  EXPECT_FALSE(grid.contains(10));
}

// The occluder scene follows the grid: a wall scan hides the strip behind it;
// taking the wall out again (e.g. a pose correction) shows it, without a rebuild.
TEST(OccluderScene, UpdatesIncrementally) {
  test::SyntheticScan ground, wall;
  ground.ground(0, 16, 0, 20, 0.0, 0.2f);
  ground.ground(18, 40, 0, 20, 0.0, 0.2f);  // strip x in [16, 18] stays unknown
  wall.wall(15.25, 0, 20, 3.0);
  InformationGrid grid(grid_covering(0, 0, 40, 20));
  grid.project(ground.make(1, test::pose(12, 10, 1)));
  grid.project(wall.make(2, test::pose(12, 10, 1)));
  const planning::CellsView v = grid.view();
  std::vector<float> unknown(v.size(), 0.0f);
  const std::vector<planning::SensorAt> west{{12.25, 10.25, 1.0}};
  std::vector<planning::ViewTerms> hidden(1), shown(1);
  planning::view_terms(v, grid.occluders(), unknown, west, planning::ViewParams{}, hidden);
  const std::size_t built = grid.occluder_scene().tiles_built();
  grid.remove(2);
  planning::view_terms(grid.view(), grid.occluders(), unknown, west, planning::ViewParams{}, shown);
  EXPECT_EQ(hidden[0].unexplored, 160u);
  EXPECT_GE(hidden[0].occluded, 160u);  // every ground point of the strip
  EXPECT_EQ(shown[0].occluded, 0u);
  // Only the tiles along the wall were rebuilt (the grid has 3 x 2 tiles of 32 cells).
  EXPECT_LE(grid.occluder_scene().tiles_built() - built, 4u);
  EXPECT_GT(grid.occluder_scene().triangles(), 0u);
}

TEST(Coverage, CellsWithPointsOverAreaCells) {
  test::SyntheticScan s;
  s.ground(0, 3, 0, 5, 0.0, 0.4f);  // 6 x 10 cells
  s.ground(3, 5, 0, 5, 0.0, 0.8f);  // 4 x 10 cells
  InformationGrid grid(grid_covering(0, 0, 10, 10));
  grid.project(s.make(1, test::pose(0, 0, 1)));
  const ExplorationArea area = ExplorationArea::rectangle(0, 0, 5, 10);  // 10 x 20 cells
  EXPECT_DOUBLE_EQ(coverage(grid.view(), area), 100.0 / 200.0);
  EXPECT_NEAR(quality_score(grid.view(), area), (60 * 0.4 + 40 * 0.8) / 100.0, 1e-6);
  const ExplorationArea triangle{{{0, 0}, {5, 0}, {0, 5}}};
  EXPECT_TRUE(triangle.contains(1, 1));
  EXPECT_FALSE(triangle.contains(4, 4));
}

}  // namespace
}  // namespace vantage
