// `vantage world` and `vantage scan` as a user runs them: standard PLY that our
// reader reads back, the same numbers as the library, one-line errors, exit 2.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/mesh_world.hpp"
#include "drivers/sim/sim_base.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/model/scan.hpp"
#include "io/ply/ply.hpp"

namespace vantage::sim {
namespace {

namespace fs = std::filesystem;

fs::path scratch() {
  // One folder per process: ctest runs the tests of this file in parallel.
  const fs::path dir = fs::path(testing::TempDir()) / ("vantage_cli_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  return dir;
}

// Removes the scratch folder when the process's tests are done.
struct CleanScratch : testing::Environment {
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(scratch(), ec);
  }
};
testing::Environment* const clean_scratch = testing::AddGlobalTestEnvironment(new CleanScratch);

struct CliRun {
  int code = -1;
  std::string err;
};

CliRun vantage(const std::string& args) {
  const fs::path err = scratch() / "stderr.txt";  // per process, so per test
  const std::string cmd = std::string("\"") + VANTAGE_CLI + "\" " + args + " > /dev/null 2> \"" + err.string() + "\"";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(err);
  std::stringstream s;
  s << in.rdbuf();
  r.err = s.str();
  return r;
}

TEST(Cli, ScanWritesStandardPlyWithTheLibrarysPoints) {
  const fs::path out = scratch() / "scan.ply";
  const CliRun r = vantage("scan --world simple --seed 4 --pose 3,2,30 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  {
    std::ifstream in(out, std::ios::binary);
    std::string magic, format;
    std::getline(in, magic);
    std::getline(in, format);
    EXPECT_EQ(magic, "ply");
    EXPECT_EQ(format, "format binary_little_endian 1.0");
  }
  const io::PlyMesh ply = io::read_ply(out);
  const char* names[] = {"x", "y", "z", "range", "row", "col", "label"};
  ASSERT_EQ(ply.vertex.size(), 7u);
  for (int k = 0; k < 7; ++k) EXPECT_EQ(ply.vertex[k].name, names[k]);

  // The same view in-process.
  const World w = make_simple_world(4);
  SimBase base(w, {}, 4);
  base.place(3, 2, 30 * std::numbers::pi / 180);
  const auto psi = sweep_angles({});
  const RawScan raw = simulate_sweep(w, base.T_world_sensor(), {}, psi, 4, 0);
  const Scan scan = scan_from_raw(raw, 0, PosePrior{});
  std::vector<std::size_t> valid;
  for (std::size_t i = 0; i < scan.points.size(); ++i)
    if (is_valid(scan.points.flags[i])) valid.push_back(i);
  ASSERT_EQ(ply.vertex_count(), valid.size());
  const auto& x = ply.column<float>("x");
  const auto& z = ply.column<float>("z");
  const auto& range = ply.column<float>("range");
  const auto& row = ply.column<std::uint16_t>("row");
  const auto& col = ply.column<std::uint16_t>("col");
  const auto& label = ply.column<std::uint16_t>("label");
  for (std::size_t k = 0; k < valid.size(); k += 97) {
    const std::size_t i = valid[k];
    EXPECT_EQ(std::size_t(row[k]) * raw.fan.cols + col[k], i);
    EXPECT_EQ(range[k], raw.range_m[i]);
    EXPECT_EQ(label[k], raw.label[i]);
    const Eigen::Vector3d p =
        base.T_world_sensor() * Eigen::Vector3d(scan.points.x[i], scan.points.y[i], scan.points.z[i]);
    EXPECT_NEAR(x[k], p.x(), 1e-4);
    EXPECT_NEAR(z[k], p.z(), 1e-4);
  }
  bool has_pose = false;
  for (const auto& c : ply.comments) has_pose |= c.rfind("T_world_sensor ", 0) == 0;
  EXPECT_TRUE(has_pose);
}

TEST(Cli, WorldWritesALabelledMeshThatLoadsBackAsTheSameWorld) {
  const fs::path out = scratch() / "world.ply";
  const CliRun r = vantage("world --world cluttered --seed 6 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const World back = load_mesh_world(out);
  const World orig = make_cluttered_world(6);
  EXPECT_EQ(back.mesh().labels, orig.mesh().labels);
  ASSERT_EQ(back.mesh().size(), orig.mesh().size());
  EXPECT_EQ(back.mesh().vertices[back.mesh().faces[5][1]], orig.mesh().vertices[orig.mesh().faces[5][1]]);
}

TEST(Cli, BadInputGivesOneErrorLineAndExitCode2) {
  const std::string out = (scratch() / "never.ply").string();
  const std::string cases[] = {
      "scan --world simple --pose 1,2 --out " + out,
      "scan --world simple --pose 1,x,0 --out " + out,
      "scan --world simple --pose 0,0,0 --step 0.3 --out " + out,
      "scan --world forest --pose 0,0,0 --out " + out,
      "scan --world simple --pose 900,0,0 --out " + out,
      "world --world missing.obj --out " + out,
      "world --world simple --area 1,1,0,0 --out " + out,
  };
  for (const auto& c : cases) {
    const CliRun r = vantage(c);
    EXPECT_EQ(r.code, 2) << c;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << c;
  }
}

}  // namespace
}  // namespace vantage::sim
