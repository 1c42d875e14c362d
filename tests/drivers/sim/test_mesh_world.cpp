// Mesh files as worlds: OBJ groups become labels, PLY per-vertex labels round
// trip, area and start defaults, errors name the file.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/mesh_world.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/model/point_buffer.hpp"
#include "engine/model/surface_label.hpp"
#include "io/obj/obj.hpp"
#include "io/ply/ply.hpp"

namespace vantage::sim {
namespace {

std::filesystem::path scratch(const std::string& name) {
  // One folder per process: ctest runs these tests in parallel, other build trees too.
  const auto dir = std::filesystem::path(testing::TempDir()) / ("vantage_mesh_world_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

// Removes the scratch folder when the process's tests are done.
struct CleanScratch : testing::Environment {
  void TearDown() override {
    std::error_code ec;
    std::filesystem::remove_all(scratch("x").parent_path(), ec);
  }
};
testing::Environment* const clean_scratch = testing::AddGlobalTestEnvironment(new CleanScratch);

// A 20 x 10 m ground (group "yard") with a 2 m cube (group "shed") on its centre.
void write_yard(const std::filesystem::path& p) {
  std::ofstream out(p);
  out << "g yard\nv -10 -5 0\nv 10 -5 0\nv 10 5 0\nv -10 5 0\nf 1 2 3 4\n"
         "g shed\n"
         "v -1 -1 0\nv 1 -1 0\nv 1 1 0\nv -1 1 0\nv -1 -1 2\nv 1 -1 2\nv 1 1 2\nv -1 1 2\n"
         "f 5 6 10 9\nf 6 7 11 10\nf 7 8 12 11\nf 8 5 9 12\nf 9 10 11 12\n";
}

TEST(MeshWorld, ObjGroupsBecomeLabelsAndTheStartIsDrivableGroundNearTheCentre) {
  const auto path = scratch("yard.obj");
  write_yard(path);
  const World w = make_world(path.string(), 0);
  ASSERT_EQ(w.mesh().size(), 12u);
  EXPECT_EQ(w.mesh().labels[0], surface_label::first_mesh_group);
  EXPECT_EQ(w.mesh().labels[2], surface_label::first_mesh_group + 1);
  EXPECT_EQ(w.label_names().at(surface_label::first_mesh_group), "yard");
  EXPECT_EQ(w.label_names().at(surface_label::first_mesh_group + 1), "shed");
  EXPECT_NEAR(w.area().area_m2(), 200.0, 1e-6);
  EXPECT_TRUE(w.area().contains({9.9, 4.9}));
  EXPECT_FALSE(w.area().contains({10.1, 0}));
  // The centre is inside the closed shed: the start is the nearest ground
  // point outside it with room for the robot.
  const Eigen::Vector3d s = w.T_world_start().translation();
  const auto g = w.surface_below(s.x(), s.y(), s.z() + 0.01);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->label, surface_label::first_mesh_group);
  EXPECT_NEAR(s.z(), 0.0, 1e-3);
  EXPECT_GT(s.head<2>().cwiseAbs().maxCoeff(), 1.0) << s.transpose();
  EXPECT_LT(s.head<2>().norm(), 2.5) << s.transpose();
  // A scan from just outside the shed sees both labels.
  Eigen::Isometry3d T = start_pose_at(w, -4, 0, 0) * Eigen::Translation3d(0, 0, 1);
  const auto psi = sweep_angles({});
  const RawScan scan = simulate_sweep(w, T, {}, psi, 1, 0);
  bool yard = false, shed = false;
  for (auto l : scan.label) yard |= l == 16, shed |= l == 17;
  EXPECT_TRUE(yard);
  EXPECT_TRUE(shed);
  std::filesystem::remove(path);
}

TEST(MeshWorld, PlyWithPerVertexLabelsRoundTripsABuiltInWorld) {
  const World simple = make_simple_world(4);
  const auto& m = simple.mesh();
  io::PlyMesh ply;
  std::vector<float> x, y, z;
  std::vector<std::uint16_t> label;
  for (std::size_t f = 0; f < m.size(); ++f) {
    for (auto v : m.faces[f]) {
      x.push_back(m.vertices[v].x());
      y.push_back(m.vertices[v].y());
      z.push_back(m.vertices[v].z());
      label.push_back(m.labels[f]);
    }
    const auto k = static_cast<std::uint32_t>(3 * f);
    ply.faces.push_back({k, k + 1, k + 2});
  }
  ply.vertex = {{"x", x}, {"y", y}, {"z", z}, {"label", label}};
  const auto path = scratch("simple.ply");
  io::write_ply(path, ply);
  const World back = make_world(path.string(), 0);
  EXPECT_EQ(back.mesh().labels, m.labels);
  EXPECT_NEAR(back.area().area_m2(), 60.0 * 60.0, 1e-3);
  // Start: the drivable ground nearest the mesh centre (0, 0), on the terrain.
  EXPECT_LE(back.T_world_start().translation().head<2>().norm(), 0.5);
  EXPECT_NEAR(back.T_world_start().translation().z(), 0.0, 0.1);
  std::filesystem::remove(path);
}

TEST(MeshWorld, BadFilesAndNamesGiveClearErrors) {
  EXPECT_THROW(make_world("forest", 0), std::invalid_argument);
  try {
    make_world("nowhere/missing.obj", 0);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("missing.obj"), std::string::npos);
  }
  const auto path = scratch("broken.obj");
  {
    std::ofstream out(path);
    out << "v 0 0 0\nv 1 0 zero\n";
  }
  try {
    make_world(path.string(), 0);
    FAIL();
  } catch (const io::ObjError& e) {
    EXPECT_NE(std::string(e.what()).find("broken.obj:2:"), std::string::npos) << e.what();
  }
  const auto empty = scratch("empty.obj");
  {
    std::ofstream out(empty);
    out << "v 0 0 0\n";
  }
  EXPECT_THROW(make_world(empty.string(), 0), std::invalid_argument);
  std::filesystem::remove(path);
  std::filesystem::remove(empty);
}

// 200 steep slabs 1 cm apart: every vertical meets up to World::kMaxLayers
// surfaces, so a full start search casts millions of rays through a stack
// (13.7 s). The search stops at its budget of surfaces, with a message.
TEST(MeshWorld, StackedSteepSlabsAreRefusedWithinTheStartSearchBudget) {
  const auto path = scratch("slabs.obj");
  {
    std::ofstream out(path);
    for (int k = 0; k < 200; ++k) {
      const double dz = 0.01 * k;
      out << "v -40 -40 " << -23.094 + dz << "\nv 40 -40 " << 23.094 + dz << "\nv 40 40 " << 23.094 + dz
          << "\nv -40 40 " << -23.094 + dz << "\n";
      out << "f " << 4 * k + 1 << " " << 4 * k + 2 << " " << 4 * k + 3 << "\nf " << 4 * k + 1 << " " << 4 * k + 3 << " "
          << 4 * k + 4 << "\n";
    }
  }
  try {
    make_world(path.string(), 0);
    ADD_FAILURE() << "a start was found on 30 degree slabs";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("slabs.obj: no drivable ground (slope <= 20 degrees) among the first 200000"),
              std::string::npos)
        << e.what();
  }
  std::filesystem::remove(path);
}

// A FIFO (or a device) named as a world is refused before it is opened: a
// FIFO without a writer would block the reader for ever, /dev/zero fill memory.
TEST(MeshWorld, AWorldFileThatIsNotARegularFileIsRefused) {
  const auto path = scratch("pipe.obj");
  std::filesystem::remove(path);
  ASSERT_EQ(mkfifo(path.c_str(), 0600), 0);
  try {
    make_world(path.string(), 0);
    ADD_FAILURE() << "a FIFO was read as a mesh";
  } catch (const io::ObjError& e) {
    EXPECT_NE(std::string(e.what()).find("pipe.obj: not a regular file"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace vantage::sim
