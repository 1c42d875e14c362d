// The Session: bit-identical state at 1 and 2 threads, replay of the session
// log rebuilds the same state, clear errors, and the explore loop's stops.
#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <unistd.h>
#include <cstring>
#include <filesystem>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/explore/explore.hpp"
#include "engine/session/session.hpp"
#include "io/session_log/session_log.hpp"
#include "tests/support/bits.hpp"

namespace vantage {
namespace {

namespace fs = std::filesystem;

struct Recorded {
  std::vector<RawScan> raw;
  std::vector<PosePrior> prior;
};

// Scans of `simple` from the start and two other stops, as the drivers give them.
const Recorded& recorded() {
  static const Recorded rec = [] {
    Recorded r;
    const sim::World world = sim::make_simple_world(1);
    sim::SimBase base(world, sim::BaseParams{}, 11);
    sim::SimLaser laser(world, sim::LaserParams{}, 12);
    sim::SimTurret turret;
    const double stops[3][3] = {{0.0, 0.0, 0.0}, {-12.9, 1.4, 1.57}, {-6.4, -11.6, -1.85}};
    for (int k = 0; k < 3; ++k) {
      base.place(stops[k][0], stops[k][1], stops[k][2]);
      laser.set_pose(base.T_world_sensor());
      r.raw.push_back(laser.acquire_sweep(turret, k));
      r.prior.push_back(base.pose_prior());
    }
    return r;
  }();
  return rec;
}

ExplorationArea test_area() { return ExplorationArea::rectangle(-15, -15, 15, 15); }

Config test_config() {
  Config c;
  c.planner.candidates.count = 100;
  return c;
}

using test::same_bits;

void expect_same_state(const Session& a, const Session& b) {
  const SessionState sa = a.state(), sb = b.state();
  EXPECT_EQ(sa.scans, sb.scans);
  EXPECT_EQ(sa.coverage, sb.coverage);
  EXPECT_EQ(sa.quality, sb.quality);
  ASSERT_EQ(sa.poses.size(), sb.poses.size());
  for (std::size_t i = 0; i < sa.poses.size(); ++i) EXPECT_TRUE(sa.poses[i].matrix() == sb.poses[i].matrix());
  EXPECT_TRUE(same_bits(sa.grid.count, sb.grid.count));
  EXPECT_TRUE(same_bits(sa.grid.h_min, sb.grid.h_min));
  EXPECT_TRUE(same_bits(sa.grid.h_max, sb.grid.h_max));
  EXPECT_TRUE(same_bits(sa.grid.sum_f, sb.grid.sum_f));
  EXPECT_TRUE(same_bits(sa.grid.sum_b, sb.grid.sum_b));
  EXPECT_TRUE(same_bits(sa.grid.sum_ap, sb.grid.sum_ap));
  EXPECT_TRUE(same_bits(sa.grid.nav, sb.grid.nav));
  EXPECT_EQ(sa.grid.zones.size(), sb.grid.zones.size());
}

void expect_same_plan(const Plan& a, const Plan& b) {
  EXPECT_EQ(a.found, b.found);
  EXPECT_EQ(a.winner, b.winner);
  EXPECT_TRUE(a.T_world_target.matrix() == b.T_world_target.matrix());
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.path.size(), b.path.size());
}

TEST(Session, IngestFillsTheGridAndCoverageGrows) {
  Session s(test_config(), test_area());
  double last = 0.0;
  for (std::size_t k = 0; k < recorded().raw.size(); ++k) {
    const IngestReport r = s.ingest(recorded().raw[k], recorded().prior[k]);
    EXPECT_EQ(r.scan_id, k);
    EXPECT_GT(r.valid_points, 50000u);
    const SessionState st = s.state();
    EXPECT_GT(st.coverage, last) << "scan " << k << " added no covered cell";
    EXPECT_LE(st.coverage, 1.0);
    EXPECT_GT(st.quality, 0.0);
    EXPECT_LE(st.quality, 1.0);
    last = st.coverage;
  }
  EXPECT_EQ(s.scans().size(), 3u);
  EXPECT_TRUE(s.scans()[1].points.has_analysis());
  const Plan p = s.plan();
  ASSERT_TRUE(p.found);
  EXPECT_GE(p.winner, 0);
  EXPECT_FALSE(p.path.empty());
  EXPECT_EQ(s.state().plans, 1u);
}

TEST(Session, BitIdenticalAtOneAndTwoThreads) {
  auto run = [](int threads, Plan& plan) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    auto s = std::make_unique<Session>(test_config(), test_area());
    for (std::size_t k = 0; k < recorded().raw.size(); ++k) s->ingest(recorded().raw[k], recorded().prior[k]);
    plan = s->plan();
    return s;
  };
  Plan p1, p2;
  const auto one = run(1, p1);
  const auto two = run(2, p2);
  expect_same_state(*one, *two);
  expect_same_plan(p1, p2);
}

TEST(Session, ReplayOfTheLogRebuildsTheSameState) {
  const fs::path log = fs::temp_directory_path() / ("vantage_session_" + std::to_string(::getpid()) + ".vlog");
  fs::remove(log);
  Session live(test_config(), test_area());
  {
    auto writer = io::SessionLogWriter::create(log, to_toml(test_config()));
    for (std::size_t k = 0; k < recorded().raw.size(); ++k) {
      writer.append_scan(recorded().raw[k], recorded().prior[k]);  // logged before it is processed
      live.ingest(recorded().raw[k], recorded().prior[k]);
    }
  }
  std::unique_ptr<Session> replayed;
  const io::SessionLogSummary sum = io::replay_session_log(
      log,
      [&](const std::string& toml) {
        replayed = std::make_unique<Session>(parse_config(toml, log.string()), test_area());
      },
      [&](const RawScan& raw, const PosePrior& prior) { replayed->ingest(raw, prior); });
  fs::remove(log);
  EXPECT_EQ(sum.scans, 3u);
  ASSERT_TRUE(replayed);
  EXPECT_TRUE(replayed->config() == live.config());
  expect_same_state(live, *replayed);
  expect_same_plan(live.plan(), replayed->plan());
}

TEST(Session, RejectsBadInputClearly) {
  Config bad = test_config();
  bad.grid.cell_size_m = 0.0;
  try {
    Session s(bad, test_area());
    FAIL() << "a zero cell size was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("grid.cell_size_m = 0.0"), std::string::npos) << e.what();
  }
  Session s(test_config(), test_area());
  EXPECT_THROW(s.plan(), std::logic_error);
  RawScan broken = recorded().raw[0];
  broken.range_m.resize(10);
  EXPECT_THROW(s.ingest(broken, recorded().prior[0]), std::invalid_argument);
  EXPECT_EQ(s.scans().size(), 0u);  // a rejected scan leaves no trace
  EXPECT_THROW(Session(test_config(), ExplorationArea{{{0, 0}, {1, 1}}}), std::invalid_argument);
}

}  // namespace
}  // namespace vantage
