// The mesh of an organized scan, addressed through the grid. Quad (r, c) joins
// points (r, c), (r, c+1), (r+1, c), (r+1, c+1) and holds two triangle slots:
//   slot 0: (r, c) (r, c+1) (r+1, c)        slot 1: (r, c+1) (r+1, c+1) (r+1, c)
// A slot stores the index of its triangle in the TrianglesView, or no_triangle
// when a corner had no valid return. Every per-point kernel gathers from its
// grid neighbourhood through this map, so none of them scatters or needs atomics.
//
// When the profiles close a full turn (and there are at least 3), quad row
// rows-1 joins the last profile to the first. The map stores quad rows -1 ..
// rows-1 (rows + 1 of them): row -1 is a copy of row rows-1 on a closed turn,
// and both are empty on an open one, so a lookup needs no test of the row.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>

#include "kernels/core/scan_view.hpp"

namespace vantage::analysis {

inline constexpr std::uint32_t no_triangle = std::numeric_limits<std::uint32_t>::max();

// The last profile is joined to the first only for a full turn of 3 or more.
inline bool closes_turn(std::uint32_t rows, bool full_turn) { return full_turn && rows >= 3; }

// Quad rows that hold triangles: rows - 1, or rows when the turn is closed.
inline std::uint32_t quad_rows(std::uint32_t rows, bool full_turn) {
  if (rows < 2) return 0;
  return closes_turn(rows, full_turn) ? rows : rows - 1;
}

// Entries of the slot map: 2 slots per quad, quad rows -1 .. rows-1.
inline std::size_t quad_slot_count(std::uint32_t rows, std::uint32_t cols) {
  return rows > 0 && cols > 1 ? 2 * (static_cast<std::size_t>(rows) + 1) * (cols - 1) : 0;
}

// Index in the slot map of slot k of quad (r, c), r in -1 .. rows-1.
inline std::size_t slot_index(std::int64_t r, std::int64_t c, std::uint32_t cols, int k) {
  return 2 * (static_cast<std::size_t>(r + 1) * (cols - 1) + static_cast<std::size_t>(c)) + static_cast<std::size_t>(k);
}

struct GridMeshView {
  std::uint32_t rows = 0;
  std::uint32_t cols = 0;
  std::span<const std::uint32_t> slot_triangle;  // quad_slot_count(rows, cols) entries

  // Triangle index in slot k of quad (r, c), r in -1 .. rows-1 (the quads
  // around a point); no_triangle outside the grid.
  std::uint32_t at(std::int64_t r, std::int64_t c, int k) const {
    if (c < 0 || c + 1 >= cols) return no_triangle;
    return slot_triangle[slot_index(r, c, cols, k)];
  }
  // Profile r (-1 .. rows) of a neighbour reached through a kept triangle,
  // wrapped into 0 .. rows-1 (only a closed turn has such triangles).
  std::size_t row(std::int64_t r) const {
    if (r < 0) return static_cast<std::size_t>(r + rows);
    if (r >= static_cast<std::int64_t>(rows)) return static_cast<std::size_t>(r - rows);
    return static_cast<std::size_t>(r);
  }
};

inline bool is_kept(const TrianglesView& tri, std::uint32_t t) { return t != no_triangle && tri.kept[t] != 0; }

// Calls f(t) for each kept triangle that has point (r, c) as a corner (at most 6).
template <class F>
void for_each_kept_triangle(const GridMeshView& mesh, const TrianglesView& tri, std::int64_t r, std::int64_t c, F&& f) {
  const std::uint32_t around[6] = {mesh.at(r, c, 0),     mesh.at(r, c - 1, 0), mesh.at(r, c - 1, 1),
                                   mesh.at(r - 1, c, 0), mesh.at(r - 1, c, 1), mesh.at(r - 1, c - 1, 1)};
  for (std::uint32_t t : around)
    if (is_kept(tri, t)) f(t);
}

// Calls f(index) once for each mesh neighbour of point (r, c): a point joined to it
// by an edge of at least one kept triangle (the set gamma(p) of (3) and (6)).
template <class F>
void for_each_neighbour(const GridMeshView& mesh, const TrianglesView& tri, std::int64_t r, std::int64_t c, F&& f) {
  struct Edge {
    int dr, dc;                      // neighbour offset
    int qr0, qc0, k0, qr1, qc1, k1;  // the two triangle slots that can hold the edge
  };
  static constexpr Edge edges[6] = {{0, 1, 0, 0, 0, -1, 0, 1},   {0, -1, 0, -1, 0, -1, -1, 1},
                                    {1, 0, 0, 0, 0, 0, -1, 1},   {-1, 0, -1, 0, 0, -1, -1, 1},
                                    {1, -1, 0, -1, 0, 0, -1, 1}, {-1, 1, -1, 0, 0, -1, 0, 1}};
  for (const Edge& e : edges) {
    if (is_kept(tri, mesh.at(r + e.qr0, c + e.qc0, e.k0)) || is_kept(tri, mesh.at(r + e.qr1, c + e.qc1, e.k1))) {
      f(mesh.row(r + e.dr) * mesh.cols + static_cast<std::size_t>(c + e.dc));
    }
  }
}

// Mean of values over the mesh neighbours of (r, c); 0 when it has none ((3), (6)).
inline float neighbour_mean(const GridMeshView& mesh, const TrianglesView& tri, std::span<const float> values,
                            std::int64_t r, std::int64_t c) {
  float sum = 0.0f;
  int n = 0;
  for_each_neighbour(mesh, tri, r, c, [&](std::size_t j) {
    sum += values[j];
    ++n;
  });
  return n > 0 ? sum / static_cast<float>(n) : 0.0f;
}

}  // namespace vantage::analysis
