// The column shortcut: a segment it calls occluded is occluded for Embree
// too; with it the view terms are exactly those of casting every ray through
// Embree; and the one visibility pass A, Q and O share gives each term what it
// would get alone.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "embree_scene.hpp"
#include "hand_grid.hpp"
#include "kernels/core/random.hpp"
#include "kernels/planning/column_sight.hpp"
#include "kernels/planning/view_terms.hpp"

namespace vantage::planning {
namespace {

// A 10 m x 10 m grid of flat ground (0.00..0.02 m) with one 2 m post at (5.25, 5.25).
struct PostSite {
  test::HandGrid h{0.0, 0.0, 20, 20};
  ColumnField field;
  PostSite() {
    for (std::uint32_t c = 0; c < h.geo.size(); ++c) h.ground(c);
    h.wall(h.at(5.25, 5.25), 2.0f);
    column_field(h.view(), 0, 0, 20, 20, field);
  }
  bool occluded(float ox, float oy, float oz, float dx, float dy, float dz, float t1 = 1.0f) const {
    const float o[3] = {ox, oy, oz}, d[3] = {dx, dy, dz};
    return certainly_occluded(field, o, d, 0.0f, t1);
  }
};

TEST(ColumnSight, Field) {
  PostSite s;
  EXPECT_EQ(s.field.cols, 20);
  EXPECT_FLOAT_EQ(s.field.span[10 * 20 + 10][1], 2.0f);
  EXPECT_FLOAT_EQ(s.field.span[0][1], 0.02f);
  EXPECT_EQ(s.field.span[0][0], 0.0f);
}

TEST(ColumnSight, CertainOnlyWhenOneEndIsInsideAColumn) {
  PostSite s;
  // Ending inside the post: occluded; ending in front of it: not certain.
  EXPECT_TRUE(s.occluded(1.1f, 5.3f, 1.0f, 4.1f, 0.0f, 0.0f));
  EXPECT_FALSE(s.occluded(1.1f, 5.3f, 1.0f, 3.8f, 0.0f, 0.0f));
  // Straight through it (both ends outside): left to Embree.
  EXPECT_FALSE(s.occluded(1.1f, 5.3f, 1.0f, 8.0f, 0.0f, 0.0f));
  // Down into the ground column (0.00..0.02): occluded; ending 5 mm above it: not certain.
  EXPECT_TRUE(s.occluded(1.1f, 5.3f, 1.0f, 2.0f, 0.0f, -0.99f));
  EXPECT_FALSE(s.occluded(1.1f, 5.3f, 1.0f, 2.0f, 0.0f, 0.025f - 1.0f));
  // Ending 0.1 mm inside the post's side or top: too close to its face to be sure.
  EXPECT_FALSE(s.occluded(1.1f, 5.3f, 1.0f, 5.0001f - 1.1f, 0.0f, 0.0f));
  EXPECT_FALSE(s.occluded(1.1f, 5.3f, 2.5f, 4.1f, 0.0f, -0.5001f));
  // Starting inside the post and ending outside: occluded too.
  EXPECT_TRUE(s.occluded(5.25f, 5.3f, 1.0f, 3.0f, 0.0f, 0.0f));
  // Leaving the window: not certain.
  EXPECT_FALSE(s.occluded(1.1f, 5.3f, 1.0f, -3.0f, 0.0f, 0.0f));
}

// Rough ground with walls, posts, overhangs (columns that start high) and
// unknown cells, 50 m x 50 m.
test::HandGrid rough_site() {
  test::HandGrid h(0.0, 0.0, 100, 100);
  for (std::uint32_t c = 0; c < h.geo.size(); ++c) {
    const double x = h.geo.centre_x(c), y = h.geo.centre_y(c);
    const float z = static_cast<float>(0.05 * x + 0.08 * rng::uniform(3, c, 0));  // slope and roughness
    const double u = rng::uniform(3, c, 1);
    if (u < 0.15) continue;  // unknown
    if (x > 20.0 && x < 20.5 && (y < 15.0 || y > 18.0)) h.wall(c, 3.0f);
    else if (u > 0.995) h.set(c, z, z + 1.5f, 20, 0.0f, 1.0f, 0.5f, false);  // a post
    else if (u > 0.99) h.set(c, z + 1.2f, z + 2.5f, 20, 0.0f, 1.0f, 0.5f, false);  // a canopy
    else if (u > 0.985) h.set(c, z, z, 1, 1.0f, 0.0f, 0.3f);  // one point: a flat column
    else h.set(c, z, z + 0.03f, 10, 1.0f, 0.0f, static_cast<float>(0.2 + 0.7 * rng::uniform(3, c, 2)));
    if (u > 0.97) h.zone(c, WorldZone{static_cast<float>(x), static_cast<float>(y), z + 0.5f, 1.0f, 0.0f, 0.0f});
  }
  return h;
}

// The rough site with its Embree scene, the ground of its unknown cells (the
// slope) and `n` sensors 1 m above the slope, drawn from stream `stream`.
struct RoughViews {
  test::HandGrid h = rough_site();
  CellsView g = h.view();
  test::ColumnScene scene{g};
  std::vector<float> ground;
  std::vector<SensorAt> sensors;
  RoughViews(std::uint32_t n, std::uint64_t stream) : ground(g.size(), 0.0f) {
    for (std::uint32_t c = 0; c < g.size(); ++c)
      ground[c] = g.count[c] > 0 ? g.h_min[c] : 0.05f * static_cast<float>(g.geometry.centre_x(c));
    for (std::uint32_t k = 0; k < n; ++k) {
      const double x = 5.0 + 40.0 * rng::uniform(stream, k, 0), y = 5.0 + 40.0 * rng::uniform(stream, k, 1);
      sensors.push_back({x, y, 0.05 * x + 1.0});
    }
  }
  void terms(const ViewParams& p, std::vector<ViewTerms>& out) const {
    out.assign(sensors.size(), ViewTerms{});
    view_terms(g, scene.scene, ground, sensors, p, out);
  }
};

// Every segment the shortcut calls occluded is occluded for Embree, over many
// random segments, most of them grazing the ground.
TEST(ColumnSight, AgreesWithEmbree) {
  test::HandGrid h = rough_site();
  const CellsView g = h.view();
  test::ColumnScene scene(g);
  ColumnField field;
  column_field(g, 0, 0, 100, 100, field);
  std::uint64_t certain = 0, blocked = 0;
  for (std::uint32_t k = 0; k < 20000; ++k) {
    const float ox = static_cast<float>(5.0 + 40.0 * rng::uniform(5, k, 0));
    const float oy = static_cast<float>(5.0 + 40.0 * rng::uniform(5, k, 1));
    const float oz = static_cast<float>(0.05 * ox + 1.0);
    const float tx = static_cast<float>(1.0 + 48.0 * rng::uniform(5, k, 2));
    const float ty = static_cast<float>(1.0 + 48.0 * rng::uniform(5, k, 3));
    const float tz = static_cast<float>(0.05 * tx + 3.0 * rng::uniform(5, k, 4) - 0.2);
    const float o[3] = {ox, oy, oz}, d[3] = {tx - ox, ty - oy, tz - oz};
    const float t0 = 0.01f, t1 = 0.98f;
    RTCRay ray{ox, oy, oz, t0, d[0], d[1], d[2], 0.0f, t1, 0xFFFFFFFFu, 0u, 0u};
    RTCIntersectContext ctx;
    rtcInitIntersectContext(&ctx);
    rtcOccluded1(scene.scene, &ctx, &ray);
    const bool embree_blocked = ray.tfar == -std::numeric_limits<float>::infinity();
    blocked += embree_blocked ? 1 : 0;
    if (!certainly_occluded(field, o, d, t0, t1)) continue;
    ++certain;
    ASSERT_TRUE(embree_blocked) << "segment " << k;
  }
  EXPECT_GT(blocked, 2000u);        // the scene does hide things
  EXPECT_GT(certain, 100u);         // and the shortcut answers some of them
}

void expect_same(const ViewTerms& a, const ViewTerms& b, std::size_t k) {
  EXPECT_EQ(a.A, b.A) << k;
  EXPECT_EQ(a.Q, b.Q) << k;
  EXPECT_EQ(a.O, b.O) << k;
  EXPECT_EQ(a.occluded, b.occluded) << k;
  EXPECT_EQ(a.visible, b.visible) << k;
}

// With and without the shortcut, A, Q, O and every count are bit-identical, on
// rough ground from many sensor positions, at 1 and 2 threads.
TEST(ColumnSight, ViewTermsIdenticalToEveryRayThroughEmbree) {
  RoughViews site(40, 4);
  const std::vector<SensorAt>& s = site.sensors;
  ViewParams shortcut, every_ray;
  shortcut.column_shortcut = true;
  every_ray.column_shortcut = false;
  std::vector<ViewTerms> a(s.size()), b(s.size()), one(s.size());
  {
    tbb::global_control two_threads(tbb::global_control::max_allowed_parallelism, 2);
    site.terms(shortcut, a);
  }
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    site.terms(shortcut, one);
  }
  site.terms(every_ray, b);
  std::uint64_t skipped = 0, occluded = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    expect_same(a[k], b[k], k);
    EXPECT_EQ(a[k].rays, b[k].rays) << k;
    expect_same(one[k], a[k], k);  // 1 and 2 threads
    EXPECT_EQ(one[k].rays_embree, a[k].rays_embree) << k;
    EXPECT_EQ(b[k].rays_embree, b[k].rays) << k;
    skipped += a[k].rays - a[k].rays_embree, occluded += b[k].occluded;
  }
  EXPECT_GT(occluded, 0u);  // the scene does hide things
  EXPECT_GT(skipped, 0u);   // and the shortcut saves queries
}

// The terms share one visibility pass (one ray per explored cell for Q and O,
// three per unknown cell for A and O); each term is what it is when computed
// alone, with its own rays only.
TEST(ColumnSight, SharedPassGivesEachTermItsOwnValue) {
  RoughViews site(20, 6);
  const std::vector<SensorAt>& s = site.sensors;
  for (const bool shortcut : {true, false}) {
    ViewParams all, only_a, only_q, only_o;
    all.column_shortcut = only_a.column_shortcut = only_q.column_shortcut = only_o.column_shortcut = shortcut;
    only_a.want_Q = only_a.want_O = false;
    only_q.want_A = only_q.want_O = false;
    only_o.want_A = only_o.want_Q = false;
    std::vector<ViewTerms> t(s.size()), ta(s.size()), tq(s.size()), to(s.size());
    site.terms(all, t);
    site.terms(only_a, ta);
    site.terms(only_q, tq);
    site.terms(only_o, to);
    std::uint64_t shared = 0, separate = 0;
    for (std::size_t k = 0; k < s.size(); ++k) {
      EXPECT_EQ(t[k].A, ta[k].A) << k;
      EXPECT_EQ(t[k].Q, tq[k].Q) << k;
      EXPECT_EQ(t[k].O, to[k].O) << k;
      EXPECT_GT(t[k].A + t[k].Q + t[k].O, 0.0) << k;
      shared += t[k].rays, separate += ta[k].rays + tq[k].rays + to[k].rays;
    }
    EXPECT_LT(shared, separate);  // fewer rays than each term casting its own
  }
}

}  // namespace
}  // namespace vantage::planning
