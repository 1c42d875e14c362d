// Every column of two information grids, bit for bit.
#pragma once

#include <gtest/gtest.h>

#include <cstring>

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
  EXPECT_TRUE(same_bits(a.n_normal, b.n_normal));
  EXPECT_TRUE(same_bits(a.nn_xx, b.nn_xx));
  EXPECT_TRUE(same_bits(a.nn_xy, b.nn_xy));
  EXPECT_TRUE(same_bits(a.nn_xz, b.nn_xz));
  EXPECT_TRUE(same_bits(a.nn_yy, b.nn_yy));
  EXPECT_TRUE(same_bits(a.nn_yz, b.nn_yz));
  EXPECT_TRUE(same_bits(a.nn_zz, b.nn_zz));
  EXPECT_TRUE(same_bits(a.nav, b.nav));
  EXPECT_TRUE(same_bits(a.zone_begin, b.zone_begin));
  ASSERT_EQ(a.zones.size(), b.zones.size());
  for (std::size_t i = 0; i < a.zones.size(); ++i) {
    const planning::WorldZone &p = a.zones[i], &q = b.zones[i];
    const float pv[6] = {p.cx, p.cy, p.cz, p.nx, p.ny, p.nz}, qv[6] = {q.cx, q.cy, q.cz, q.nx, q.ny, q.nz};
    EXPECT_EQ(std::memcmp(pv, qv, sizeof pv), 0) << "zone " << i;
  }
}

}  // namespace vantage::test
