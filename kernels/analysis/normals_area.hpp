// Step 4a (paper 3.2): per-point normal and area from the kept triangles.
//   normal: the area-weighted mean of the unit normals of the point's kept
//           triangles (the sum of their cross products), each turned to face the
//           sensor at the origin, normalised; zero when it has no kept triangle.
//   area:   P_Ar = sum over its kept triangles of one third of their area (8).
#pragma once

#include <span>

#include "kernels/analysis/grid_mesh.hpp"
#include "kernels/analysis/triangulate.hpp"
#include "kernels/core/scan_view.hpp"

namespace vantage::analysis {

struct NormalSpans {
  std::span<float> nx, ny, nz;
};

// faces: the sensor-facing cross products triangulate() wrote.
void normals_and_area(const PointsView& points, const TrianglesView& triangles, const FacesView& faces,
                      const GridMeshView& mesh, const NormalSpans& normals, std::span<float> area);

}  // namespace vantage::analysis
