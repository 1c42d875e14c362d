// Every column of two information grids, bit for bit.
#pragma once

#include <gtest/gtest.h>

#include "engine/grid/information_grid.hpp"
#include "tests/support/bits.hpp"

namespace vantage::test {

inline void expect_identical_grids(const InformationGrid& x, const InformationGrid& y) {
  const planning::CellsView a = x.view(), b = y.view();
  EXPECT_TRUE(same_bits(a.count, b.count));
  EXPECT_TRUE(same_bits(a.h_min, b.h_min));
  EXPECT_TRUE(same_bits(a.h_max, b.h_max));
  EXPECT_TRUE(same_bits(a.n_pf, b.n_pf));
  EXPECT_TRUE(same_bits(a.sum_f, b.sum_f));
  EXPECT_TRUE(same_bits(a.n_po, b.n_po));
  EXPECT_TRUE(same_bits(a.sum_b, b.sum_b));
  EXPECT_TRUE(same_bits(a.sum_ap, b.sum_ap));
  EXPECT_TRUE(same_bits(a.sum_z, b.sum_z));
  EXPECT_TRUE(same_bits(a.nn_zz, b.nn_zz));
  EXPECT_TRUE(same_bits(a.nav, b.nav));
  EXPECT_TRUE(same_bits(a.zone_begin, b.zone_begin));
  ASSERT_EQ(a.zones.size(), b.zones.size());
  for (std::size_t i = 0; i < a.zones.size(); ++i) EXPECT_EQ(a.zones[i].cx, b.zones[i].cx);
}

}  // namespace vantage::test
