// The public Engine as a controller uses it: the call sequence and its
// errors, the exports, and the host's threads: in a tbb::task_arena of one
// the engine works on one thread and gives the same record as in an arena of
// two.
#include <gtest/gtest.h>
#include <tbb/task_arena.h>
#include <tbb/task_scheduler_observer.h>

#include <time.h>

#include <cmath>
#include <mutex>
#include <set>
#include <thread>

#include "engine/api/outputs.hpp"
#include "engine/api/simulated_robot.hpp"
#include "engine/api/vantage.hpp"
#include "engine/explore/explore.hpp"
#include "io/report/report.hpp"

namespace vantage {
namespace {

Settings short_run(std::int64_t scans) {
  Settings s;
  s.set("run.seed", std::int64_t{3});
  s.set("stop.max_scans", scans);
  return s;
}

// Every thread that joins the arena while it is observed.
class ThreadsSeen : public tbb::task_scheduler_observer {
 public:
  explicit ThreadsSeen(tbb::task_arena& arena) : tbb::task_scheduler_observer(arena) { observe(true); }
  ~ThreadsSeen() override { observe(false); }
  void on_scheduler_entry(bool) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ids_.insert(std::this_thread::get_id());
  }
  std::size_t count() {
    std::lock_guard<std::mutex> lock(mutex_);
    return ids_.size();
  }

 private:
  std::mutex mutex_;
  std::set<std::thread::id> ids_;
};

double seconds(clockid_t clock) {
  timespec t{};
  clock_gettime(clock, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

struct ArenaRun {
  nlohmann::json report;  // outside `timing`
  std::size_t threads = 0;
  double cpu_per_wall = 0.0;
};

// A short exploration of `simple`, the whole of it (world, engine, loop)
// inside an arena of `threads`.
ArenaRun run_in_arena(int threads) {
  tbb::task_arena arena(threads);
  ThreadsSeen seen(arena);
  ArenaRun out;
  const double cpu0 = seconds(CLOCK_PROCESS_CPUTIME_ID), wall0 = seconds(CLOCK_MONOTONIC);
  arena.execute([&] {
    const Settings settings = short_run(3);
    SimulatedRobot robot("simple", settings);
    Engine engine(settings, robot.area());
    explore(engine, Robot{robot.laser(), robot.turret(), robot.base()});
    out.report = io::report_json(engine.record("simple"));
  });
  out.cpu_per_wall = (seconds(CLOCK_PROCESS_CPUTIME_ID) - cpu0) / (seconds(CLOCK_MONOTONIC) - wall0);
  out.threads = seen.count();
  out.report.erase("timing");
  return out;
}

TEST(EngineThreads, AnArenaOfOneUsesOneThreadAndGivesTheSameRecordAsTwo) {
  const ArenaRun one = run_in_arena(1);
  const ArenaRun two = run_in_arena(2);
  EXPECT_EQ(one.report.dump(), two.report.dump());
  EXPECT_EQ(one.threads, 1u);                      // only the calling thread entered
  EXPECT_LT(one.cpu_per_wall, 1.15);               // and no thread outside the arena worked
  if (std::thread::hardware_concurrency() >= 2) {  // the observer sees a second thread when one may join
    EXPECT_GE(two.threads, 2u);
  }
}

TEST(Engine, CallsOutOfOrderThrowAndLeaveTheEngineUsable) {
  const Settings settings = short_run(2);
  SimulatedRobot robot("simple", settings);
  Engine engine(settings, robot.area());
  EXPECT_THROW(engine.plan(), std::logic_error);
  EXPECT_THROW(engine.latest_scan(), std::logic_error);
  EXPECT_THROW(engine.report_drive(NextView{}, DriveOutcome{}), std::logic_error);
  RawScan bad = robot.laser().acquire_sweep(robot.turret(), 0);
  bad.range_m.pop_back();  // sizes that disagree: rejected, no trace
  EXPECT_THROW(engine.ingest(bad, robot.base().pose_prior()), std::invalid_argument);
  EXPECT_EQ(engine.state().scans, 0u);
  const IngestSummary first = engine.ingest(robot.laser().acquire_sweep(robot.turret(), 0), robot.base().pose_prior());
  EXPECT_EQ(first.scan_id, 0u);
  EXPECT_GT(first.valid_points, 10000u);  // a real sweep (the sky gives no returns)
  EXPECT_GT(first.coverage, 0.0);
  const NextView view = engine.plan();
  ASSERT_EQ(view.stop, StopReason::none);
  ASSERT_GE(view.path.size(), 2u);
  EXPECT_DOUBLE_EQ(view.path.back().x(), view.terms.target_x);
  EXPECT_DOUBLE_EQ(view.T_world_target.translation().x(), view.terms.target_x);
  const DriveOutcome moved = robot.base().follow(view.path);
  engine.report_drive(view, moved);
  EXPECT_EQ(engine.state().distance_m, moved.distance_m);
  engine.ingest(robot.laser().acquire_sweep(robot.turret(), 1), robot.base().pose_prior());
  EXPECT_EQ(engine.plan().stop, StopReason::scan_budget);                     // stop.max_scans = 2
  EXPECT_THROW(engine.report_drive(engine.plan(), moved), std::logic_error);  // a stop is no path
  const RunRecord run = engine.record("simple");
  EXPECT_EQ(run.scans.size(), 2u);
  EXPECT_EQ(run.stop_reason, StopReason::scan_budget);
  EXPECT_TRUE(run.scans[0].driven);
  EXPECT_FALSE(run.scans[1].driven);
  EXPECT_EQ(run.world, "simple");
}

TEST(Engine, ExportsCoverTheScansAndTheGrid) {
  const Settings settings = short_run(2);
  SimulatedRobot robot("simple", settings);
  Engine engine(settings, robot.area());
  explore(engine, Robot{robot.laser(), robot.turret(), robot.base()});
  const ModelMesh model = engine.model();
  ASSERT_GT(model.vertices(), 100000u);
  EXPECT_EQ(model.quality.size(), model.vertices());
  EXPECT_EQ(model.scan.size(), model.vertices());
  std::set<std::uint32_t> scans(model.scan.begin(), model.scan.end());
  EXPECT_EQ(scans, (std::set<std::uint32_t>{0, 1}));
  for (const auto& f : model.faces)
    for (const auto v : f) ASSERT_LT(v, model.vertices());
  const GridMap nav = engine.navigation_map(), quality = engine.quality_map();
  ASSERT_EQ(nav.value.size(), static_cast<std::size_t>(nav.cols) * nav.rows);
  EXPECT_EQ(quality.cols, nav.cols);
  std::size_t known = 0;
  for (std::size_t c = 0; c < nav.value.size(); ++c) {
    EXPECT_EQ(std::isnan(nav.value[c]), std::isnan(quality.value[c])) << c;  // both known where explored
    if (std::isnan(nav.value[c])) continue;
    ++known;
    EXPECT_GE(nav.value[c], 0.0f);
    EXPECT_LE(nav.value[c], 1.0f);
  }
  EXPECT_NEAR(static_cast<double>(known) * nav.cell_m * nav.cell_m, engine.state().coverage * robot.area().area_m2(),
              0.2 * robot.area().area_m2());
}

TEST(Settings, KeysAreCheckedAndTheTomlRoundTrips) {
  Settings s;
  s.set("planner.kind", std::string("greedy"));
  s.set("planner.w_A", 0.4);
  s.set("stop.max_scans", std::int64_t{7});
  EXPECT_THROW(s.set("planner.w_A", 2.0), ConfigError);  // out of range
  EXPECT_THROW(s.set("planner.kind", std::string("x")), ConfigError);
  EXPECT_THROW(s.set("planner.nope", 1.0), ConfigError);    // unknown key
  EXPECT_THROW(s.set("stop.max_scans", 2.5), ConfigError);  // an integer key
  EXPECT_THROW(s.set_weights("0,0,0,0.1"), ConfigError);    // (1) needs a weight
  const Settings back(s.toml(), "roundtrip");
  EXPECT_EQ(back.toml(), s.toml());
  EXPECT_NE(s.toml().find("kind = \"greedy\""), std::string::npos);
  try {
    Settings("[planner]\nw_A = -1\n", "robot.toml");
    FAIL() << "a negative weight was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("robot.toml:2: key planner.w_A = -1"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace vantage
