#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

#include "embree_scene.hpp"
#include "hand_grid.hpp"
#include "kernels/planning/view_terms.hpp"

namespace vantage::planning {
namespace {

std::vector<float> flat_unknown(const CellsView& g, float z = 0.0f) {
  std::vector<float> ground(g.size(), z);
  for (std::uint32_t c = 0; c < g.size(); ++c)
    if (g.count[c] > 0) ground[c] = g.h_min[c];
  return ground;
}

// (16)-(18) by hand: range 0.8 m around a sensor 1 m up at a cell centre
// reaches the 9 cells whose centres are within 0.8 m (C_se = 9). Their ground
// points are all below the fan's 45 deg down, and so is the middle point of
// the sensor's own cell (0.9 m, straight down): n_il = 10, and
// A = (0.25*9 - 10*0.25/3) / (pi 0.8^2) = 0.704592.
TEST(InformationGain, HandComputedSmallDisk) {
  test::HandGrid h(0.0, 0.0, 11, 11);
  const CellsView g = h.view();
  const std::vector<float> ground = flat_unknown(g);
  ViewParams p;
  p.range_m = 0.8;
  p.beam_spacing = false;  // the literal count
  const std::vector<SensorAt> s{{2.75, 2.75, 1.0}};
  std::vector<ViewTerms> out(1);
  view_terms(g, nullptr, ground, s, p, out);
  EXPECT_EQ(out[0].unexplored, 9u);
  EXPECT_EQ(out[0].occluded, 10u);
  EXPECT_NEAR(out[0].A, 0.7045922, 1e-6);
  EXPECT_EQ(out[0].Q, 0.0);
  EXPECT_EQ(out[0].O, 0.0);
}

// beam_spacing by hand: the fan 1 m up steps 0.5 deg, so flat ground d m
// away is reached every (d^2 + 1) * 0.0087266 m radially; a 0.5 m cell (mean
// width 4 * 0.5 / pi = 0.63662 m) counts with min(1, 72.9513 / (d^2 + 1)):
// 1 at 5 m, 0.722290 at 10 m, 0.322793 at 15 m. Only the one cell in
// `explorable` counts; all three of its points are seen (nothing occludes).
TEST(InformationGain, BeamSpacingCountsTheShareOfACellTheBeamsReach) {
  test::HandGrid h(-0.25, -0.25, 41, 1);  // cell centres x = 0, 0.5, ..., 20 on y = 0
  const CellsView g = h.view();
  const std::vector<float> ground = flat_unknown(g);
  const std::vector<SensorAt> s{{0.0, 0.0, 1.0}};
  const double one_cell = 0.25 / (std::numbers::pi * 400.0);  // A of one fully seen cell, (16)
  for (const auto& [x, share] : {std::pair{5.0, 1.0}, {10.0, 0.7222897}, {15.0, 0.3227935}}) {
    std::vector<std::uint8_t> only(g.size(), 0);
    only[h.at(x, 0.0)] = 1;
    ViewParams p;
    p.explorable = only;
    p.beam_spacing = false;
    std::vector<ViewTerms> literal(1), spaced(1);
    view_terms(g, nullptr, ground, s, p, literal);
    p.beam_spacing = true;
    view_terms(g, nullptr, ground, s, p, spaced);
    EXPECT_EQ(literal[0].unexplored, 1u) << x;
    EXPECT_EQ(literal[0].occluded, 0u) << x;
    EXPECT_NEAR(literal[0].A, one_cell, 1e-12) << x;
    EXPECT_NEAR(spaced[0].A / one_cell, share, 1e-6) << x;
    EXPECT_EQ(spaced[0].unexplored, literal[0].unexplored);  // C_se and n_il are still the literal counts
  }
  // A cell whose ground point is not seen counts with two thirds of its
  // share: 0.5 m from a sensor 1 m up, the ground lies 63 deg down, below the fan.
  test::HandGrid near(-0.25, -0.25, 3, 1);
  const CellsView gn = near.view();
  const std::vector<float> ground_n = flat_unknown(gn);
  std::vector<std::uint8_t> only(gn.size(), 0);
  only[near.at(0.5, 0.0)] = 1;
  ViewParams p;
  p.explorable = only;
  p.beam_spacing = true;
  std::vector<ViewTerms> out(1);
  view_terms(gn, nullptr, ground_n, std::vector<SensorAt>{{0.0, 0.0, 1.0}}, p, out);
  EXPECT_EQ(out[0].occluded, 1u);  // the ground point, 63 deg down
  EXPECT_NEAR(out[0].A / one_cell, 2.0 / 3.0, 1e-9);
}

// An unknown cell outside A's mask (outside the area, or a walled-in roof)
// that holds an interest zone is evaluated for O only: its points add
// nothing to C_se, n_il or the beam share (else a roof cell holding a wall's
// zone would keep A above zero; docs/planner.md).
TEST(InformationGain, AZoneOutsideTheMaskCountsForOOnly) {
  test::HandGrid h(-0.25, -0.25, 41, 1);  // cell centres x = 0, 0.5, ..., 20 on y = 0
  h.zone(h.at(10.0, 0.0), WorldZone{10.0f, 0.0f, 0.5f, -1.0f, 0.0f, 0.0f});  // unknown cell, facing the sensor
  const CellsView g = h.view();
  const std::vector<float> ground = flat_unknown(g);
  std::vector<std::uint8_t> only(g.size(), 0);
  only[h.at(5.0, 0.0)] = 1;
  const double one_cell = 0.25 / (std::numbers::pi * 400.0);
  for (const bool spaced : {false, true}) {
    ViewParams p;
    p.explorable = only;
    p.beam_spacing = spaced;
    std::vector<ViewTerms> out(1);
    view_terms(g, nullptr, ground, std::vector<SensorAt>{{0.0, 0.0, 1.0}}, p, out);
    EXPECT_EQ(out[0].unexplored, 1u) << spaced;
    EXPECT_EQ(out[0].occluded, 0u) << spaced;
    EXPECT_NEAR(out[0].A, one_cell, 1e-12) << spaced;  // the 5 m cell, share 1
    EXPECT_GT(out[0].O, 0.99) << spaced;               // the zone is seen head-on
  }
}

// (19)-(22) by hand for one explored cell 10.25 m east: r_e = 10.3017,
// PA_c = 0.0080817 (19), EQ_AP = 0.30934 (20), EL_c = 1/r_e = 0.097071 for up
// normals (21), expected AP 0.30856; current 0.1, so Q = 0.20856 (22).
TEST(QualityGain, HandComputedSingleCell) {
  test::HandGrid h(-1.0, -1.0, 44, 4);
  const std::uint32_t c = h.at(10.25, 0.25);
  h.set(c, -0.01f, 0.01f, 10, 1.0f, 0.0f, 0.1f);
  const CellsView g = h.view();
  ViewParams p;
  p.quality_incidence = false;  // head-on, as the paper
  EXPECT_NEAR(expected_point_area(10.301699, p), 0.0080817, 1e-7);
  EXPECT_NEAR(expected_area_quality(10.301699, p), 0.3093418, 1e-6);
  EXPECT_EQ(expected_area_quality(5.0, p), 1.0);  // PA_c < A_max
  const float up[6] = {0, 0, 0, 0, 0, 10};
  EXPECT_NEAR(expected_incidence_quality(up, 10, 0.0, 0.6, -0.8), 0.8, 1e-7);
  EXPECT_NEAR(cell_quality_gain(g, c, SensorAt{0, 0, 1}, p), 0.2085552, 1e-5);
  // Only positive gains count: a cell already better than a new scan adds nothing.
  h.set(c, -0.01f, 0.01f, 10, 1.0f, 0.0f, 0.9f);
  const CellsView g2 = h.view();
  const std::vector<float> ground = flat_unknown(g2);
  std::vector<ViewTerms> out(1);
  ViewParams far = p;
  far.range_m = 12.0;
  view_terms(g2, nullptr, ground, std::vector<SensorAt>{{0, 0, 1}}, far, out);
  EXPECT_EQ(out[0].Q, 0.0);
}

// quality_incidence by hand: ground 3.25 m east and 1 m below the sensor,
// r_e = 3.409545. Head-on, PA_c = 0.00088527 < A_max and EQ_AP = 1; on the
// surface (cos i = EL_c = 1/r_e = 0.293294 for up normals) PA_c = 0.0030184,
// EQ_AP = 0.828260, expected AP 0.826217: gain 0.726217 against 0.897422
// head-on. Without normals the level-ground cosine |dz|/r_e is the same and
// EL_c = 0: gain 0.725924. At 10.25 m (PA_c 0.083255, EQ_AP 0.030028) a cell
// at AP 0.1 gains nothing, where head-on predicts 0.208555.
TEST(QualityGain, IncidenceDividesThePointAreaByTheCosine) {
  test::HandGrid h(-1.0, -1.0, 44, 4);
  const std::uint32_t c = h.at(3.25, 0.25);
  const std::uint32_t far_c = h.at(10.25, 0.25);
  h.set(c, -0.01f, 0.01f, 10, 1.0f, 0.0f, 0.1f);
  h.set(far_c, -0.01f, 0.01f, 10, 1.0f, 0.0f, 0.1f);
  ViewParams p;
  p.quality_incidence = false;
  const SensorAt s{0, 0, 1};
  EXPECT_NEAR(cell_quality_gain(h.view(), c, s, p), 0.8974222, 1e-5);
  EXPECT_NEAR(expected_point_area(3.409545, 0.293294, p), 0.00088527, 1e-7);  // off: head-on
  p.quality_incidence = true;
  EXPECT_NEAR(expected_point_area(3.409545, 0.293294, p), 0.0030184, 1e-6);
  EXPECT_NEAR(expected_point_area(3.409545, 0.0, p), 0.00088527 / p.min_incidence_cos, 1e-6);
  EXPECT_NEAR(cell_quality_gain(h.view(), c, s, p), 0.7262173, 1e-5);
  EXPECT_NEAR(cell_quality_gain(h.view(), far_c, s, p), -0.0691828, 1e-5);
  // view_terms sums the same gain, and only the positive one.
  const std::vector<float> ground = flat_unknown(h.view());
  std::vector<ViewTerms> out(1);
  p.range_m = 12.0;
  view_terms(h.view(), nullptr, ground, std::vector<SensorAt>{s}, p, out);
  EXPECT_NEAR(out[0].Q, 0.7262173, 1e-5);
  EXPECT_EQ(out[0].visible, 1u);
  // No normals: the ground is taken as level.
  h.n_normal[c] = 0;
  h.nn_zz[c] = 0.0f;
  EXPECT_NEAR(cell_quality_gain(h.view(), c, s, p), 0.7259240, 1e-5);
}

// (11) by hand: two zones 5.25 m east, one facing the sensor (|cos| 0.998868),
// one edge-on (|cos| 0.047565): O = 1.046433.
TEST(InterestZones, HandComputed) {
  test::HandGrid h(-1.0, -1.0, 16, 4);
  const std::uint32_t c = h.at(5.25, 0.25);
  h.ground(c, 0.0f, 1.0f);
  h.zone(c, WorldZone{5.25f, 0.25f, 1.0f, -1.0f, 0.0f, 0.0f});
  h.zone(c, WorldZone{5.25f, 0.25f, 1.0f, 0.0f, 1.0f, 0.0f});
  const CellsView g = h.view();
  const std::vector<float> ground = flat_unknown(g);
  std::vector<ViewTerms> out(1);
  ViewParams p;
  p.range_m = 6.0;
  view_terms(g, nullptr, ground, std::vector<SensorAt>{{0, 0, 1}}, p, out);
  EXPECT_NEAR(out[0].O, 1.0464333, 1e-5);
  EXPECT_EQ(out[0].visible, 1u);
}

// A wall of tall cells occludes what lies behind it from a candidate on one
// side and not from one on the other (Embree, rtcOccluded1M).
TEST(Occlusion, WallHidesTheFarSideOnly) {
  test::HandGrid h(0.0, 0.0, 80, 40);  // 40 m x 20 m
  for (std::uint32_t c = 0; c < h.geo.size(); ++c) {
    const double x = h.geo.centre_x(c);
    if (x > 16.0 && x < 18.0) continue;  // an unexplored strip just east of the wall
    if (x > 15.0 && x < 15.5)
      h.wall(c, 3.0f);  // the wall, all along y
    else
      h.ground(c, 0.0f, 0.2f);
  }
  const std::uint32_t zone_cell = h.at(16.25, 10.25);  // in the strip, against the wall
  h.set(zone_cell, 0.0f, 0.5f, 10, 1.0f, 0.0f, 0.2f);  // explored, low quality, with a zone
  h.zone(zone_cell, WorldZone{16.25f, 10.25f, 0.3f, 1.0f, 0.0f, 0.0f});
  const CellsView g = h.view();
  test::ColumnScene scene(g);
  ASSERT_GT(scene.triangles, 0u);
  const std::vector<float> ground = flat_unknown(g);
  const std::vector<SensorAt> s{{12.25, 10.25, 1.0}, {21.25, 10.25, 1.0}};  // west, east of the wall
  std::vector<ViewTerms> out(2);
  view_terms(g, scene.scene, ground, s, ViewParams{}, out);
  const ViewTerms& west = out[0];
  const ViewTerms& east = out[1];
  EXPECT_EQ(west.unexplored, east.unexplored);
  EXPECT_GT(west.rays, 0u);
  // From the west every ground point of the strip is behind the wall; from the east none is
  // (the fan's blind cone hides nothing there: the strip is > 3 m away).
  const std::uint32_t strip_cells = west.unexplored;
  EXPECT_GE(west.occluded, strip_cells);
  EXPECT_EQ(east.occluded, 0u);
  EXPECT_LT(west.A, east.A);
  EXPECT_EQ(west.O, 0.0);  // the zone cell is behind the wall
  EXPECT_GT(east.O, 0.9);
  // Same candidates without the wall: nothing is occluded from either side.
  std::vector<ViewTerms> open(2);
  view_terms(g, nullptr, ground, s, ViewParams{}, open);
  EXPECT_EQ(open[0].occluded, 0u);
  EXPECT_GT(open[0].A, west.A);
}

}  // namespace
}  // namespace vantage::planning
