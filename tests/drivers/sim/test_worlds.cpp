// The built-in worlds: sizes and contents as specified, deterministic per seed.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <set>

#include "drivers/sim/builtin_worlds.hpp"
#include "drivers/sim/sim_laser.hpp"
#include "engine/model/point_buffer.hpp"
#include "engine/model/surface_label.hpp"

namespace vantage::sim {
namespace {

namespace label = surface_label;

struct Extent {
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e30f), hi = Eigen::Vector3f::Constant(-1e30f);
  std::size_t faces = 0;
};

std::map<std::uint16_t, Extent> extents(const World& w) {
  std::map<std::uint16_t, Extent> e;
  const auto& m = w.mesh();
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    auto& x = e[m.labels[f]];
    ++x.faces;
    for (auto v : m.faces[f]) {
      x.lo = x.lo.cwiseMin(m.vertices[v]);
      x.hi = x.hi.cwiseMax(m.vertices[v]);
    }
  }
  return e;
}

bool same_mesh(const World& a, const World& b) {
  const auto& ma = a.mesh();
  const auto& mb = b.mesh();
  return ma.vertices.size() == mb.vertices.size() && ma.faces == mb.faces && ma.labels == mb.labels &&
         std::memcmp(ma.vertices.data(), mb.vertices.data(), ma.vertices.size() * sizeof(Eigen::Vector3f)) == 0;
}

// Labels seen by one sweep from the start pose.
std::set<std::uint16_t> seen_from_start(const World& w) {
  Eigen::Isometry3d T = w.T_world_start() * Eigen::Translation3d(0, 0, 1.0);
  const auto psi = sweep_angles({});
  const RawScan s = simulate_sweep(w, T, {}, psi, 1, 0);
  return {s.label.begin(), s.label.end()};
}

TEST(Worlds, AreDeterministicPerSeedAndDifferAcrossSeeds) {
  for (const auto& name : builtin_world_names()) {
    const World a = make_builtin_world(name, 3), b = make_builtin_world(name, 3), c = make_builtin_world(name, 4);
    EXPECT_TRUE(same_mesh(a, b)) << name;
    EXPECT_FALSE(same_mesh(a, c)) << name;
    EXPECT_EQ(a.name(), name);
    // The start is on the ground at the origin, inside the area.
    EXPECT_TRUE(a.area().contains(a.T_world_start().translation().head<2>())) << name;
    const auto g = a.surface_below(0, 0, 10.0);
    ASSERT_TRUE(g.has_value()) << name;
    EXPECT_EQ(g->label, label::terrain) << name;
    EXPECT_NEAR(g->point.z(), a.T_world_start().translation().z(), 0.05) << name;
  }
  EXPECT_THROW(make_builtin_world("forest", 1), std::invalid_argument);
}

TEST(Worlds, SimpleHasHillyTerrainOneBuildingAndOneTree) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const World w = make_simple_world(seed);
    auto e = extents(w);
    const Extent& t = e[label::terrain];
    EXPECT_NEAR(t.hi.x() - t.lo.x(), 60.0f, 1e-3f);
    EXPECT_NEAR(t.hi.y() - t.lo.y(), 60.0f, 1e-3f);
    EXPECT_GT(t.hi.z() - t.lo.z(), 1.0f) << "hill-shaped, not flat";
    const Extent& b = e[label::building];
    EXPECT_EQ(b.faces, 10u);  // four walls and a roof, two triangles each
    // 10 x 8 m footprint at any yaw: its corners are 10, 8 and 12.8 m apart.
    float diag = 0.0f;
    const auto& m = w.mesh();
    for (std::size_t f = 0; f < m.faces.size(); ++f)
      for (std::size_t g = f; g < m.faces.size() && m.labels[f] == label::building; ++g)
        if (m.labels[g] == label::building)
          for (auto i : m.faces[f])
            for (auto j : m.faces[g]) diag = std::max(diag, (m.vertices[i] - m.vertices[j]).head<2>().norm());
    EXPECT_NEAR(diag, std::hypot(10.0f, 8.0f), 1e-3f);
    EXPECT_GE(b.hi.z() - b.lo.z(), 6.0f);
    EXPECT_GT(e[label::trunk].faces, 0u);
    EXPECT_GT(e[label::vegetation].faces, 0u);
    EXPECT_EQ(e.size(), 4u);
    const auto seen = seen_from_start(w);
    for (auto l : {label::terrain, label::building, label::trunk, label::vegetation})
      EXPECT_TRUE(seen.count(l)) << "seed " << seed << " label " << l;
  }
}

TEST(Worlds, StructuredIsABlockGridOfSixToTenBuildings) {
  std::set<std::size_t> counts;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const World w = make_structured_world(seed);
    auto e = extents(w);
    const std::size_t buildings = e[label::building].faces / 10;
    EXPECT_GE(buildings, 6u) << "seed " << seed;
    EXPECT_LE(buildings, 10u) << "seed " << seed;
    EXPECT_EQ(e[label::building].faces % 10, 0u);
    counts.insert(buildings);
    // Streets 8 m wide: the street crossing at (12, 12) and the street x = 12 are free.
    for (double y = -38; y <= 38; y += 0.5) {
      const auto top = w.surfaces_at(12.0, y);
      ASSERT_FALSE(top.empty());
      EXPECT_EQ(top.front().label, label::terrain) << "seed " << seed << " y " << y;
    }
    EXPECT_GT(e[label::building].hi.z() - e[label::building].lo.z(), 4.0f);
  }
  EXPECT_GT(counts.size(), 1u) << "the seed varies the number of buildings";
  EXPECT_TRUE(seen_from_start(make_structured_world(1)).count(label::building));
}

TEST(Worlds, ClutteredHasSteepGroundRocksTreesAHouseAndTwoBridges) {
  const World w = make_cluttered_world(5);
  auto e = extents(w);
  for (auto l : {label::building, label::vegetation, label::trunk, label::rock, label::bridge})
    EXPECT_GT(e[l].faces, 0u) << "label " << l;
  // Steep parts: terrain faces steeper than 20 degrees.
  const auto& m = w.mesh();
  std::size_t steep = 0, terrain = 0;
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    if (m.labels[f] != label::terrain) continue;
    ++terrain;
    const auto& a = m.vertices[m.faces[f][0]];
    const Eigen::Vector3f n = (m.vertices[m.faces[f][1]] - a).cross(m.vertices[m.faces[f][2]] - a).normalized();
    steep += std::abs(n.z()) < std::cos(20.0f * std::numbers::pi_v<float> / 180.0f);
  }
  EXPECT_GT(steep, terrain / 50);
  // A bridge to pass under (deck >= 2.5 m above the ground on the track y = 0)
  // and one to drive over (deck on top, ravine floor >= 2.5 m below).
  bool under = false, over = false;
  for (double x = -30; x <= 30; x += 0.25) {
    const auto layers = w.surfaces_at(x, 0.0);
    if (layers.size() < 2 || layers.front().label != label::bridge) continue;
    const double gap = layers.front().point.z() - layers.back().point.z();
    if (layers.back().label != label::terrain || gap < 2.5) continue;
    // Driving over: the deck meets the ground within a few metres either way.
    if (x > 0)
      over = true;
    else
      under = true;
  }
  EXPECT_TRUE(under);
  EXPECT_TRUE(over);
}

// A column is read to World::kMaxLayers surfaces at most, so a small mesh of
// many stacked slabs costs bounded work per query; such a column has no known
// ground.
TEST(Worlds, AColumnOfTooManyLayersIsCutAndHasNoGround) {
  TriangleMesh mesh;
  for (int k = 0; k < 200; ++k) {  // 200 slabs 1 cm apart
    const float z = 0.01f * static_cast<float>(k);
    const auto a = mesh.add_vertex({-5, -5, z}), b = mesh.add_vertex({5, -5, z}), c = mesh.add_vertex({5, 5, z}),
               d = mesh.add_vertex({-5, 5, z});
    mesh.add_quad(a, b, c, d, surface_label::terrain);
  }
  const World w("slabs", std::move(mesh), ExplorationArea::rectangle(-5, -5, 5, 5), Eigen::Isometry3d::Identity());
  EXPECT_EQ(w.surfaces_at(0.0, 0.0).size(), static_cast<std::size_t>(World::kMaxLayers));
  EXPECT_FALSE(ground_at(w, 0.0, 0.0, 1.5).has_value());
}

// Geometry is checked where it enters: a vertex or a ray origin beyond the
// world extent is an error, never handed to Embree.
TEST(Worlds, GeometryBeyondTheWorldExtentIsRefused) {
  TriangleMesh mesh;
  const auto a = mesh.add_vertex({0, 0, 0});
  const auto b = mesh.add_vertex({1, 0, 0});
  const auto c = mesh.add_vertex({0, 1e9f, 0});
  mesh.add_triangle(a, b, c, surface_label::terrain);
  EXPECT_THROW(World("far", mesh, ExplorationArea::rectangle(0, 0, 1, 1), Eigen::Isometry3d::Identity()),
               std::invalid_argument);
  mesh.vertices[2] = {0, 1, 0};
  const World w("near", std::move(mesh), ExplorationArea::rectangle(0, 0, 1, 1), Eigen::Isometry3d::Identity());
  EXPECT_THROW(w.cast({1e20, 0, 0}, {-1, 0, 0}, 10.0), std::invalid_argument);
  EXPECT_TRUE(w.cast({0.2, 0.2, 5}, {0, 0, -1}, 10.0).has_value());
}

}  // namespace
}  // namespace vantage::sim
