// `vantage explore` end to end on the simulated simple world (paper 4.2.1).
// Acceptance of the main job: with the Table II Exp. II weights the run
// covers >= 90 % of the area in <= 15 scans (the paper's Exp. II: 94.1 % in
// 10); the greedy baseline runs the same way; report.json is bit-identical at
// 1 and 2 threads apart from `timing`; every output reads back; bad
// configuration exits with 2.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/maps/pgm.hpp"
#include "io/maps/png.hpp"
#include "io/maps/ros_map.hpp"
#include "io/ply/ply.hpp"
#include "tests/support/run_vantage.hpp"

namespace {

namespace fs = std::filesystem;

const fs::path& kVantage = vantage::test::vantage_program();
const std::string kSeed = "3";

fs::path scratch(const std::string& name) {
  return fs::temp_directory_path() / ("vantage_it_" + std::to_string(::getpid())) / name;
}

using Result = vantage::test::CommandResult;

Result run(const std::string& args) { return vantage::test::run_vantage(args, scratch("stderr.txt")); }

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

nlohmann::json report(const fs::path& dir) { return nlohmann::json::parse(read(dir / "report.json")); }

// The three runs the acceptance needs. ctest runs every test in its own
// process, so they are made once per build of `vantage` and shared through a
// folder in the build tree, guarded by a lock (ctest may run tests at once);
// a stamp of the binary's size and time says whether they are still current.
fs::path runs() { return fs::path(VANTAGE_BINARY_DIR) / "tests" / "integration" / "explore_runs"; }

class Explore : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    ASSERT_TRUE(fs::exists(kVantage)) << kVantage;
    fs::create_directories(runs());
    const int lock = ::open((runs() / ".lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(lock, 0);
    ::flock(lock, LOCK_EX);
    const std::string stamp = std::to_string(fs::file_size(kVantage)) + " " +
                              std::to_string(fs::last_write_time(kVantage).time_since_epoch().count()) + "\n";
    if (read(runs() / "stamp") != stamp) {
      fs::remove(runs() / "stamp");
      const std::string common = " --world simple --seed " + kSeed + " --quiet";
      const std::string nbv = "explore" + common + " --weights 0.65,0.25,0.10,0.09";
      std::ofstream(runs() / "codes")
          << run(nbv + " --threads 2 --out " + (runs() / "nbv").string()).code << " "
          << run(nbv + " --threads 1 --no-model --out " + (runs() / "nbv_1thread").string()).code << " "
          << run("explore" + common + " --planner greedy --threads 2 --no-model --out " + (runs() / "greedy").string())
                 .code;
      std::ofstream(runs() / "stamp") << stamp;
    }
    std::istringstream codes(read(runs() / "codes"));
    codes >> nbv_.code >> nbv1_.code >> greedy_.code;
    ::flock(lock, LOCK_UN);
    ::close(lock);
  }
  static void TearDownTestSuite() { fs::remove_all(scratch("")); }
  static Result nbv_, nbv1_, greedy_;
};
Result Explore::nbv_, Explore::nbv1_, Explore::greedy_;

// >= 90 % of the area (the paper's coverage stop) in <= 15 scans (half again
// the paper's 10).
TEST_F(Explore, ExpIIWeightsCoverTheAreaWithFewScans) {
  ASSERT_EQ(nbv_.code, 0) << nbv_.err;
  const auto j = report((runs() / "nbv"));
  const auto& s = j["summary"];
  EXPECT_GE(s["coverage"].get<double>(), 0.90) << s.dump();
  EXPECT_LE(s["scans"].get<int>(), 15) << s.dump();
  EXPECT_EQ(s["stop_reason"], "coverage") << s.dump();
  EXPECT_GT(s["distance_m"].get<double>(), 0.0);
}

// The greedy baseline (argmax A, 4.2.1) through the same program: it reaches
// the coverage stop, and its report says which planner ran.
TEST_F(Explore, GreedyBaselineReachesTheCoverageStop) {
  ASSERT_EQ(greedy_.code, 0) << greedy_.err;
  const auto j = report((runs() / "greedy"));
  EXPECT_EQ(j["planner"], "greedy");
  EXPECT_GE(j["summary"]["coverage"].get<double>(), 0.90) << j["summary"].dump();
  EXPECT_EQ(j["summary"]["stop_reason"], "coverage") << j["summary"].dump();
}

TEST_F(Explore, ExpIIWeightsReachTheCoverageStop) {
  ASSERT_EQ(nbv_.code, 0) << nbv_.err;
  const auto j = report((runs() / "nbv"));
  const auto& s = j["summary"];
  EXPECT_GE(s["coverage"].get<double>(), 0.90) << s.dump();
  EXPECT_EQ(s["stop_reason"], "coverage") << s.dump();
  EXPECT_LE(s["scans"].get<int>(), 30) << s.dump();  // the default scan budget is 30
}

TEST_F(Explore, ReportIsBitIdenticalAtOneAndTwoThreadsApartFromTiming) {
  ASSERT_EQ(nbv_.code, 0) << nbv_.err;
  ASSERT_EQ(nbv1_.code, 0) << nbv1_.err;
  auto a = report((runs() / "nbv"));
  auto b = report((runs() / "nbv_1thread"));
  ASSERT_TRUE(a.contains("timing") && b.contains("timing"));
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(read((runs() / "nbv") / "trajectory.csv"), read((runs() / "nbv_1thread") / "trajectory.csv"));
}

TEST_F(Explore, ProgressLinePerScan) {
  const std::string common = " --world simple --seed " + kSeed + " --max-scans 2 --no-model --threads 2";
  const Result r = run("explore" + common + " --out " + scratch("progress").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("scan 0: coverage "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("scan 1: coverage "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("distance"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("plan "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("stopped by scan_budget"), std::string::npos) << r.out;
}

TEST_F(Explore, ModelPlyReadsBackWithQualityAndScanId) {
  ASSERT_EQ(nbv_.code, 0) << nbv_.err;
  const auto j = report((runs() / "nbv"));
  const vantage::io::PlyMesh m = vantage::io::read_ply((runs() / "nbv") / "model.ply");
  ASSERT_GT(m.vertex_count(), 100000u);
  EXPECT_GT(m.faces.size(), m.vertex_count() / 2);
  const auto& quality = m.column<float>("quality");
  const auto& scan = m.column<std::uint32_t>("scan");
  const auto scans = j["summary"]["scans"].get<std::uint32_t>();
  std::vector<int> seen(scans, 0);
  for (std::size_t i = 0; i < m.vertex_count(); ++i) {
    ASSERT_GE(quality[i], 0.0f);
    ASSERT_LE(quality[i], 1.0f);
    ASSERT_LT(scan[i], scans);
    seen[scan[i]] = 1;
  }
  for (std::uint32_t k = 0; k < scans; ++k) EXPECT_TRUE(seen[k]) << "scan " << k << " missing from the model";
  for (const auto& f : m.faces)
    for (auto v : f) ASSERT_LT(v, m.vertex_count());
}

TEST_F(Explore, TrajectoryCsvMatchesTheReport) {
  ASSERT_EQ(nbv_.code, 0) << nbv_.err;
  const auto j = report((runs() / "nbv"));
  std::istringstream csv(read((runs() / "nbv") / "trajectory.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "kind,scan,x,y,z,yaw_deg,distance_m");
  // Scan rows: the distance driven so far, never falling. Path rows (after
  // their scan): metres along that plan's path, from 0 to its length.
  std::size_t scans = 0;
  double driven = 0.0, along = 0.0, planned = 0.0;
  while (std::getline(csv, line)) {
    std::vector<std::string> f;
    std::stringstream ls(line);
    std::string item;
    while (std::getline(ls, item, ',')) f.push_back(item);
    ASSERT_GE(f.size(), 7u) << line;
    const double d = std::stod(f[6]);
    if (f[0] == "scan") {
      if (scans > 0) {
        const auto& plan = j["scans"][scans - 1]["plan"];
        EXPECT_NEAR(along, plan["path_length_m"].get<double>(), 1e-9) << line;
        planned += along;
        EXPECT_NEAR(d - driven, j["scans"][scans - 1]["drive"]["distance_m"].get<double>(), 1e-9) << line;
      }
      EXPECT_GE(d + 1e-9, driven) << line;
      driven = d;
      along = -1.0;  // the next path's first row is at 0
      const auto& pose = j["scans"][scans]["pose"];
      EXPECT_DOUBLE_EQ(std::stod(f[2]), pose["x"].get<double>());
      EXPECT_DOUBLE_EQ(std::stod(f[3]), pose["y"].get<double>());
      ++scans;
    } else {
      ASSERT_EQ(f[0], "path") << line;
      if (along < 0.0) {
        EXPECT_EQ(d, 0.0) << line;
      } else {
        EXPECT_GE(d + 1e-9, along) << line;
      }
      along = d;
    }
  }
  EXPECT_EQ(scans, j["scans"].size());
  // The robot drives along the planned paths: the distance it drove is close
  // to the paths' total length (a little shorter: it rounds their corners).
  EXPECT_LE(j["summary"]["distance_m"].get<double>(), 1.25 * planned + 1e-6);
  EXPECT_GE(j["summary"]["distance_m"].get<double>(), 0.5 * planned);
}

TEST_F(Explore, MapsReadBackAsRosMapAndPngs) {
  ASSERT_EQ(nbv_.code, 0) << nbv_.err;
  const fs::path dir = (runs() / "nbv");
  const vantage::io::RosMapInfo info = vantage::io::read_ros_map_yaml(dir / "navmap.yaml");
  EXPECT_EQ(info.image, "navmap.pgm");
  EXPECT_DOUBLE_EQ(info.resolution, 0.5);
  const vantage::io::GrayImage pgm = vantage::io::read_pgm(dir / "navmap.pgm");
  // simple's exploration area is 56 m x 56 m: 112 x 112 cells of 0.5 m.
  EXPECT_EQ(pgm.width, 112u);
  EXPECT_EQ(pgm.height, 112u);
  EXPECT_DOUBLE_EQ(info.origin[0], -28.0);
  EXPECT_DOUBLE_EQ(info.origin[1], -28.0);
  std::size_t free = 0, occupied = 0, unknown = 0;
  for (auto v : pgm.pixels) (v == 254 ? free : v == 0 ? occupied : unknown)++;
  EXPECT_GT(free, pgm.pixels.size() / 2) << "most of a covered hill is drivable";
  EXPECT_GT(occupied + unknown, 0u) << "the building is not drivable";
  for (const char* name : {"navmap.png", "quality.png"}) {
    const vantage::io::PngInfo png = vantage::io::read_png_info(dir / name);
    EXPECT_EQ(png.width, 4u * 112u) << name;
    EXPECT_EQ(png.height, 4u * 112u) << name;
    EXPECT_EQ(png.colour_type, 2) << name;
    EXPECT_EQ(png.bit_depth, 8) << name;
  }
}

// A crash half-way through a record of the session log (the 7th scan's):
// `--resume DIR` replays the log, the simulated robot carries on, and the
// run ends with the same report (apart from timing), trajectory and log as
// the uninterrupted one.
TEST_F(Explore, ResumeAfterACrashEndsWithTheSameReport) {
  ASSERT_EQ(nbv_.code, 0) << nbv_.err;
  const fs::path dir = scratch("resumed");
  fs::create_directories(dir);
  fs::copy_file(runs() / "nbv" / "session.vlog", dir / "session.vlog", fs::copy_options::overwrite_existing);
  // Walk the records (u32 type, u64 length, payload, u32 crc) to the 7th scan.
  const std::string log = read(dir / "session.vlog");
  std::size_t offset = 16, scans = 0, cut = 0;
  while (offset + 12 <= log.size() && cut == 0) {
    std::uint32_t type;
    std::uint64_t length;
    std::memcpy(&type, log.data() + offset, 4);
    std::memcpy(&length, log.data() + offset + 4, 8);
    if (type == 2 && ++scans == 7) cut = offset + 12 + length / 2;
    offset += 12 + length + 4;
  }
  ASSERT_GT(cut, 0u) << "the uninterrupted run has fewer than 7 scans";
  fs::resize_file(dir / "session.vlog", cut);

  const Result r = run("explore --world simple --resume " + dir.string() + " --threads 2 --no-model --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  auto a = report(runs() / "nbv");
  auto b = report(dir);
  a.erase("timing");
  b.erase("timing");
  EXPECT_EQ(a.dump(), b.dump());
  EXPECT_EQ(read(runs() / "nbv" / "trajectory.csv"), read(dir / "trajectory.csv"));
  EXPECT_EQ(read(runs() / "nbv" / "session.vlog"), read(dir / "session.vlog"));
}

TEST(ExploreErrors, ResumeNeedsALogOfThisWorld) {
  const fs::path dir = scratch("resume_bad");
  fs::create_directories(dir);
  Result r = run("explore --resume " + dir.string());
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("session.vlog: no such file"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  r = run("explore --resume " + dir.string() + " --seed 4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("takes the configuration from"), std::string::npos) << r.err;
  // A one-scan log of `simple` resumed as `structured`.
  ASSERT_EQ(run("explore --world simple --seed 3 --max-scans 1 --no-model --quiet --out " + dir.string()).code, 0);
  r = run("explore --world structured --resume " + dir.string() + " --quiet");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("was not recorded in world structured"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  fs::remove_all(dir);
}

// Bad configuration: one clear error line naming the key, exit code 2, and
// no output folder left behind.
void expect_rejected(const std::string& args, const std::string& needle, const fs::path& out) {
  const std::string world = args.find("--world") == std::string::npos ? " --world simple" : "";
  const Result r = run("explore --out " + out.string() + world + " " + args);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(needle), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
  EXPECT_FALSE(fs::exists(out)) << "output folder created for a rejected run";
}

TEST(ExploreErrors, BadConfigurationExitsWithTwoAndWritesNothing) {
  const fs::path dir = scratch("configs");
  fs::create_directories(dir);
  std::ofstream(dir / "zero_cell.toml") << "[grid]\ncell_size_m = 0.0\n";
  std::ofstream(dir / "unknown.toml") << "[planner]\nw_A = 0.5\nbogus = 1\n";
  std::ofstream(dir / "negative.toml") << "[planner]\nw_C = -0.09\n";
  expect_rejected("--weights 0.65,-0.25,0.10,0.09", "planner.w_Q = -0.25", dir / "out_weights");
  expect_rejected("--config " + (dir / "negative.toml").string(), "planner.w_C = -0.09", dir / "out_negative");
  expect_rejected("--config " + (dir / "zero_cell.toml").string(), "grid.cell_size_m = 0.0", dir / "out_zero");
  expect_rejected("--config " + (dir / "unknown.toml").string(), "unknown key planner.bogus", dir / "out_unknown");
  expect_rejected("--config " + (dir / "absent.toml").string(), "absent.toml: no such file", dir / "out_missing");
  expect_rejected("--planner random", "planner.kind = \"random\"", dir / "out_planner");
  expect_rejected("--world nowhere", "nowhere", dir / "out_world");
  fs::remove_all(dir);
}

TEST(ExploreErrors, PrintConfigIsTheShippedDefaults) {
  const Result r = run("explore --print-config");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, read(fs::path(VANTAGE_SOURCE_DIR) / "engine" / "config" / "defaults.toml"));
  const Result w = run("explore --print-config --weights 0.36,0.5,0.14,0.09 --seed 5");
  EXPECT_NE(w.out.find("w_Q = 0.5\n"), std::string::npos) << w.out;
  EXPECT_NE(w.out.find("seed = 5\n"), std::string::npos) << w.out;
}

}  // namespace
