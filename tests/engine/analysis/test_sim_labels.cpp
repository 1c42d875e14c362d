// Acceptance against the simulator's surface labels: ground by F >= eps_f and
// obstacles by B >= eps_o on the simple and cluttered worlds, three stops
// each and three world seeds, Table I defaults. The thresholds are the
// analysis' targets: precision >= 0.95 and recall >= 0.90 for both. Obstacles
// are also scored with each refinement of (5) switched off, so every default
// shows what it adds (docs/analysis.md).
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cstdio>
#include <cstring>
#include <utility>
#include <vector>

#include "sim_truth.hpp"
#include "tests/support/bits.hpp"
#include "tests/support/measured.hpp"

namespace vantage {
namespace {

struct Stop {
  double x, y, yaw;
};

// Obstacle readings scored side by side (ObstacleParams).
enum Variant {
  kDefault,
  kUpright,
  kLiteral,
  kNoMargin,
  kZeroNeighbours,
  kNoCreases,
  kOwnCell,
  kNoLedges,
  kPlain,
  kVariants
};
constexpr const char* kVariantNames[kVariants] = {
    "default (too steep for theta, creases, raised cells skipped, band margin, in-band mean)",
    "upright (5) |N_xy|, ledges not read, otherwise default",
    "literal (5) |N_xy||P^.N|, ledges not read, otherwise default",
    "no band margin",
    "out-of-band neighbours as B_l = 0",
    "creases not read (mean normal only)",
    "local ground from the own cell even when raised",
    "ledges not read",
    "every refinement off (literal, no margin, zeros, own cell, no ledges)"};

AnalysisParams variant(Variant v) {
  AnalysisParams c;
  analysis::ObstacleParams& o = c.obstacle;
  if (v == kUpright) o.reading = analysis::ObstacleReading::upright;
  if (v == kLiteral || v == kPlain) o.reading = analysis::ObstacleReading::upright_facing;
  if (v == kNoMargin || v == kPlain) o.band_margin_m = 0.0;
  if (v == kZeroNeighbours || v == kPlain) o.in_band_neighbours_only = false;
  if (v == kNoCreases) o.read_creases = false;
  if (v == kOwnCell || v == kPlain) o.skip_raised_cells = false;
  // The readings of (5) are scored on their own: a ledge sets B_l = 1 whatever they say.
  if (v == kNoLedges || v == kUpright || v == kLiteral || v == kPlain) o.read_ledges = false;
  return c;
}

struct WorldScores {
  test::Confusion ground;             // defaults
  test::Confusion ground_plane_only;  // (2)'s h from the plane under the robot alone
  test::Confusion obstacle[kVariants];
};

// Scores every variant, or with only_asserted the default and kNoLedges alone.
WorldScores run_world(const char* name, std::uint64_t world_seed, std::initializer_list<Stop> stops,
                      bool only_asserted = false) {
  const sim::World world = sim::make_builtin_world(name, world_seed);
  WorldScores total;
  std::uint64_t seed = 100;
  for (const Stop& s : stops) {
    Scan scan = test::simulate(world, s.x, s.y, s.yaw, seed++);
    test::measuredf("%s (world seed %llu) at (%.1f, %.1f, %.1f)\n", name, static_cast<unsigned long long>(world_seed),
                    s.x, s.y, s.yaw);
    for (int v = 0; v < kVariants; ++v) {
      if (only_asserted && v != kDefault && v != kNoLedges) continue;
      const AnalysisParams cfg = variant(static_cast<Variant>(v));
      analyse_scan(scan, cfg);
      const test::LabelScores a = test::score(world, scan, cfg);
      if (v == kDefault) {
        total.ground += a.ground;
        test::measuredf("  ground   %s\n", a.ground.str().c_str());
      }
      test::measuredf("  obstacle %s: %s\n", kVariantNames[v], a.obstacle.str().c_str());
      total.obstacle[v] += a.obstacle;
    }
    AnalysisParams plane_only;
    plane_only.ground.reachable.on = false;
    analyse_scan(scan, plane_only);
    const test::Confusion g = test::score(world, scan, plane_only).ground;
    test::measuredf("  ground, h from the plane under the robot alone: %s\n", g.str().c_str());
    total.ground_plane_only += g;
  }
  test::measuredf("%s (world seed %llu) total\n  ground   %s\n", name, static_cast<unsigned long long>(world_seed),
                  total.ground.str().c_str());
  for (int v = 0; v < kVariants; ++v)
    if (!only_asserted || v == kDefault || v == kNoLedges)
      test::measuredf("  obstacle %s: %s\n", kVariantNames[v], total.obstacle[v].str().c_str());
  return total;
}

TEST(SimLabels, SimpleWorld) {
  const auto s = run_world("simple", 1, {{0, 0, 0}, {6, -4, 1.0}, {-5, 5, 2.0}});
  EXPECT_GE(s.ground.precision(), 0.95);
  EXPECT_GE(s.ground.recall(), 0.90);
  // Obstacles by B >= eps_o catch >= 0.90 of the building and trunk points
  // in the height band.
  EXPECT_GE(s.obstacle[kDefault].recall(), 0.90);
  EXPECT_GE(s.obstacle[kDefault].precision(), 0.95);
  EXPECT_GE(s.obstacle[kUpright].recall(), 0.90);
  // The literal (5): walls seen obliquely score cos(incidence) < eps_o.
  EXPECT_LT(s.obstacle[kLiteral].recall(), 0.5);
  EXPECT_GE(s.obstacle[kLiteral].precision(), 0.95);
  // Each default choice pays for itself.
  for (int v = kUpright; v < kVariants; ++v) EXPECT_GE(s.obstacle[kDefault].recall(), s.obstacle[v].recall()) << v;
}

TEST(SimLabels, SimpleWorldSecondSeed) {
  const auto s = run_world("simple", 2, {{0, 0, 0}, {4, 6, -1.0}, {-6, -3, 2.5}});
  EXPECT_GE(s.ground.precision(), 0.95);
  EXPECT_GE(s.ground.recall(), 0.90);
  EXPECT_GE(s.obstacle[kDefault].recall(), 0.90);
  EXPECT_GE(s.obstacle[kDefault].precision(), 0.95);
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kUpright].recall());
  EXPECT_LT(s.obstacle[kLiteral].recall(), s.obstacle[kDefault].recall());
}

TEST(SimLabels, SimpleWorldThirdSeed) {
  const auto s = run_world("simple", 3, {{0, 0, 0}, {-4, 4, 0.7}, {5, 3, -2.0}});
  EXPECT_GE(s.ground.precision(), 0.95);
  EXPECT_GE(s.ground.recall(), 0.90);
  EXPECT_GE(s.obstacle[kDefault].recall(), 0.90);
  EXPECT_GE(s.obstacle[kDefault].precision(), 0.95);
}

// Cluttered: rocks (many half-buried, their shoulders 25-55 degrees), trunks
// under crowns, a bridge. The margins say what each refinement of (5) must
// add at least: creases at a rock's foot, the raised-cell rule under a crown,
// ledges beside the robot, too_steep against |N_xy| alone.
TEST(SimLabels, ClutteredWorld) {
  const auto s = run_world("cluttered", 1, {{0, 0, 0}, {-8, 0, 3.14}, {6, 0.5, 0.0}});
  EXPECT_GE(s.ground.precision(), 0.95);
  EXPECT_GE(s.ground.recall(), 0.90);
  // At the foot of a rock or trunk the mean normal averages in the ground;
  // the steep side of the crease is read too (creases).
  EXPECT_GE(s.obstacle[kDefault].recall(), 0.90);
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kNoCreases].recall() + 0.05);
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kUpright].recall() + 0.15);
  EXPECT_GT(s.obstacle[kUpright].recall(), s.obstacle[kPlain].recall());
}

TEST(SimLabels, ClutteredWorldSecondSeed) {
  const auto s = run_world("cluttered", 2, {{0, 0, 0}, {-6, 4, 2.0}, {5, -5, -0.5}});
  EXPECT_GE(s.ground.precision(), 0.95);
  EXPECT_GE(s.ground.recall(), 0.90);
  EXPECT_GE(s.obstacle[kDefault].recall(), 0.90);
  // A trunk 14 m away whose cell holds only its crown's underside: with the
  // local ground taken from that cell, the trunk lies below the band.
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kOwnCell].recall() + 0.03);
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kNoCreases].recall() + 0.05);
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kUpright].recall() + 0.15);
}

TEST(SimLabels, ClutteredWorldThirdSeed) {
  // The second stop, (-6, -5), has a rock right beside the robot (0.6-1.1 m
  // away, its top 0.5-1 m above the ground): its rounded top is an obstacle
  // only as a ledge, a point higher than the base reaches from the flat
  // ground around it. Its near field, where the range noise tilts the mesh
  // normals 30-60 degrees, is ground only with |N_z| read over chords and h
  // measured from the reachable ground (reachable_ground.hpp).
  const auto s = run_world("cluttered", 3, {{0, 0, 0}, {-6, -5, 1.0}, {4, 5, -2.5}});
  EXPECT_GE(s.ground.precision(), 0.95);
  EXPECT_GE(s.ground.recall(), 0.90);
  EXPECT_GE(s.obstacle[kDefault].recall(), 0.90);
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kNoLedges].recall() + 0.15);
  EXPECT_GE(s.obstacle[kDefault].recall(), s.obstacle[kOwnCell].recall());
  EXPECT_GT(s.obstacle[kDefault].recall(), s.obstacle[kUpright].recall() + 0.15);
}

// Stops right beside rocks (0.5-0.75 m from the robot's centre, found on a 1 m
// lattice: tilt at most 20 degrees, on terrain) and 1 m from trunks, five per
// seed. They stand on hillsides (tilts 2-14 degrees): with (2)'s height
// measured from the plane under the robot alone, ground more than ~7 degrees
// off that plane falls below eps_f, which the reachable ground
// (reachable_ground.hpp) follows; the test asks it to add at least 0.10
// ground recall. Two stops hold the thresholds down: seed 1's false ground is
// terrain 20-30 degrees steep, where the estimated normals straddle theta
// (precision >= 0.94), and seed 2's (28, -25) has a low rock (0.45 m) 1 m
// away, below a ledge's reach (obstacle recall >= 0.80 for that seed).
TEST(SimLabels, StopsBesideRocksAndTrunks) {
  const std::initializer_list<std::pair<std::uint64_t, std::vector<Stop>>> seeds = {
      {1, {{-10, -21, 0}, {-3, -11, 0}, {8, -12, 0}, {-11.55, -16.76, 0}, {6.75, 11.09, 0}}},
      {2, {{-6, -29, 0}, {28, -25, 0}, {-2, -28, 0}, {-9.33, -20.91, 0}, {-1.13, 24.6, 0}}},
      {3, {{-29, -24, 0}, {21, -24, 0}, {22, -23, 0}, {1.65, 11.2, 0}, {-28.15, 9.73, 0}}}};
  for (const auto& [world_seed, stops] : seeds) {
    WorldScores total;
    for (const Stop& stop : stops) {
      const WorldScores s = run_world("cluttered", world_seed, {stop}, true);
      total.ground += s.ground;
      total.ground_plane_only += s.ground_plane_only;
      for (int v = 0; v < kVariants; ++v) total.obstacle[v] += s.obstacle[v];
    }
    test::measuredf("beside rocks and trunks, seed %llu\n  ground   %s\n  obstacle %s\n",
                    static_cast<unsigned long long>(world_seed), total.ground.str().c_str(),
                    total.obstacle[kDefault].str().c_str());
    EXPECT_GE(total.ground.recall(), 0.90) << world_seed;
    EXPECT_GE(total.ground.precision(), 0.94) << world_seed;
    EXPECT_GT(total.ground.recall(), total.ground_plane_only.recall() + 0.10) << world_seed;
    EXPECT_GE(total.ground.precision(), total.ground_plane_only.precision() - 0.01) << world_seed;
    EXPECT_GE(total.obstacle[kDefault].recall(), world_seed == 2 ? 0.80 : 0.90) << world_seed;
    EXPECT_GT(total.obstacle[kDefault].recall(), total.obstacle[kNoLedges].recall() + 0.08) << world_seed;
  }
}

// The simulated laser reports its turret step, and a 360 degree sweep closes
// the turn (the mesh joins its last profile to its first).
TEST(SimLabels, SimulatedLaserReportsTheTurretStep) {
  const sim::World world = sim::make_builtin_world("simple", 1);
  for (const bool full : {false, true}) {
    sim::TurretParams turret;
    turret.step_deg = 1.0;
    turret.sweep_deg = full ? 360.0 : 180.0;
    const RawScan raw =
        sim::simulate_sweep(world, Eigen::Isometry3d::Identity(), sim::LaserParams{}, sim::sweep_angles(turret), 1, 0);
    EXPECT_NEAR(raw.profile_step_rad, 3.14159265358979323846 / 180.0, 1e-12);
    const Scan scan = scan_from_raw(raw, 0, PosePrior{});
    EXPECT_EQ(scan.profile_step_rad, raw.profile_step_rad);
    EXPECT_EQ(scan.full_turn, full);
  }
}

using test::same_bits;

TEST(SimLabels, SimulatedFullTurnIsBitIdenticalAtOneAndTwoThreads) {
  const sim::World world = sim::make_builtin_world("cluttered", 3);
  sim::SimBase base(world, sim::BaseParams{}, 3);
  base.place(-4.0, 1.0, 0.5);
  sim::TurretParams turret;
  turret.sweep_deg = 360.0;
  PosePrior prior;
  prior.T_world_sensor = base.T_world_sensor();
  const Scan input = scan_from_raw(
      sim::simulate_sweep(world, base.T_world_sensor(), sim::LaserParams{}, sim::sweep_angles(turret), 3, 0), 0, prior);
  Scan one = input, two = input;
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 1);
    analyse_scan(one);
  }
  {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
    analyse_scan(two);
  }
  ASSERT_EQ(one.points.size(), 720u * 541u);
  EXPECT_GT(one.triangles.size(), 100000u);
  EXPECT_TRUE(same_bits(one.triangles.kept, two.triangles.kept));
  EXPECT_TRUE(same_bits(one.points.nx, two.points.nx) && same_bits(one.points.area, two.points.area));
  EXPECT_TRUE(same_bits(one.points.ground, two.points.ground));
  EXPECT_TRUE(same_bits(one.points.obstacle, two.points.obstacle));
  EXPECT_TRUE(same_bits(one.points.quality, two.points.quality));
  EXPECT_TRUE(same_bits(one.interest_zones.cx, two.interest_zones.cx) &&
              same_bits(one.interest_zones.nz, two.interest_zones.nz));
}

}  // namespace
}  // namespace vantage
