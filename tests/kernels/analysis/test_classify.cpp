// Normals, ground (2)-(4), obstacles (5)-(7) and quality (8)-(10), (24) on
// analytic scenes whose answers follow from the equations by hand.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "helpers.hpp"
#include "scene.hpp"

namespace vantage::analysis {
namespace {

using test::deg;
using test::Plane;

const double step = deg(0.5);

// Profiles -15..15 degrees of turret, the full 270 degree fan.
Scan front_scan(const std::vector<Plane>& planes) { return test::cast_scan(planes, 61, 541, deg(-15), step); }

TEST(Normals, FlatGroundFacesUp) {
  Scan scan = front_scan({test::ground_plane()});
  analyse_scan(scan);
  const auto& p = scan.points;
  const auto kept = test::kept_triangle_counts(scan);
  int interior = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kept[i] != 6) continue;
    ++interior;
    EXPECT_NEAR(p.nx[i], 0.0f, 1e-4);
    EXPECT_NEAR(p.ny[i], 0.0f, 1e-4);
    EXPECT_NEAR(p.nz[i], 1.0f, 1e-4);  // towards the sensor 1 m above
  }
  EXPECT_GT(interior, 1000);
}

TEST(Ground, FlatGroundAtTheRobotIsGroundNotObstacle) {
  Scan scan = front_scan({test::ground_plane()});
  analyse_scan(scan);
  const auto& p = scan.points;
  const auto kept = test::kept_triangle_counts(scan);
  const AnalysisParams cfg;
  const float full = static_cast<float>(cfg.ground.w_local + cfg.ground.w_global);  // F_pl = F_pg = 1
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kept[i] != 6) continue;
    ++checked;
    EXPECT_NEAR(p.ground[i], full, 1e-3) << "point " << i;
    EXPECT_LT(p.obstacle[i], 0.01f) << "point " << i;
  }
  EXPECT_GT(checked, 1000);
}

TEST(Ground, WallFacingTheSensorIsObstacleNotGround) {
  Scan scan = front_scan({test::ground_plane(), Plane{{1, 0, 0}, 5.0}});
  analyse_scan(scan);
  const auto& p = scan.points;
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || std::fabs(p.x[i] - 5.0f) > 1e-3f) continue;
    const float h = p.z[i] + 1.0f;
    if (h < 0.2f || h > 1.0f || std::fabs(p.y[i]) > 1.0f) continue;  // in the band, seen head on
    ++checked;
    EXPECT_GT(p.obstacle[i], 0.95f) << "point " << i;
    EXPECT_LT(p.ground[i], 0.01f) << "point " << i;
    EXPECT_NEAR(p.nx[i], -1.0f, 1e-3);
  }
  EXPECT_GT(checked, 100);
}

AnalysisParams with_reading(ObstacleReading reading) {
  AnalysisParams c;
  c.obstacle.reading = reading;
  return c;
}

// (5)'s local term alone: a face high above its ground is also a ledge
// (read_ledges), which would set B_l = 1 whatever the reading says.
AnalysisParams reading_only(ObstacleReading reading) {
  AnalysisParams c = with_reading(reading);
  c.obstacle.read_ledges = false;
  return c;
}

// (5) read as upright and as the literal upright_facing: a wall seen
// obliquely is an obstacle however it is seen under B_l = |N_xy|; the literal
// B_l = |N_xy| |P^.N| scores it about cos(incidence), below eps_o = 0.83 past
// ~34 degrees.
TEST(Obstacle, ObliqueWallUnderBothReadingsOf5) {
  const double a = deg(65.0);  // wall normal 65 degrees off the x axis
  const Plane wall{{std::cos(a), std::sin(a), 0.0}, 4.0};
  Scan scan = front_scan({test::ground_plane(), wall});
  analyse_scan(scan, reading_only(ObstacleReading::upright));
  const std::vector<float> issue_reading(scan.points.obstacle.begin(), scan.points.obstacle.end());
  analyse_scan(scan, reading_only(ObstacleReading::upright_facing));
  const auto& p = scan.points;
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i])) continue;
    const double on = wall.n[0] * p.x[i] + wall.n[1] * p.y[i] - wall.offset;
    const float h = p.z[i] + 1.0f;
    if (std::fabs(on) > 1e-3 || h < 0.2f || h > 1.0f) continue;
    const double len = std::sqrt(double(p.x[i]) * p.x[i] + double(p.y[i]) * p.y[i] + double(p.z[i]) * p.z[i]);
    const double incidence = std::fabs(wall.n[0] * p.x[i] + wall.n[1] * p.y[i]) / len;
    if (incidence > 0.7) continue;  // oblique only (> 45 degrees)
    ++checked;
    EXPECT_GT(issue_reading[i], 0.95f) << "point " << i;
    EXPECT_LT(p.obstacle[i], 0.83f) << "point " << i;
    EXPECT_NEAR(p.obstacle[i], incidence, 0.05) << "point " << i;
  }
  EXPECT_GT(checked, 100);
}

TEST(Ground, SlopeSteeperThanTheClimbableAngleIsNotGround) {
  // A 30 degree ramp rising from x = 2 m; theta = 20 degrees.
  const double a = deg(30.0);
  Plane ramp{{-std::sin(a), 0.0, std::cos(a)}, -std::cos(a) - 2.0 * std::sin(a), {2.0, -1e9, -1e9}};
  Plane flat = test::ground_plane();
  flat.hi[0] = 2.0;
  Scan scan = front_scan({flat, ramp});
  analyse_scan(scan);
  const auto& p = scan.points;
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || p.x[i] < 2.0f) continue;
    const float h = p.z[i] + 1.0f;
    if (h < 0.5f) continue;
    ++checked;
    // (2) by hand: |N_z| = cos 30 deg (read as min(1, cos 30 / cos 60) = 1
    // where the mesh is finer than 3 cm), 1 - h / (d_p sin 20 deg) < 0.52 from h = 0.5 m up.
    const float d = std::hypot(p.x[i], p.y[i]);
    const float normal = p.area[i] < 0.03f * 0.03f ? 1.0f : std::cos(0.5236f);
    const float hand_local = normal * (1.0f - h / (d * std::sin(0.3491f)));
    ASSERT_LT(hand_local, 0.52f);
    EXPECT_LT(p.ground[i], 0.65f) << "point " << i;  // below epsilon_f
    EXPECT_LE(p.ground[i], 0.99f * std::max(hand_local, 0.0f) + 0.05f) << "point " << i;
  }
  EXPECT_GT(checked, 100);
}

// A plane rising along +x at `slope` from the flat ground 1 m below the sensor,
// starting at x = x0 (the ground stops there).
std::vector<Plane> ground_then_slope(double slope, double x0) {
  Plane ramp{{-std::sin(slope), 0.0, std::cos(slope)}, -std::cos(slope) - x0 * std::sin(slope), {x0, -1e9, -1e9}};
  Plane flat = test::ground_plane();
  flat.hi[0] = x0;
  return {flat, ramp};
}

// A 12 degree hillside rising from x = 3 m, the robot on the level: from
// 1.2 m above the robot's plane (x >= 8.65 m, h / d_p >= 0.139) (2) measured
// from that plane gives F_pl = cos 12 x (1 - h / (d_p sin 20)) <= 0.58, so
// F < eps_f on ground the robot drives up; measured from the reachable ground
// (h <= 0.25 tan 12 = 0.053 m) F_pl >= 0.978 x (1 - 0.053 / (8.65 sin 20)) = 0.96.
TEST(Ground, AHillsideTheRobotReachesIsGroundBeyondWhereThePlaneUnderItEnds) {
  const std::vector<Plane> planes = ground_then_slope(deg(12.0), 3.0);
  Scan reachable = front_scan(planes), plane_only = reachable;
  AnalysisParams off;
  off.ground.reachable.on = false;
  analyse_scan(reachable);
  analyse_scan(plane_only, off);
  const auto& p = reachable.points;
  const auto kept = test::kept_triangle_counts(reachable);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kept[i] != 6 || p.z[i] + 1.0f < 1.2f || std::fabs(p.y[i]) > 2.0f) continue;
    ++checked;
    const float d = std::hypot(p.x[i], p.y[i]);
    const float hand_plane = std::cos(0.2094f) * (1.0f - (p.z[i] + 1.0f) / (d * std::sin(0.3491f)));
    ASSERT_LT(hand_plane, 0.59f);
    EXPECT_LT(plane_only.points.ground[i], 0.65f) << "point " << i;
    // F = w_l F_pl + w_g F_pg = 0.99 x 0.96 for a point and neighbours all on
    // the slope; 0.95 leaves 0.01 for the chord normals' noise.
    EXPECT_GE(p.ground[i], 0.99f * 0.95f) << "point " << i;
  }
  EXPECT_GT(checked, 100);
}

// Interior points of the slope (all 6 triangles kept, neighbours on the slope
// too) between 0.2 and 1.0 m above the ground, where sqrt(P_Ar) is at least
// `min_spacing` (or below it when `finer`).
template <class F>
int for_slope_interior(const Scan& scan, double x0, double min_spacing, bool finer, F&& f) {
  const auto& p = scan.points;
  const auto kept = test::kept_triangle_counts(scan);
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kept[i] != 6 || p.x[i] < x0 + 0.1f) continue;
    const float h = p.z[i] + 1.0f;
    if (h < 0.2f || h > 1.0f || std::fabs(p.y[i]) > 1.0f) continue;
    // A 10 % margin keeps the point's neighbours on the same side of it.
    const float spacing = std::sqrt(p.area[i]);
    if (finer ? spacing >= 0.9 * min_spacing : spacing < 1.1 * min_spacing) continue;
    ++n;
    f(i);
  }
  return n;
}

// too_steep by hand: theta = 20 deg, steep = 30 deg, so a 40 degree face (a
// rock shoulder) has B_l = clamp((sin 40 - sin 20) / (sin 30 - sin 20)) = 1 and
// B = w_bl + w_bg = 1; upright gives it only |N_xy| = sin 40 = 0.643 < eps_o.
TEST(Obstacle, FortyDegreeFaceAtRobotHeightIsAnObstacleWhenTooSteep) {
  const double x0 = 5.0;  // spacing there ~0.5 deg * 5.5 m = 4.8 cm
  Scan scan = front_scan(ground_then_slope(deg(40.0), x0));
  analyse_scan(scan, reading_only(ObstacleReading::upright));
  const std::vector<float> upright(scan.points.obstacle.begin(), scan.points.obstacle.end());
  const AnalysisParams cfg = reading_only(ObstacleReading::too_steep);  // the default reading
  ASSERT_EQ(AnalysisParams{}.obstacle.reading, ObstacleReading::too_steep);
  analyse_scan(scan, cfg);
  const auto& p = scan.points;
  const int checked = for_slope_interior(scan, x0, cfg.obstacle.steep_min_spacing_m, false, [&](std::size_t i) {
    EXPECT_NEAR(std::hypot(p.nx[i], p.ny[i]), std::sin(deg(40.0)), 1e-3);
    EXPECT_NEAR(p.obstacle[i], 1.0f, 1e-4) << "point " << i;
    EXPECT_NEAR(upright[i], std::sin(deg(40.0)), 1e-3) << "point " << i;
  });
  EXPECT_GT(checked, 100);
}

// Every interior slope point (see for_slope_interior) has B = expected under
// the default reading (without ledges: the slope's top rises past a step).
void expect_slope_obstacle(double slope_deg, double x0, bool finer, double expected,
                           const AnalysisParams& cfg = reading_only(ObstacleReading::too_steep)) {
  Scan scan = front_scan(ground_then_slope(deg(slope_deg), x0));
  analyse_scan(scan, cfg);
  const auto& p = scan.points;
  const int checked = for_slope_interior(scan, x0, cfg.obstacle.steep_min_spacing_m, finer, [&](std::size_t i) {
    EXPECT_NEAR(p.obstacle[i], expected, 2e-3) << "point " << i;
  });
  EXPECT_GT(checked, 100);
}

// Between theta and steep the ramp is linear in |N_xy|: a 25 degree slope has
// B_l = (sin 25 - sin 20) / (sin 30 - sin 20) = 0.510, and so B (every
// neighbour scores the same).
TEST(Obstacle, TooSteepRampBetweenTheClimbableAngleAndSteep) {
  const double hand = (std::sin(deg(25.0)) - std::sin(deg(20.0))) / (std::sin(deg(30.0)) - std::sin(deg(20.0)));
  ASSERT_NEAR(hand, 0.510, 1e-3);
  expect_slope_obstacle(25.0, 6.0, false, hand);
}

// Where the mesh is finer than steep_min_spacing_m (close to the sensor) the
// mesh normal's slope is not trusted. Without chords (steep_chord_m = 0)
// B_l = |N_xy|: the same 40 degree face 1.5 m ahead scores sin 40 = 0.643, as
// under upright. With chords (default, 8 cm either side) the slope is read
// over them: on a plane the chord normal is the plane's, |N_xy| = sin 40, so
// by hand B_l = clamp((sin 40 - sin 20) / (sin 30 - sin 20)) = 1; where a
// chord point is missing (the fan's edge, the foot or the top of the face)
// B_l stays sin 40, so B lies between the two and is 1 on most points.
TEST(Obstacle, TooSteepReadsChordsWhereTheMeshIsFinerThanTheNoise) {
  AnalysisParams no_chords = reading_only(ObstacleReading::too_steep);
  no_chords.obstacle.steep_chord_m = 0.0;
  expect_slope_obstacle(40.0, 1.5, true, std::sin(deg(40.0)), no_chords);
  Scan scan = front_scan(ground_then_slope(deg(40.0), 1.5));
  const AnalysisParams cfg = reading_only(ObstacleReading::too_steep);
  analyse_scan(scan, cfg);
  int full = 0;
  const int checked = for_slope_interior(scan, 1.5, cfg.obstacle.steep_min_spacing_m, true, [&](std::size_t i) {
    const float b = scan.points.obstacle[i];
    EXPECT_GE(b, std::sin(deg(40.0)) - 2e-3) << "point " << i;
    full += b > 1.0f - 2e-3f;
  });
  EXPECT_GT(checked, 100);
  EXPECT_GT(full, checked * 3 / 4) << full << " of " << checked;
}

// Flat ground scores B = 0 under too_steep near and far: |N_xy| = 0 is below
// sin theta, and the near-field fallback |N_xy| is 0 as well.
TEST(Obstacle, FlatGroundIsNoObstacleUnderEveryReading) {
  Scan scan = front_scan({test::ground_plane()});
  for (const auto reading : {ObstacleReading::too_steep, ObstacleReading::upright, ObstacleReading::upright_facing}) {
    analyse_scan(scan, with_reading(reading));
    const auto& p = scan.points;
    const auto kept = test::kept_triangle_counts(scan);
    int far = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (kept[i] != 6) continue;
      far += std::sqrt(p.area[i]) >= 0.03f ? 1 : 0;
      EXPECT_LT(p.obstacle[i], 1e-3f) << "point " << i;
    }
    EXPECT_GT(far, 100);  // the ramp itself was exercised, not only the fallback
  }
}

TEST(Obstacle, BridgeDeckOverheadIsNoObstacle) {
  // A deck 3 m above the ground (2 m above the sensor) from x = 3 to 8 m, and
  // a wall below it at the robot's height band only where it faces the sensor.
  Plane deck{{0, 0, 1}, 2.0, {3.0, -1e9, -1e9}, {8.0, 1e9, 1e9}};
  Plane pier{{1, 0, 0}, 6.0, {-1e9, -1e9, -1e9}, {1e9, 1e9, 2.0}};
  Scan scan = front_scan({test::ground_plane(), deck, pier});
  for (const auto reading : {ObstacleReading::too_steep, ObstacleReading::upright, ObstacleReading::upright_facing}) {
    analyse_scan(scan, with_reading(reading));
    const auto& p = scan.points;
    int deck_points = 0, pier_points = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!is_valid(p.flags[i])) continue;
      if (std::fabs(p.z[i] - 2.0f) < 1e-3f) {
        ++deck_points;
        EXPECT_EQ(p.obstacle[i], 0.0f) << "deck point " << i;
        EXPECT_LT(p.ground[i], 0.01f);
      } else if (std::fabs(p.x[i] - 6.0f) < 1e-3f) {
        const float h = p.z[i] + 1.0f;
        if (h > 2.0f) {
          EXPECT_EQ(p.obstacle[i], 0.0f) << "pier point above the robot " << i;
        }
        if (h > 0.2f && h < 1.0f && std::fabs(p.y[i]) < 1.0f) {
          ++pier_points;
          EXPECT_GT(p.obstacle[i], 0.9f);
        }
      }
    }
    EXPECT_GT(deck_points, 100);
    EXPECT_GT(pier_points, 20);
  }
}

AnalysisParams without(bool creases, bool raised_cells) {
  AnalysisParams c;
  c.obstacle.read_creases = creases;
  c.obstacle.skip_raised_cells = raised_cells;
  return c;
}

// The foot of a wall 8 m ahead: its lowest returns share faces with the ground,
// so their mean normal leans up and too_steep scores them low. Their wall-side
// faces (8 m: 7 cm spacing, sqrt of a face's area about 5 cm, above
// crease_min_face_m) are vertical, so reading the steep side gives B_l = 1.
TEST(Obstacle, WallFootReadsTheSteepSideOfTheCrease) {
  Scan scan = front_scan({test::ground_plane(), Plane{{1, 0, 0}, 8.0}});
  analyse_scan(scan, without(false, true));
  const std::vector<float> mean_only(scan.points.obstacle.begin(), scan.points.obstacle.end());
  analyse_scan(scan);
  const auto& p = scan.points;
  const AnalysisParams cfg;
  int foot = 0, missed_before = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || std::fabs(p.x[i] - 8.0f) > 1e-3f || std::fabs(p.y[i]) > 2.0f) continue;
    const float h = p.z[i] + 1.0f;
    if (h > 0.1f) continue;  // the foot: the wall's lowest returns
    ++foot;
    EXPECT_GE(p.obstacle[i], 0.83f) << "foot point " << i << " at h " << h;
    if (mean_only[i] < 0.83f) {
      // The lowest return: mean normal within theta of up (B_l was 0), two of
      // its six neighbours on the ground; now B_l = 1 and 4 of 6 neighbours
      // score 1, so B = 0.55 + 0.45 * 4 / 6.
      ++missed_before;
      EXPECT_NEAR(mean_only[i], 0.45f / 3.0f, 1e-3f) << "foot point " << i;
      EXPECT_NEAR(p.obstacle[i], 0.55f + 0.45f * 4.0f / 6.0f, 1e-3f) << "foot point " << i;
    }
  }
  EXPECT_GT(foot, 40);
  EXPECT_GT(missed_before, 20);
}

// A trunk 12.1 m ahead (just past a cell edge) under a crown 2.5 m above the
// ground: the ground there is sampled about every metre, so the trunk's 0.5 m
// cell can hold only the crown's flat underside. A lowest flat point 2.5 m above the lowest of its 3 x 3 cells
// is higher than climbable ground rises (0.51 m), so the trunk is measured from
// the ground around it and lies in the robot's band.
TEST(Obstacle, TrunkUnderACrownIsMeasuredFromTheGroundAroundIt) {
  const Plane trunk{{1, 0, 0}, 12.1, {-1e9, -0.15, -1e9}, {1e9, 0.15, 1.5}};
  const Plane crown{{0, 0, 1}, 1.5, {11.0, -1.5, -1e9}, {14.0, 1.5, 1e9}};
  Scan scan = front_scan({test::ground_plane(), trunk, crown});
  analyse_scan(scan, without(true, false));
  const std::vector<float> own_cell(scan.points.obstacle.begin(), scan.points.obstacle.end());
  analyse_scan(scan);
  const auto& p = scan.points;
  int in_band = 0, out_before = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || std::fabs(p.x[i] - 12.1f) > 1e-3f) continue;
    const float h = p.z[i] + 1.0f;
    if (h < 0.1f || h > 1.1f) continue;
    ++in_band;
    out_before += own_cell[i] == 0.0f;
    // Every face and neighbour is vertical: B_l = B_g = 1.
    EXPECT_NEAR(p.obstacle[i], 1.0f, 1e-4) << "trunk point " << i << " at h " << h;
  }
  EXPECT_GT(in_band, 20);
  EXPECT_GT(out_before, 5);  // measured from the crown the trunk lies below the band: the rule matters here
}

// A rock's flat top beside the robot: a plate H above the ground from x = 1.2
// to 1.45 m on a front face. Its 0.5 m cell also holds flat ground in front of
// the face, at most a cell's diagonal away, so the ledge is at least
// H - tan(20 deg) sqrt(2) 0.5 = H - 0.257 m. At H = 0.7 that is 0.443 m, past
// the step (0.25 m) by more than the ramp (0.1 m): B_l = 1 on the top and on
// every neighbour, B = w_bl + w_bg = 1. The top is flat and 1.3 m away (mesh
// finer than steep_min_spacing_m): without ledges B_l = |N_xy| = 0. At
// H = 0.2 m (a kerb the base climbs) the ledge is at most 0.2 m: B stays 0.
Scan plate_scan(double height_m) {
  const double z = -1.0 + height_m;
  const Plane top{{0, 0, 1}, z, {1.2, -0.2, -1e9}, {1.45, 0.2, 1e9}};
  const Plane face{{1, 0, 0}, 1.2, {-1e9, -0.2, -1e9}, {1e9, 0.2, z}};
  return front_scan({test::ground_plane(), top, face});
}

// B of the plate's interior top points (all six neighbours on the top).
std::vector<float> plate_top_obstacle(Scan& scan, double height_m, const AnalysisParams& cfg) {
  analyse_scan(scan, cfg);
  const auto& p = scan.points;
  const auto kept = test::kept_triangle_counts(scan);
  std::vector<float> b;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kept[i] != 6 || std::fabs(p.z[i] - static_cast<float>(height_m - 1.0)) > 1e-3f) continue;
    if (p.x[i] < 1.25f || p.x[i] > 1.40f || std::fabs(p.y[i]) > 0.15f) continue;
    b.push_back(p.obstacle[i]);
  }
  return b;
}

TEST(Obstacle, ARockTopBesideTheRobotIsALedgeHoweverFlat) {
  ASSERT_NEAR(0.7 - std::tan(deg(20.0)) * std::sqrt(2.0) * 0.5, 0.443, 1e-3);
  AnalysisParams no_ledges;
  no_ledges.obstacle.read_ledges = false;
  Scan rock = plate_scan(0.7);
  const auto with = plate_top_obstacle(rock, 0.7, AnalysisParams{});
  const auto without = plate_top_obstacle(rock, 0.7, no_ledges);
  ASSERT_GT(with.size(), 50u);
  ASSERT_EQ(with.size(), without.size());
  for (std::size_t k = 0; k < with.size(); ++k) {
    EXPECT_NEAR(with[k], 1.0f, 1e-4f) << "top point " << k;
    EXPECT_LT(without[k], 0.01f) << "top point " << k;
  }
  Scan kerb = plate_scan(0.2);
  const auto low = plate_top_obstacle(kerb, 0.2, AnalysisParams{});
  ASSERT_GT(low.size(), 50u);
  for (std::size_t k = 0; k < low.size(); ++k) EXPECT_LT(low[k], 1e-3f) << "kerb point " << k;
}

// Flat ground with the LMS-111's 12 mm range noise (Box-Muller on a fixed
// seed), the full 270 degree fan over 60 degrees of turret: a noise-sized face
// tilts past theta, so the crease reading counts only faces of at least
// crease_min_face_m; then it marks no more noisy ground than the mean normal.
TEST(Obstacle, NoisyFlatGroundGainsNoObstaclesFromCreases) {
  Scan scan = test::cast_scan({test::ground_plane()}, 121, 541, deg(-30), step);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(1e-12, 1.0);
  auto& p = scan.points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i])) continue;
    const double noise = 0.012 * std::sqrt(-2.0 * std::log(u(rng))) * std::cos(2.0 * 3.14159265358979323846 * u(rng));
    const float scale = static_cast<float>((p.range[i] + noise) / p.range[i]);
    p.x[i] *= scale, p.y[i] *= scale, p.z[i] *= scale;
    p.range[i] = static_cast<float>(p.range[i] + noise);
  }
  auto marked = [&](const AnalysisParams& cfg) {
    analyse_scan(scan, cfg);
    int n = 0;
    for (std::size_t i = 0; i < p.size(); ++i) n += is_valid(p.flags[i]) && p.obstacle[i] >= 0.83f;
    return n;
  };
  const int mean_only = marked(without(false, true));
  const int creases = marked(AnalysisParams{});
  AnalysisParams small_faces;
  small_faces.obstacle.crease_min_face_m = 0.02;
  const int noise_sized = marked(small_faces);
  // Measured: 13, 13 and 465.
  EXPECT_LT(mean_only, 50);
  EXPECT_LE(creases, mean_only + 5);
  EXPECT_GT(noise_sized, 10 * (mean_only + 5));  // the face size is what holds it
}

TEST(Quality, AreaScoreFollowsEquations8And24) {
  // A wall 10 m ahead; A_max for an ideal distance of 5 m (24).
  Scan scan = front_scan({Plane{{1, 0, 0}, 10.0}});
  AnalysisParams cfg;
  cfg.quality.max_point_area_m2 = max_point_area(5.0, step, step);
  EXPECT_NEAR(cfg.quality.max_point_area_m2, 25.0 * std::sin(step) * std::sin(step), 1e-12);
  analyse_scan(scan, cfg);
  const auto& p = scan.points;
  // Straight ahead the point area is the area (24) gives at 10 m.
  const std::size_t i = test::at(scan, 30, 450);  // psi = 0, beta = 90 deg
  ASSERT_NEAR(p.x[i], 10.0f, 1e-4);
  const double expected_area = max_point_area(10.0, step, step);
  EXPECT_NEAR(p.area[i], expected_area, 0.01 * expected_area);
  const double aa = area_score(p.area[i], cfg.quality.max_point_area_m2);
  EXPECT_NEAR(aa, 0.25, 0.01);  // (5 / 10)^2
  const double ai = 1.0;        // head on
  const double wa = 0.93, wn = 0.07;
  const double ap = std::sqrt(wa * wa * aa * aa + wn * wn * ai * ai) / std::sqrt(wa * wa + wn * wn);
  EXPECT_NEAR(p.quality[i], ap, 1e-4);
  // Closer than the ideal distance, AA saturates at 1.
  EXPECT_EQ(area_score(0.5 * cfg.quality.max_point_area_m2, cfg.quality.max_point_area_m2), 1.0);
}

TEST(Quality, GrazingIncidenceLowersTheScore) {
  // Same point area, different incidence: (9) with |cos|.
  Scan scan = front_scan({test::ground_plane()});
  AnalysisParams cfg;
  cfg.quality.max_point_area_m2 = 1.0;  // AA = 1 everywhere: only (9) varies
  analyse_scan(scan, cfg);
  const auto& p = scan.points;
  const auto kept = test::kept_triangle_counts(scan);
  const double wa = 0.93, wn = 0.07, norm = std::sqrt(wa * wa + wn * wn);
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (kept[i] != 6) continue;
    const double r = std::sqrt(double(p.x[i]) * p.x[i] + double(p.y[i]) * p.y[i] + double(p.z[i]) * p.z[i]);
    const double ai = 1.0 / r;  // |P.N| / |P| with N = +z and P_z = -1
    EXPECT_NEAR(p.quality[i], std::sqrt(wa * wa + wn * wn * ai * ai) / norm, 1e-4);
    ++checked;
  }
  EXPECT_GT(checked, 1000);
}

// Where the mesh is finer than normal_min_spacing_m (3 cm) (2) reads |N_z|
// from chords k = ceil(3 cm / spacing) (at most 8) beams and profiles either
// side. Flat ground 1 m below the sensor with the returns at profile + beam
// = 1 (mod 4) pushed 12 mm along their rays (range noise): the mesh normals
// of the near field tilt, but at a point with profile + beam even and k even
// the point and its four chord points have profile + beam even, so they lie
// on the plane: by hand N_z = 1, h = 0 and F_pl = 1 * (1 - 0 / (d_p sin
// theta)) = 1 (F = F_pl with w_l = 1, w_g = 0).
TEST(Ground, FineMeshReadsTheSlopeOverChords) {
  Scan scan = front_scan({test::ground_plane()});
  auto& p = scan.points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!is_valid(p.flags[i]) || (i / p.cols + i % p.cols) % 4 != 1) continue;
    const float s = 1.0f + 0.012f / p.range[i];
    p.x[i] *= s, p.y[i] *= s, p.z[i] *= s, p.range[i] *= s;
  }
  AnalysisParams cfg;
  cfg.ground.w_local = 1.0;
  cfg.ground.w_global = 0.0;
  AnalysisParams mesh_normal = cfg;
  mesh_normal.ground.normal_min_spacing_m = 0.0;
  analyse_scan(scan, mesh_normal);
  const std::vector<float> before(p.ground.begin(), p.ground.end());
  analyse_scan(scan, cfg);
  const auto kept = test::kept_triangle_counts(scan);
  int checked = 0, tilted = 0;
  double mean_before = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const std::size_t r = i / p.cols, c = i % p.cols;
    if (kept[i] != 6 || (r + c) % 2 != 0 || r < 8 || r + 8 >= p.rows || c < 8 || c + 8 >= p.cols) continue;
    const float spacing = std::sqrt(p.area[i]);
    if (!(spacing < 0.03f)) continue;
    const auto k = static_cast<int>(std::fmin(std::ceil(0.03f / spacing), 8.0f));
    if (k % 2 != 0) continue;
    ++checked;
    EXPECT_NEAR(p.ground[i], 1.0f, 1e-4f) << "point " << i << " k " << k;
    tilted += before[i] < 0.98f;
    mean_before += before[i];
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(tilted, checked / 4) << mean_before / checked;  // the mesh normal alone read them as tilted
}

}  // namespace
}  // namespace vantage::analysis
