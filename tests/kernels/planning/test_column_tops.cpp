// The column-top bound: it says "clear" only for segments certainly above
// every column, and with it the view terms are exactly those of casting every
// ray through Embree.
#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <cstdint>
#include <vector>

#include "embree_scene.hpp"
#include "hand_grid.hpp"
#include "kernels/core/random.hpp"
#include "kernels/planning/column_tops.hpp"
#include "kernels/planning/view_terms.hpp"

namespace vantage::planning {
namespace {

// A 10 m x 10 m grid of flat ground (0.00..0.02 m) with one 2 m post at (5.25, 5.25).
struct PostSite {
  test::HandGrid h{0.0, 0.0, 20, 20};
  ColumnTops tops;
  PostSite() {
    for (std::uint32_t c = 0; c < h.geo.size(); ++c) h.ground(c);
    h.wall(h.at(5.25, 5.25), 2.0f);
    column_tops(h.view(), 0, 0, 20, 20, tops);
  }
};

TEST(ColumnTops, TopsAndBlocks) {
  PostSite s;
  EXPECT_EQ(s.tops.cols, 20);
  EXPECT_EQ(s.tops.bcols, 5);
  EXPECT_FLOAT_EQ(s.tops.top[10 * 20 + 10], 2.0f);
  EXPECT_FLOAT_EQ(s.tops.top[0], 0.02f);
  EXPECT_FLOAT_EQ(s.tops.block_top[2 * 5 + 2], 2.0f);  // block of cells 8..11
  EXPECT_FLOAT_EQ(s.tops.block_top[0], 0.02f);
}

TEST(ColumnTops, ClearOnlyAboveEveryColumn) {
  PostSite s;
  const double o[3] = {1.0, 5.25, 1.0};
  // Level at 1 m across the post (2 m): not clear; at 2.5 m: clear.
  const double across[3] = {8.0, 0.0, 0.0};
  EXPECT_FALSE(segment_above_columns(s.tops, o, across, 0.0, 1.0));
  const double high_o[3] = {1.0, 5.25, 2.5};
  EXPECT_TRUE(segment_above_columns(s.tops, high_o, across, 0.0, 1.0));
  // Stopping before the post's cell (x < 5.0 m): clear.
  EXPECT_TRUE(segment_above_columns(s.tops, o, across, 0.0, 3.9 / 8.0));
  // Ending 0.5 mm over the ground's top: within the margin, so not certain.
  const double down[3] = {2.0, 0.0, 0.0205 - 1.0};
  EXPECT_FALSE(segment_above_columns(s.tops, o, down, 0.0, 1.0));
  EXPECT_TRUE(segment_above_columns(s.tops, o, down, 0.0, 0.9));
  // Leaving the window: not certain.
  const double out[3] = {-3.0, 0.0, 0.0};
  EXPECT_FALSE(segment_above_columns(s.tops, o, out, 0.0, 1.0));
  // Passing beside the post by more than the margin: clear; grazing its side: not.
  const double beside_o[3] = {1.0, 5.0 - 0.01, 1.0};
  EXPECT_TRUE(segment_above_columns(s.tops, beside_o, across, 0.0, 1.0));
  const double graze_o[3] = {1.0, 5.0 - 0.0005, 1.0};
  EXPECT_FALSE(segment_above_columns(s.tops, graze_o, across, 0.0, 1.0));
}

// With and without the bound, A, Q, O and every count are bit-identical, on
// rough ground with walls and posts, from many sensor positions; the bound
// answers most questions without a query.
TEST(ColumnTops, ViewTermsIdenticalToEveryRayThroughEmbree) {
  test::HandGrid h(0.0, 0.0, 100, 100);  // 50 m x 50 m
  for (std::uint32_t c = 0; c < h.geo.size(); ++c) {
    const double x = h.geo.centre_x(c), y = h.geo.centre_y(c);
    const float z = static_cast<float>(0.05 * x + 0.08 * rng::uniform(3, c, 0));  // slope and roughness
    const double u = rng::uniform(3, c, 1);
    if (u < 0.15) continue;  // unknown
    if (x > 20.0 && x < 20.5 && (y < 15.0 || y > 18.0)) h.wall(c, 3.0f);
    else if (u > 0.995) h.set(c, z, z + 1.5f, 20, 0.0f, 1.0f, 0.5f, false);  // a post
    else h.set(c, z, z + 0.03f, 10, 1.0f, 0.0f, static_cast<float>(0.2 + 0.7 * rng::uniform(3, c, 2)));
    if (u > 0.97) h.zone(c, WorldZone{static_cast<float>(x), static_cast<float>(y), z + 0.5f, 1.0f, 0.0f, 0.0f});
  }
  const CellsView g = h.view();
  test::ColumnScene scene(g);
  std::vector<float> ground(g.size(), 0.0f);
  for (std::uint32_t c = 0; c < g.size(); ++c) ground[c] = g.count[c] > 0 ? g.h_min[c] : 0.05f * g.geometry.centre_x(c);
  std::vector<SensorAt> s;
  for (std::uint32_t k = 0; k < 40; ++k) {
    const double x = 5.0 + 40.0 * rng::uniform(4, k, 0), y = 5.0 + 40.0 * rng::uniform(4, k, 1);
    s.push_back({x, y, 0.05 * x + 1.0});
  }
  ViewParams with, without, no_trim;
  with.column_bound = true;
  no_trim.column_bound = true;
  no_trim.column_trim = false;
  without.column_bound = false;
  std::vector<ViewTerms> a(s.size()), b(s.size()), one(s.size());
  {
    tbb::global_control two_threads(tbb::global_control::max_allowed_parallelism, 2);
    view_terms(g, scene.scene, ground, s, with, a);
  }
  {
    tbb::global_control one_thread(tbb::global_control::max_allowed_parallelism, 1);
    view_terms(g, scene.scene, ground, s, with, one);
  }
  view_terms(g, scene.scene, ground, s, without, b);
  std::vector<ViewTerms> c(s.size());
  view_terms(g, scene.scene, ground, s, no_trim, c);
  std::uint64_t clear = 0, cast = 0, occluded = 0;
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(a[k].A, b[k].A) << k;
    EXPECT_EQ(a[k].Q, b[k].Q) << k;
    EXPECT_EQ(a[k].O, b[k].O) << k;
    EXPECT_EQ(a[k].occluded, b[k].occluded) << k;
    EXPECT_EQ(a[k].visible, b[k].visible) << k;
    EXPECT_EQ(one[k].A, a[k].A) << k;  // 1 and 2 threads
    EXPECT_EQ(one[k].Q, a[k].Q) << k;
    EXPECT_EQ(one[k].O, a[k].O) << k;
    EXPECT_EQ(one[k].rays_embree, a[k].rays_embree) << k;
    EXPECT_EQ(c[k].A, b[k].A) << k;
    EXPECT_EQ(c[k].Q, b[k].Q) << k;
    EXPECT_EQ(c[k].O, b[k].O) << k;
    EXPECT_EQ(a[k].rays, b[k].rays) << k;
    EXPECT_EQ(b[k].rays_embree, b[k].rays) << k;
    EXPECT_LE(a[k].rays_embree, a[k].rays) << k;
    clear += a[k].rays - a[k].rays_embree, cast += a[k].rays_embree, occluded += b[k].occluded;
  }
  EXPECT_GT(occluded, 0u);      // the scene does hide things
  EXPECT_GT(clear, cast);       // and the bound answers most questions
}

}  // namespace
}  // namespace vantage::planning
