// Bit-for-bit equality of two contiguous ranges (std::vector, std::span,
// aligned buffers): the determinism tests compare results this way.
#pragma once

#include <cstring>

namespace vantage::test {

template <class A, class B>
bool same_bits(const A& a, const B& b) {
  static_assert(sizeof(*a.data()) == sizeof(*b.data()), "ranges of different element types");
  return a.size() == b.size() && (a.size() == 0 || std::memcmp(a.data(), b.data(), a.size() * sizeof(*a.data())) == 0);
}

}  // namespace vantage::test
