// --area / --start / --pose text: the accepted forms and the errors.
#include <gtest/gtest.h>

#include <numbers>

#include "analytic_worlds.hpp"
#include "drivers/sim/world_args.hpp"

namespace vantage::sim {
namespace {

std::string error_of(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(WorldArgs, AreaAsRectangleOrPolygon) {
  const ExplorationArea r = parse_area("-10,-5,10,5");
  EXPECT_DOUBLE_EQ(r.area_m2(), 200.0);
  EXPECT_TRUE(r.contains({9, 4}));
  EXPECT_FALSE(r.contains({11, 0}));
  const ExplorationArea tri = parse_area("0,0; 10,0; 0,10");
  EXPECT_DOUBLE_EQ(tri.area_m2(), 50.0);
  EXPECT_TRUE(tri.contains({2, 2}));
  EXPECT_FALSE(tri.contains({6, 6}));
  EXPECT_EQ(format_area(tri), "0,0;10,0;0,10");
  EXPECT_NE(error_of([] { parse_area("1,2,3"); }).find("--area '1,2,3'"), std::string::npos);
  EXPECT_NE(error_of([] { parse_area("5,0,1,1"); }).find("XMAX must exceed XMIN"), std::string::npos);
  EXPECT_NE(error_of([] { parse_area("0,0;1,1"); }).find("at least 3"), std::string::npos);
  EXPECT_NE(error_of([] { parse_area("0,0;1,1;2,2"); }).find("empty"), std::string::npos);
  EXPECT_NE(error_of([] { parse_area("0,0,nan,1"); }).find("'nan' is not a finite number"), std::string::npos);
}

TEST(WorldArgs, PoseAndStartOverride) {
  const PlanarPose p = parse_planar_pose("1.5,-2,90", "--pose", true);
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, -2.0);
  EXPECT_DOUBLE_EQ(p.yaw_rad, std::numbers::pi / 2);
  EXPECT_DOUBLE_EQ(parse_planar_pose("3,4", "--start", false).yaw_rad, 0.0);
  EXPECT_NE(error_of([] { parse_planar_pose("3,4", "--pose", true); }).find("expected X,Y,YAW"), std::string::npos);
  EXPECT_NE(error_of([] { parse_planar_pose("3,,4", "--pose", true); }).find("'' is not"), std::string::npos);

  World w = test::box_world();
  apply_overrides(w, "0,0,20,20", "-3,2,180");
  EXPECT_DOUBLE_EQ(w.area().area_m2(), 400.0);
  EXPECT_NEAR(w.T_world_start().translation().x(), -3.0, 1e-12);
  EXPECT_NEAR(w.T_world_start().translation().z(), 0.0, 1e-6);
  EXPECT_NEAR(w.T_world_start().linear()(0, 0), -1.0, 1e-12);
  EXPECT_NE(error_of([&] { apply_overrides(w, "", "500,0"); }).find("no ground"), std::string::npos);
}

}  // namespace
}  // namespace vantage::sim
