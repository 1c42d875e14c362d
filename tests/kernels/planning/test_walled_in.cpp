#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "hand_grid.hpp"
#include "kernels/planning/walled_in.hpp"

namespace vantage::planning {
namespace {

// Ground on a 20 m x 20 m grid around a building of 5 m x 5 m (cells 10-19
// in both directions): its outer ring of cells holds the walls, the 8 x 8
// cells inside (the roof) are unknown.
struct Block {
  test::HandGrid g{0.0, 0.0, 40, 40};
  explicit Block(float wall_height) {
    for (std::uint32_t r = 0; r < 40; ++r)
      for (std::uint32_t c = 0; c < 40; ++c) {
        const std::uint32_t cell = r * 40 + c;
        const bool in = c >= 10 && c <= 19 && r >= 10 && r <= 19;
        const bool ring = in && (c == 10 || c == 19 || r == 10 || r == 19);
        if (!in) g.ground(cell);
        if (ring) g.wall(cell, wall_height);
      }
  }
  std::vector<std::uint8_t> walled(const WalledInParams& p = {}) {
    std::vector<std::uint8_t> out(g.geo.size(), 7);
    walled_in_cells(g.view(), p, out);
    return out;
  }
  static bool roof(std::uint32_t cell) {
    const std::uint32_t c = cell % 40, r = cell / 40;
    return c >= 11 && c <= 18 && r >= 11 && r <= 18;
  }
};

// The 64 roof cells and nothing else; walls lower than sensor + margin wall nothing in.
TEST(WalledIn, TheRoofInsideTallWallsAndNothingElse) {
  Block tall(6.0f);
  const std::vector<std::uint8_t> w = tall.walled();
  int n = 0;
  for (std::uint32_t c = 0; c < w.size(); ++c) {
    EXPECT_EQ(w[c], Block::roof(c) ? 1 : 0) << c;
    n += w[c];
  }
  EXPECT_EQ(n, 64);
  Block low(1.0f);  // a 1 m wall: the sensor at 1 m sees over it downwards
  for (const std::uint8_t v : low.walled()) EXPECT_EQ(v, 0);
}

// A wall not yet explored (the east side unknown, the ground beyond it
// explored) opens the roof: from the east a walk meets ground first.
TEST(WalledIn, AnUnexploredWallOpensTheRoof) {
  Block b(6.0f);
  for (std::uint32_t r = 10; r <= 19; ++r) {
    const std::uint32_t cell = r * 40 + 19;
    b.g.count[cell] = 0;
    b.g.h_min[cell] = b.g.h_max[cell] = 0.0f;
  }
  for (const std::uint8_t v : b.walled()) EXPECT_EQ(v, 0);
}

// An explored ground cell inside (a courtyard): the cells that see it along
// a row, column or diagonal are open, the others stay walled in.
TEST(WalledIn, ACourtyardCellOpensTheCellsInLineWithIt) {
  Block b(6.0f);
  const std::uint32_t yard = 14 * 40 + 14;
  b.g.ground(yard);
  const std::vector<std::uint8_t> w = b.walled();
  EXPECT_EQ(w[yard], 0);
  EXPECT_EQ(w[14 * 40 + 11], 0);  // same row
  EXPECT_EQ(w[11 * 40 + 14], 0);  // same column
  EXPECT_EQ(w[11 * 40 + 11], 0);  // same diagonal
  EXPECT_EQ(w[11 * 40 + 12], 1);  // none of them
  EXPECT_EQ(w[18 * 40 + 13], 1);
}

// Walls farther than reach_m along some direction do not count. Within 1 m
// no roof cell has walls on all eight sides; within 3.6 m the centre cell
// (14, 14) has (at most 5 steps: 2.5 m along a row, 3.54 m on a diagonal),
// the corner cell (11, 11) not (the far corner 8 diagonal steps, 5.66 m, off).
TEST(WalledIn, WallsBeyondTheReachDoNotCount) {
  Block b(6.0f);
  WalledInParams near;
  near.reach_m = 1.0;
  for (const std::uint8_t v : b.walled(near)) EXPECT_EQ(v, 0);
  WalledInParams mid;
  mid.reach_m = 3.6;
  const std::vector<std::uint8_t> w = b.walled(mid);
  EXPECT_EQ(w[14 * 40 + 14], 1);
  EXPECT_EQ(w[11 * 40 + 11], 0);
  std::vector<std::uint8_t> wrong(3);
  EXPECT_THROW(walled_in_cells(b.g.view(), {}, wrong), std::invalid_argument);
}

}  // namespace
}  // namespace vantage::planning
