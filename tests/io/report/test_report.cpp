// report.json / report.md / trajectory.csv: read back, wall-clock numbers only
// under `timing`, atomic writes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/core/files.hpp"
#include "io/report/report.hpp"

namespace vantage::io {
namespace {

namespace fs = std::filesystem;

RunRecord sample_run(double time_scale) {
  RunRecord run;
  run.world = "simple";
  run.planner = "nbv";
  run.seed = 9;
  run.weights = {0.65, 0.25, 0.10, 0.09};
  run.config_toml = "[run]\nseed = 9\n";
  for (std::uint32_t k = 0; k < 3; ++k) {
    ScanRecord s;
    s.index = k;
    s.valid_points = 1000 + k;
    s.T_world_scan = Eigen::Translation3d(2.0 * k, 1.0, 0.5) * Eigen::AngleAxisd(0.5 * k, Eigen::Vector3d::UnitZ());
    s.T_world_prior = Eigen::Translation3d(2.0 * k + 0.1, 1.0, 0.5) * Eigen::Isometry3d::Identity();
    s.distance_m = 2.0 * k;
    s.coverage = 0.3 * (k + 1);
    s.quality = 0.6 + 0.01 * k;
    s.plan.found = k < 2;
    s.plan.path = {{2.0 * k, 1.0}, {2.0 * k + 1.0, 1.0}, {2.0 * k + 2.0, 1.0}};
    s.plan.path_length_m = 2.0;
    s.plan.utility = 0.5;
    s.time.scan_s = 0.01 * time_scale;
    s.time.plan_s = 0.02 * time_scale;
    s.time.mesh_s = 0.003 * time_scale;
    run.scans.push_back(s);
  }
  run.distance_m = 4.0;
  run.coverage = 0.9;
  run.quality = 0.62;
  run.stop_reason = StopReason::coverage;
  run.wall_s = 1.5 * time_scale;
  return run;
}

TEST(Report, OnlyTimingDiffersBetweenRunsWithOtherClocks) {
  nlohmann::json a = report_json(sample_run(1.0));
  nlohmann::json b = report_json(sample_run(3.0));
  EXPECT_NE(a.dump(), b.dump());
  ASSERT_TRUE(a.contains("timing"));
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a.dump(), b.dump());
  // No other key anywhere mentions seconds.
  EXPECT_EQ(a.dump().find("_s\""), std::string::npos) << a.dump();
}

TEST(Report, JsonHoldsTheSummaryAndPoses) {
  const nlohmann::json j = report_json(sample_run(1.0));
  EXPECT_EQ(j["summary"]["scans"], 3);
  EXPECT_DOUBLE_EQ(j["summary"]["coverage"].get<double>(), 0.9);
  EXPECT_DOUBLE_EQ(j["summary"]["quality_score"].get<double>(), 0.62);
  EXPECT_EQ(j["summary"]["stop_reason"], "coverage");
  EXPECT_DOUBLE_EQ(j["scans"][2]["pose"]["x"].get<double>(), 4.0);
  EXPECT_NEAR(j["scans"][2]["pose"]["yaw_deg"].get<double>(), 1.0 * 180.0 / M_PI, 1e-9);
  EXPECT_EQ(j["scans"][1]["plan"]["path"].size(), 3u);
  EXPECT_DOUBLE_EQ(j["timing"]["max"]["plan_s"].get<double>(), 0.02);
  EXPECT_EQ(j["timing"]["per_scan"].size(), 3u);
}

TEST(Report, WrittenFilesReadBack) {
  const fs::path dir = fs::temp_directory_path() / ("vantage_report_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const RunRecord run = sample_run(1.0);
  write_reports(dir, run);
  const nlohmann::json j = nlohmann::json::parse(read_text_file(dir / "report.json"));
  EXPECT_EQ(j, report_json(run));

  const std::string md = read_text_file(dir / "report.md");
  EXPECT_NE(md.find("| nbv | 4.0 m | 0.6200 | 90.0 % | 3 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| Target Evaluation | 20.0 ms |"), std::string::npos) << md;

  std::istringstream csv(read_text_file(dir / "trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "kind,scan,x,y,z,yaw_deg,distance_m");
  // Scan rows: distance driven so far; path rows: metres along their path.
  int scans = 0, paths = 0;
  double last_driven = -1.0, last_along = -1.0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string item;
    while (std::getline(ls, item, ',')) f.push_back(item);
    if (line.back() == ',') f.push_back("");
    ASSERT_EQ(f.size(), 7u) << line;
    const double d = std::stod(f[6]);
    if (f[0] == "scan") {
      EXPECT_GE(d, last_driven) << "the driven distance must grow: " << line;
      last_driven = d;
      last_along = -1.0;
      ++scans;
    } else {
      ASSERT_EQ(f[0], "path") << line;
      EXPECT_EQ(f[4], "") << "a path row has no z: " << line;
      if (last_along < 0.0) {
        EXPECT_EQ(d, 0.0) << "a path starts at 0: " << line;
      }
      EXPECT_GE(d, last_along) << "distance must grow along the path: " << line;
      last_along = d;
      ++paths;
    }
  }
  EXPECT_EQ(scans, 3);
  EXPECT_EQ(paths, 6);  // two plans of three points lead to scans 1 and 2
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << "temporary left: " << e.path();
  fs::remove_all(dir);
}

TEST(Files, AtomicWriteReplacesAndFailsCleanly) {
  const fs::path dir = fs::temp_directory_path() / ("vantage_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_file_atomic(dir / "a.txt", "first");
  write_file_atomic(dir / "a.txt", "second");
  EXPECT_EQ(read_text_file(dir / "a.txt"), "second");
  try {
    write_file_atomic(dir / "missing_folder" / "b.txt", "x");
    FAIL() << "writing into a missing folder succeeded";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("missing_folder"), std::string::npos) << e.what();
  }
  try {
    read_text_file(dir / "nope.toml");
    FAIL() << "reading a missing file succeeded";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.toml: no such file"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(Report, RecordsRegistrationAndLoopClosuresPerScan) {
  RunRecord run = sample_run(1.0);
  run.scans[2].registration.attempted = true;
  run.scans[2].registration.converged = true;
  run.scans[2].registration.fitness = 0.75;
  run.scans[2].registration.loop_closures = 2;
  run.scans[2].registration.correction_m = 0.31;
  const nlohmann::json j = report_json(run);
  const nlohmann::json& r = j.at("scans").at(2).at("registration");
  EXPECT_TRUE(r.at("converged").get<bool>());
  EXPECT_EQ(r.at("loop_closures").get<int>(), 2);
  EXPECT_DOUBLE_EQ(r.at("fitness").get<double>(), 0.75);
  EXPECT_DOUBLE_EQ(r.at("correction_m").get<double>(), 0.31);
  EXPECT_EQ(j.at("scans").at(0).at("registration").at("loop_closures").get<int>(), 0);
}

TEST(Report, RecordsWhatTheBaseDidWithEachPath) {
  RunRecord run = sample_run(1.0);
  run.scans[1].driven = run.scans[2].driven = true;
  run.scans[1].drive = {false, 2.25, "tilt beyond the climbable angle"};
  run.scans[2].drive = {true, 4.5, ""};
  const nlohmann::json j = report_json(run);
  const nlohmann::json& refused = j.at("scans").at(1).at("drive");
  EXPECT_TRUE(refused.at("attempted").get<bool>());
  EXPECT_FALSE(refused.at("reached").get<bool>());
  EXPECT_DOUBLE_EQ(refused.at("distance_m").get<double>(), 2.25);
  EXPECT_EQ(refused.at("stop_reason").get<std::string>(), "tilt beyond the climbable angle");
  EXPECT_TRUE(j.at("scans").at(2).at("drive").at("reached").get<bool>());
  EXPECT_FALSE(j.at("scans").at(0).at("drive").at("attempted").get<bool>());
}

}  // namespace
}  // namespace vantage::io
