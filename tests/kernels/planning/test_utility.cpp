#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "hand_grid.hpp"
#include "kernels/planning/candidates.hpp"
#include "kernels/planning/frontier.hpp"
#include "kernels/planning/utility.hpp"

namespace vantage::planning {
namespace {

TEST(Normalise, AffineIntoFloorAndOneOverReachable) {
  const std::vector<double> raw{0.0, 2.0, 4.0, 9.0};
  const std::vector<std::uint8_t> use{1, 1, 1, 0};  // the 9 is unreachable: ignored
  std::vector<double> out(4);
  normalise_terms(raw, use, 0.001, out);
  EXPECT_DOUBLE_EQ(out[0], 0.001);
  EXPECT_NEAR(out[1], 0.5005, 1e-12);
  EXPECT_DOUBLE_EQ(out[2], 1.0);
  EXPECT_DOUBLE_EQ(out[3], 0.001);
  std::vector<double> zeros{0.0, 0.0};
  std::vector<std::uint8_t> both{1, 1};
  std::vector<double> z(2);
  normalise_terms(zeros, both, 0.01, z);
  EXPECT_DOUBLE_EQ(z[0], 0.01);  // an empty term is neutral, never zero
}

// (1) as read in docs/decisions.md, by hand with Table II Exp. II weights.
TEST(Utility, GeometricAndAdditiveByHand) {
  UtilityParams p;  // 0.65 0.25 0.10 0.09
  // 1^0.65 * 0.5^0.25 * 0.25^0.1 / 4^0.09 = 0.646176
  EXPECT_NEAR(utility(1.0, 0.5, 0.25, 4.0, p), 0.6461764, 1e-6);
  EXPECT_DOUBLE_EQ(utility(1.0, 0.5, 0.25, 0.3, p), utility(1.0, 0.5, 0.25, 1.0, p));  // C >= 1
  p.form = UtilityForm::additive;
  // (0.65 + 0.25*0.5 + 0.1*0.25) / (1 + 0.09*4) = 0.588235
  EXPECT_NEAR(utility(1.0, 0.5, 0.25, 4.0, p), 0.5882353, 1e-6);
}

// The literal product would make the weights factor out; the reading lets them pick.
TEST(Utility, WeightsChangeTheWinner) {
  // Two targets: a has more gain, b more quality.
  const double Aa = 1.0, Qa = 0.2, Ab = 0.3, Qb = 1.0, O = 0.5, C = 5.0;
  UtilityParams gain{0.9, 0.1, 0.1, 0.09};
  UtilityParams quality{0.1, 0.9, 0.1, 0.09};
  EXPECT_GT(utility(Aa, Qa, O, C, gain), utility(Ab, Qb, O, C, gain));
  EXPECT_LT(utility(Aa, Qa, O, C, quality), utility(Ab, Qb, O, C, quality));
  // The literal (1): w_A A w_Q Q w_O O / (w_C C) ranks them the same under both weightings.
  auto literal = [](double A, double Q, double o, double c, const UtilityParams& w) {
    return (w.w_A * A) * (w.w_Q * Q) * (w.w_O * o) / (w.w_C * c);
  };
  EXPECT_EQ(literal(Aa, Qa, O, C, gain) > literal(Ab, Qb, O, C, gain),
            literal(Aa, Qa, O, C, quality) > literal(Ab, Qb, O, C, quality));
}

TEST(Argmax, SkipsUnusableAndBreaksTiesLow) {
  const std::vector<double> v{0.5, 0.9, 0.9, 2.0};
  const std::vector<std::uint8_t> use{1, 1, 1, 0};
  EXPECT_EQ(argmax(v, use), 1);
  const std::vector<std::uint8_t> none{0, 0, 0, 0};
  EXPECT_EQ(argmax(v, none), -1);
}

TEST(Candidates, SeededUniformInNavigableCells) {
  test::HandGrid h(-20.0, -20.0, 80, 80);
  for (std::uint32_t c = 0; c < h.geo.size(); ++c)
    if (h.geo.centre_x(c) > 0.0)
      h.ground(c);  // east half drivable
    else if (h.geo.centre_y(c) > 0.0)
      h.wall(c, 2.0f);  // north-west obstacles
  const CellsView g = h.view();
  CandidateParams p;
  std::vector<Candidate> a, b, c;
  sample_candidates(g, 0.0, 0.0, 42, 0, p, a);
  sample_candidates(g, 0.0, 0.0, 42, 0, p, b);
  sample_candidates(g, 0.0, 0.0, 43, 0, p, c);
  ASSERT_EQ(a.size(), 300u);
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].x, b[i].x);
    EXPECT_GT(g.nav[a[i].cell], 0.6f);
    const double r = std::hypot(a[i].x, a[i].y);
    EXPECT_LE(r, 15.0);
    EXPECT_GE(r, 1.0);
  }
  EXPECT_NE(a[0].x, c[0].x);
  // Uniform over the half disk: about as many north as south of the robot.
  int north = 0;
  for (const auto& k : a) north += k.y > 0 ? 1 : 0;
  EXPECT_GT(north, 110);
  EXPECT_LT(north, 190);
}

TEST(Frontier, IgnoresSmallHolesFindsTheEdgeOfUnknownSpace) {
  test::HandGrid h(0.0, 0.0, 40, 20);
  for (std::uint32_t c = 0; c < h.geo.size(); ++c)
    if (h.geo.centre_x(c) < 15.0) h.ground(c);  // known west of x = 15, unknown east
  // A 2 x 2 hole (the blind cone under an old scan position) is no frontier.
  for (const double x : {5.25, 5.75})
    for (const double y : {5.25, 5.75}) {
      h.count[h.at(x, y)] = 0;
      h.nav[h.at(x, y)] = 0.0f;
    }
  const CellsView g = h.view();
  std::vector<std::uint32_t> f;
  frontier_cells(g, 0, 0, 40, 20, FrontierParams{}, f);
  ASSERT_EQ(f.size(), 20u);  // one column of 20 cells along x = 14.75
  for (const std::uint32_t c : f) EXPECT_NEAR(g.geometry.centre_x(c), 14.75, 1e-9);
}

TEST(Frontier, TheRobotsOwnBlindDiskIsNoFrontier) {
  // A robot parked on the frontier leaves the disk under its sensor
  // unknown (the fan is blind within ~1 m), joined to the unknown space it
  // faces. Without the blind disk, the cells around the robot are the nearest
  // frontier, so it creeps 1 m per scan along its own shadow.
  test::HandGrid h(0.0, 0.0, 40, 20);
  for (std::uint32_t c = 0; c < h.geo.size(); ++c)
    if (h.geo.centre_x(c) < 15.0) h.ground(c);  // known west of x = 15, unknown east
  const double rx = 14.25, ry = 5.25;           // the robot, 0.75 m from the edge
  for (std::uint32_t c = 0; c < h.geo.size(); ++c)
    if (std::hypot(h.geo.centre_x(c) - rx, h.geo.centre_y(c) - ry) <= 1.3) {
      h.count[c] = 0;
      h.nav[c] = 0.0f;
    }
  const CellsView g = h.view();
  auto west_of_edge = [&](const std::vector<std::uint32_t>& f) {
    std::size_t n = 0;
    for (const std::uint32_t c : f) n += g.geometry.centre_x(c) < 14.0 ? 1 : 0;
    return n;
  };
  std::vector<std::uint32_t> f;
  frontier_cells(g, 0, 0, 40, 20, FrontierParams{}, f);
  EXPECT_GT(west_of_edge(f), 0u);  // without the disk: the ring around the robot
  FrontierParams p;
  p.robot_x = rx, p.robot_y = ry, p.blind_radius_m = 1.35;
  frontier_cells(g, 0, 0, 40, 20, p, f);
  EXPECT_EQ(west_of_edge(f), 0u);
  for (const std::uint32_t c : f) EXPECT_NEAR(g.geometry.centre_x(c), 14.75, 1e-9) << c;
  EXPECT_GE(f.size(), 14u);  // the edge column, minus the cells inside the disk
}

}  // namespace
}  // namespace vantage::planning
