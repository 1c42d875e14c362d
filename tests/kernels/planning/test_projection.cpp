#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "kernels/planning/projection.hpp"

namespace vantage::planning {
namespace {

// (12)-(15) as read in docs/decisions.md: means over phi and alpha.
TEST(Navigability, HandComputedMixedCell) {
  // 3 ground points with mean F 0.8, 1 obstacle point with B 0.9:
  // r_fo = 3/4 (12); C_nc = 0.5 + 0.75*0.8/2 - 0.25*0.9/2 = 0.6875 (15).
  EXPECT_NEAR(navigability(5, 3, 2.4f, 1, 0.9f), 0.6875f, 1e-6f);
}

TEST(Navigability, StaysInUnitIntervalAndGuardsUnknown) {
  EXPECT_EQ(navigability(0, 0, 0.0f, 0, 0.0f), 0.0f);                 // unknown: not traversable
  EXPECT_EQ(navigability(7, 0, 0.0f, 0, 0.0f), 0.5f);                 // points, none classified
  EXPECT_NEAR(navigability(100, 100, 100.0f, 0, 0.0f), 1.0f, 1e-6f);  // all ground, F = 1
  EXPECT_NEAR(navigability(100, 0, 0.0f, 100, 100.0f), 0.0f, 1e-6f);  // all obstacle, B = 1
  // Literal (15) would give 0.5 + 1000*1000/2 here; the reading stays at 1.
  EXPECT_LE(navigability(1000, 1000, 1000.0f, 0, 0.0f), 1.0f);
}

struct TinyScan {
  std::vector<float> x, y, z, range, nx, ny, nz, f, b, ap, zx, zy, zz, znx, zny, znz;
  std::vector<std::uint8_t> flags;
  void add(float px, float py, float pz, float pf, float pb, float pap, bool valid = true) {
    x.push_back(px), y.push_back(py), z.push_back(pz), range.push_back(1.0f);
    nx.push_back(0), ny.push_back(0), nz.push_back(1);
    f.push_back(pf), b.push_back(pb), ap.push_back(pap);
    flags.push_back(valid ? point_flag::valid : point_flag::no_return);
  }
  ScanInput input() const {
    ScanInput in;
    in.points = PointsView{1, static_cast<std::uint32_t>(x.size()), x, y, z, range, flags};
    in.normals = NormalsView{nx, ny, nz};
    in.ground = f, in.obstacle = b, in.quality = ap;
    in.zone_cx = zx, in.zone_cy = zy, in.zone_cz = zz;
    in.zone_nx = znx, in.zone_ny = zny, in.zone_nz = znz;
    return in;
  }
};

TEST(SummariseScan, SumsPerCellInTheWorldFrame) {
  const GridGeometry grid{-5.0, -5.0, 0.5, 20, 20};
  TinyScan s;
  // Sensor turned 90 deg left and 2 m east: sensor (x, y) -> world (2 - y, x).
  s.add(1.1f, 0.1f, -1.0f, 0.65f, 0.0f, 0.5f);       // world (1.9, 1.1, 0.0): F at eps_f counts
  s.add(1.2f, 0.2f, -0.6f, 0.64f, 0.9f, 0.3f);       // same cell, F below eps_f, B above eps_o
  s.add(9.0f, 9.0f, 0.0f, 1.0f, 0.0f, 1.0f, false);  // invalid: ignored
  s.add(30.0f, 0.0f, 0.0f, 1.0f, 0.0f, 1.0f);        // off the grid
  s.zx = {1.1f}, s.zy = {0.1f}, s.zz = {0.0f}, s.znx = {1.0f}, s.zny = {0.0f}, s.znz = {0.0f};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(2.0, 0.0, 1.0);
  ScanCells out;
  summarise_scan(s.input(), T, grid, ProjectionParams{}, out);
  ASSERT_EQ(out.cell.size(), 1u);
  EXPECT_EQ(out.cell[0], grid.cell_at(1.9, 1.1));
  const CellSums& c = out.sums[0];
  EXPECT_EQ(c.count, 2u);
  EXPECT_NEAR(c.h_min, 0.0f, 1e-6f);
  EXPECT_NEAR(c.h_max, 0.4f, 1e-6f);
  EXPECT_EQ(c.n_pf, 1u);
  EXPECT_NEAR(c.sum_f, 0.65f, 1e-6f);
  EXPECT_EQ(c.n_po, 1u);
  EXPECT_NEAR(c.sum_b, 0.9f, 1e-6f);
  EXPECT_NEAR(c.sum_ap, 0.8f, 1e-6f);
  EXPECT_NEAR(c.sum_z, 0.4f, 1e-6f);
  EXPECT_EQ(c.n_normal, 2u);
  EXPECT_NEAR(c.nn[5], 2.0f, 1e-6f);  // up normals stay up under a yaw
  EXPECT_EQ(out.points_outside, 1u);
  ASSERT_EQ(out.zones.size(), 1u);
  EXPECT_NEAR(out.zones[0].cx, 1.9f, 1e-5f);
  EXPECT_NEAR(out.zones[0].ny, 1.0f, 1e-6f);  // sensor +x is world +y
}

TEST(SummariseScan, BadInputNamesTheField) {
  const GridGeometry grid{0.0, 0.0, 0.5, 4, 4};
  TinyScan s;
  s.add(0.2f, 0.2f, 0.0f, 1.0f, 0.0f, 1.0f);
  s.add(0.7f, 0.2f, 0.0f, 1.0f, 0.0f, 1.0f);
  s.ap.pop_back();
  ScanCells out;
  try {
    summarise_scan(s.input(), Eigen::Isometry3d::Identity(), grid, {}, out);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'quality' has 1 values, expected 2"), std::string::npos) << e.what();
  }
  s.ap.push_back(1.0f);
  s.z[1] = std::nanf("");
  try {
    summarise_scan(s.input(), Eigen::Isometry3d::Identity(), grid, {}, out);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("point 1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vantage::planning
