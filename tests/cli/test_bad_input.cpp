// The command line's contract with hostile input: every bad file, value or
// path ends in exit code 2 and one line on stderr naming what was wrong; the
// program never crashes, never runs away with memory or time, never shortens
// a session log it did not understand, and leaves no half-written or stray
// file. One test per kind of failure that was once possible.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <string>

#include "io/g2o/g2o.hpp"
#include "io/session_log/session_log.hpp"
#include "tests/support/files.hpp"
#include "tests/support/log_bytes.hpp"
#include "tests/support/run_vantage.hpp"

namespace vantage {
namespace {

namespace fs = std::filesystem;
using test::CommandResult;
using test::read_bytes;
using test::record_offsets;
using test::reseal;
using test::write_bytes;

class BadInput : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::scratch_dir("bad_input", ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  fs::path file(const std::string& name) const { return dir_ / name; }
  fs::path file(const std::string& name, const std::string& bytes) const {
    write_bytes(dir_ / name, bytes);
    return dir_ / name;
  }
  CommandResult run(const std::string& args) const { return test::run_vantage(args, dir_ / "stderr.txt"); }
  // Exit code 2 and one line on stderr holding every part.
  static void expect_refused(const CommandResult& r, std::initializer_list<std::string> parts) {
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "not one line: " << r.err;
    for (const auto& p : parts) EXPECT_NE(r.err.find(p), std::string::npos) << "'" << p << "' missing in: " << r.err;
  }
  // A short simulated run (2 scans, coarse steps) with its session log.
  fs::path short_run(const std::string& name) const {
    const fs::path cfg = file("coarse.toml",
                              "[sensor]\nres_p_deg = 2.0\nres_t_deg = 2.0\n[sim]\nturret_sweep_deg = 40.0\n"
                              "[stop]\nmax_scans = 2\n");
    const fs::path out = file(name);
    const CommandResult r =
        run("explore --world simple --quiet --no-model --config " + cfg.string() + " --out " + out.string());
    EXPECT_EQ(r.code, 0) << r.err;
    return out;
  }
  fs::path dir_;
};

// ---- crashes ---------------------------------------------------------------

TEST_F(BadInput, PcdFieldCountsThatOverflowTheStrideAreRefused) {
  const fs::path pcd = file("overflow.pcd",
                            "FIELDS x pad y pad2 z\nSIZE 4 4 4 4 4\nTYPE F U F U F\n"
                            "COUNT 1 2305843009213693952 1 2305843009213693952 1\nWIDTH 1\nDATA binary\n" +
                                std::string(12, '\0'));
  expect_refused(run("register " + pcd.string() + " " + pcd.string()), {"overflow.pcd", "COUNT"});
  const fs::path zero =
      file("zero.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 0\nWIDTH 1\nDATA ascii\n1 2\n");
  expect_refused(run("register " + zero.string() + " " + zero.string()), {"zero.pcd", "COUNT", "count 0"});
}

TEST_F(BadInput, PosesBeyondTheWorldExtentAreRefusedBeforeTheyReachEmbree) {
  expect_refused(run("scan --world simple --pose 1e20,0,0 --out " + file("s.ply").string()), {"--pose", "extent"});
  expect_refused(run("analyse --world simple --pose 0,1e300,0 --out " + file("a.ply").string()), {"--pose"});
  expect_refused(run("world --world simple --start 1e300,0 --out " + file("w.ply").string()), {"--start"});
  EXPECT_FALSE(fs::exists(file("s.ply")));
}

// ---- unbounded work and memory ---------------------------------------------

TEST_F(BadInput, ScansPastTheMemoryBudgetAreRefusedByTheConfiguration) {
  const fs::path cfg =
      file("fine.toml",
           "[run]\nmax_beams_per_scan = 100000000\n[sensor]\nres_p_deg = 0.05\nres_t_deg = 0.05\nfan_deg = 360.0\n"
           "[sim]\nturret_sweep_deg = 360.0\n");
  const CommandResult r = run("explore --world simple --config " + cfg.string() + " --out " + file("run").string());
  expect_refused(r, {"fine.toml", "sensor.res_p_deg", "run.memory_budget_mb"});
  EXPECT_FALSE(fs::exists(file("run"))) << "a refused run made its folder";
}

TEST_F(BadInput, GridsPastTheMemoryOrWorkBudgetAreRefusedBeforeTheyAllocate) {
  const fs::path cfg = file("cells.toml", "[run]\nmax_grid_cells = 64000000\n[grid]\ncell_size_m = 0.007\n");
  expect_refused(run("explore --world simple --config " + cfg.string() + " --out " + file("run").string()),
                 {"grid.cell_size_m", "run.memory_budget_mb"});
  // In range, and within memory, but every plan would cost seconds (a 1 km margin).
  const fs::path margin = file("margin.toml", "[grid]\nmargin_m = 1000.0\n");
  expect_refused(run("explore --world simple --config " + margin.string() + " --out " + file("run3").string()),
                 {"grid.margin_m = 1000", "16.9085 million cells, over run.max_grid_cells = 400000"});
  // A tiny file describing a 4 km square world asks for the same.
  const fs::path obj = file("square.obj", "v 0 0 0\nv 3990 0 0\nv 3990 3990 0\nv 0 3990 0\nf 1 2 3\nf 1 3 4\n");
  expect_refused(run("explore --world " + obj.string() + " --out " + file("run2").string()),
                 {"grid.cell_size_m", "million cells"});
}

TEST_F(BadInput, ALoggedPathFarOutsideTheWorldIsRefusedOnResume) {
  const fs::path out = short_run("run");
  std::string log = read_bytes(out / "session.vlog");
  const auto at = record_offsets(log);
  ASSERT_GE(at.size(), 3u);  // configuration, scan, drive, scan
  std::uint32_t type = 0;
  std::memcpy(&type, log.data() + at[2], 4);
  ASSERT_EQ(type, 3u) << "record 2 is not a drive";
  // The drive's waypoints: after scan (8), reached (1), distance (8), why (8 + n), count (8).
  std::uint64_t why = 0;
  std::memcpy(&why, log.data() + at[2] + 12 + 17, 8);
  const std::size_t first_waypoint = at[2] + 12 + 33 + why;
  const double far = 1e300;
  std::memcpy(log.data() + first_waypoint, &far, 8);
  reseal(log, at[2]);
  write_bytes(out / "session.vlog", log);
  expect_refused(run("explore --world simple --quiet --resume " + out.string()),
                 {"session.vlog", "record 2", "waypoints", "world extent"});
  EXPECT_EQ(read_bytes(out / "session.vlog"), log) << "a refused log was changed";
}

// ---- silent data loss ------------------------------------------------------

TEST_F(BadInput, ACorruptLengthInTheMiddleOfALogIsCorruptionNotATornTail) {
  const fs::path out = short_run("run");
  std::string log = read_bytes(out / "session.vlog");
  const auto at = record_offsets(log);
  ASSERT_GE(at.size(), 4u);
  log[at[1] + 4 + 5] = '\x01';  // bit 40 of the first scan's length: now past the end of the file
  write_bytes(out / "session.vlog", log);
  expect_refused(run("explore --world simple --quiet --resume " + out.string()),
                 {"session.vlog", "record 1", "byte " + std::to_string(at[1]), "corrupt"});
  EXPECT_EQ(read_bytes(out / "session.vlog"), log) << "the log was shortened";
}

TEST_F(BadInput, AWholeLastRecordThatFailsItsChecksumIsCorruption) {
  const fs::path out = short_run("run");
  std::string log = read_bytes(out / "session.vlog");
  log[log.size() - 20] ^= 0x5A;
  write_bytes(out / "session.vlog", log);
  expect_refused(run("explore --world simple --quiet --resume " + out.string()), {"checksum", "corrupt"});
  EXPECT_EQ(read_bytes(out / "session.vlog"), log);
}

TEST_F(BadInput, ResumeSaysWhatTornTailItCut) {
  const fs::path out = short_run("run");
  const std::string log = read_bytes(out / "session.vlog");
  const auto at = record_offsets(log);
  write_bytes(out / "session.vlog", log.substr(0, log.size() - 100));  // the last scan's append, cut short
  const CommandResult r = run("explore --world simple --quiet --no-model --resume " + out.string());
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("cut a scan record cut short"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at byte " + std::to_string(at.back())), std::string::npos) << r.err;
}

TEST_F(BadInput, ARefusedRunLeavesTheOldRunInItsFolderAsItWas) {
  const fs::path out = short_run("run");
  const std::string log = read_bytes(out / "session.vlog");
  const fs::path cfg = file("sweep.toml", "[sim]\nturret_sweep_deg = 1.3\n");
  expect_refused(run("explore --world simple --config " + cfg.string() + " --out " + out.string()),
                 {"sim.turret_sweep_deg"});
  EXPECT_EQ(read_bytes(out / "session.vlog"), log);
  EXPECT_TRUE(fs::exists(out / "report.json"));
}

// ---- silent garbage --------------------------------------------------------

const std::string kInfo = " 100 0 0 0 0 0 100 0 0 0 0 100 0 0 0 400 0 0 400 0 400\n";

TEST_F(BadInput, InformationMatricesThatAreNotPositiveSemiDefiniteAreRefused) {
  const fs::path g = file("indefinite.g2o",
                          "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
                          "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1 1 0 0 0 0 0 -5 0 0 0 0 1 0 0 0 1 0 0 1 0 1\n");
  expect_refused(run("posegraph " + g.string() + " --out " + file("out.g2o").string()),
                 {"indefinite.g2o", "line 3", "positive semi-definite"});
  EXPECT_FALSE(fs::exists(file("out.g2o")));
}

TEST_F(BadInput, AHugeQuaternionIsTheRotationItMeans) {
  // 1e200 0 0 0 is half a turn about x, not the identity.
  const fs::path g = file("huge.g2o",
                          "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 1e200 0 0 0\n"
                          "EDGE_SE3:QUAT 0 1 1 0 0 1e200 0 0 0" +
                              kInfo);
  const CommandResult r = run("posegraph " + g.string() + " --out " + file("out.g2o").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const io::G2oGraph out = io::read_g2o(file("out.g2o"));
  ASSERT_EQ(out.graph.T_world_node.size(), 2u);
  EXPECT_TRUE(
      out.graph.T_world_node[1].linear().isApprox(Eigen::Vector3d(1, -1, -1).asDiagonal().toDenseMatrix(), 1e-9))
      << out.graph.T_world_node[1].linear();
}

TEST_F(BadInput, NonFiniteAndOutOfRangeNumbersAreRefused) {
  const fs::path pcd =
      file("c.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 3\nDATA ascii\n0 0 0\n1 0 0\n0 1 0\n");
  expect_refused(run("register " + pcd.string() + " " + pcd.string() + " --init nan,0,0,0,0,0"), {"--init", "nan"});
  expect_refused(run("register " + pcd.string() + " " + pcd.string() + " --voxel 1e-300"), {"--voxel"});
  const fs::path wide = file("wide.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 4294967297\nDATA ascii\n0 0 0\n");
  expect_refused(run("register " + wide.string() + " " + pcd.string()), {"wide.pcd", "WIDTH", "32 bits"});
  expect_refused(run("world --world simple --seed -1 --out " + file("w.ply").string()), {"--seed", "'-1'"});
  expect_refused(run("explore --world simple --seed 18446744073709551616 --out " + file("r").string()), {"--seed"});
  expect_refused(run("world --world simple --seed 9000000000000000001 --out " + file("w.ply").string()), {"--seed"});
  expect_refused(run("explore --world simple --threads -5 --out " + file("r").string()), {"--threads"});
  expect_refused(run("world --world simple --area 0,0,1e300,1e300 --out " + file("w.ply").string()), {"--area"});
}

TEST_F(BadInput, AUosPoseFarOutsideTheWorldIsRefusedNamingThePoseFile) {
  std::string points;
  for (int i = 0; i < 360 * 2; ++i) points += std::to_string(100 + i % 7) + " 20 " + std::to_string(300 + i % 5) + "\n";
  file("scan000.3d", points);
  file("scan000.pose", "1e30 0 1e30\n0 0 0\n");
  expect_refused(run("analyse --scan " + file("scan000.3d").string() + " --out " + file("a.ply").string()),
                 {"scan000.pose", "world extent"});
}

// ---- unclear errors and exit codes -----------------------------------------

TEST_F(BadInput, ARegistrationThatFailsExitsTwoWithItsReasonOnStderr) {
  const fs::path one = file("one.pcd", "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 1\nDATA ascii\n1 2 3\n");
  expect_refused(run("register " + one.string() + " " + one.string()), {"one.pcd", "failed"});
}

TEST_F(BadInput, AGraphThatDoesNotConvergeIsNotWrittenOut) {
  std::string g = "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\n";
  for (int i = 1; i < 8; ++i)
    g += "VERTEX_SE3:QUAT " + std::to_string(i) + " " + std::to_string(3 * i) + " 2 1 0 0 0 1\n";
  for (int i = 0; i < 7; ++i)
    g += "EDGE_SE3:QUAT " + std::to_string(i) + " " + std::to_string(i + 1) + " 1 0 0 0 0 0.2 0.98" + kInfo;
  g += "EDGE_SE3:QUAT 7 0 -6 0 0 0 0 0 1" + kInfo;
  const fs::path in = file("loop.g2o", g);
  expect_refused(run("posegraph " + in.string() + " --max-iterations 1 --out " + file("out.g2o").string()),
                 {"did not converge", "not written"});
  EXPECT_FALSE(fs::exists(file("out.g2o")));
}

TEST_F(BadInput, UnusableOutputPathsExitTwoWithOneLine) {
  fs::create_directories(file("a_folder"));
  file("a_file", "x");
  expect_refused(run("world --world simple --out " + file("a_folder").string()), {"a_folder"});
  expect_refused(run("world --world simple --out " + (file("a_file") / "w.ply").string()), {"a_file"});
  expect_refused(run("explore --world simple --out " + (file("a_file") / "run").string()), {"a_file"});
  expect_refused(run("experiments --world simple --max-scans 1 --out " + (file("a_file") / "ex").string()), {"a_file"});
}

TEST_F(BadInput, ExperimentsRefuseABadConfigurationBeforeMakingAnyFolder) {
  const fs::path cfg = file("sweep.toml", "[sim]\nturret_sweep_deg = 1.3\n");
  expect_refused(run("experiments --config " + cfg.string() + " --out " + file("ex").string()),
                 {"sim.turret_sweep_deg"});
  EXPECT_FALSE(fs::exists(file("ex")));
}

// ---- stray files -----------------------------------------------------------

TEST_F(BadInput, AnOutputThatCannotBeWrittenLeavesNoTemporaryBehind) {
  const fs::path g = file("chain.g2o",
                          "VERTEX_SE3:QUAT 0 0 0 0 0 0 0 1\nVERTEX_SE3:QUAT 1 1 0 0 0 0 0 1\n"
                          "EDGE_SE3:QUAT 0 1 1 0 0 0 0 0 1" +
                              kInfo);
  fs::create_directories(file("taken"));
  expect_refused(run("posegraph " + g.string() + " --out " + file("taken").string()), {"taken"});
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find("tmp"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace vantage
