// An organized scan's points as structure-of-arrays: one aligned array per
// attribute, no per-point objects. Point r*cols + c is beam c of profile r.
#pragma once

#include <cstdint>

#include "engine/model/aligned.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage {

struct PointBuffer {
  std::uint32_t rows = 0;
  std::uint32_t cols = 0;
  // Sensor frame, metres.
  AlignedVector<float> x, y, z;
  AlignedVector<float> range;  // metres; 0 where not valid
  AlignedVector<std::uint8_t> flags;
  // Filled by the analysis stage; empty until then.
  AlignedVector<float> nx, ny, nz;
  AlignedVector<float> area;      // P_Ar (8), m^2
  AlignedVector<float> ground;    // F (4)
  AlignedVector<float> obstacle;  // B (7)
  AlignedVector<float> quality;   // AP (10)
  // Simulator ground truth (surface_label.hpp); empty for real data.
  AlignedVector<std::uint16_t> label;

  std::size_t size() const { return static_cast<std::size_t>(rows) * cols; }

  // Sizes the geometry arrays (x y z range flags) for rows x cols, zeroed.
  void resize(std::uint32_t new_rows, std::uint32_t new_cols) {
    rows = new_rows;
    cols = new_cols;
    const std::size_t n = size();
    x.assign(n, 0.0f);
    y.assign(n, 0.0f);
    z.assign(n, 0.0f);
    range.assign(n, 0.0f);
    flags.assign(n, 0);
  }

  // Sizes the analysis arrays (normals, area, F, B, AP), zeroed.
  void resize_analysis() {
    const std::size_t n = size();
    for (auto* a : {&nx, &ny, &nz, &area, &ground, &obstacle, &quality}) a->assign(n, 0.0f);
  }

  bool has_analysis() const { return quality.size() == size() && size() > 0; }

  PointsView view() const { return PointsView{rows, cols, x, y, z, range, flags}; }
  NormalsView normals() const { return NormalsView{nx, ny, nz}; }
};

struct TriangleBuffer {
  AlignedVector<std::uint32_t> a, b, c;
  AlignedVector<std::uint8_t> kept;  // 1 kept, 0 discarded by the shape test

  std::size_t size() const { return a.size(); }
  void clear() {
    a.clear();
    b.clear();
    c.clear();
    kept.clear();
  }
  TrianglesView view() const { return TrianglesView{a, b, c, kept}; }
};

// Interest zones (paper 3.3.1): one per discarded triangle, its centre and unit
// normal in the scan's sensor frame, and the triangle it came from.
struct InterestZoneBuffer {
  AlignedVector<float> cx, cy, cz;
  AlignedVector<float> nx, ny, nz;
  AlignedVector<std::uint32_t> triangle;

  std::size_t size() const { return cx.size(); }
  void resize(std::size_t n) {
    for (auto* a : {&cx, &cy, &cz, &nx, &ny, &nz}) a->assign(n, 0.0f);
    triangle.assign(n, 0);
  }
};

}  // namespace vantage
