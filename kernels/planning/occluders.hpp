// The occluder geometry of 3.3.3: every explored cell is a solid column from
// its h_min to its h_max. Built per tile of cells so a scene can be updated
// where scans touched it; rays are cast against it with Embree (view_terms).
#pragma once

#include <cstdint>
#include <vector>

#include "kernels/planning/cells.hpp"

namespace vantage::planning {

struct ColumnMesh {
  std::vector<float> xyz;              // 3 floats per vertex, world frame
  std::vector<std::uint32_t> indices;  // 3 per triangle
  std::size_t triangles() const { return indices.size() / 3; }
};

// Columns of the explored cells in [col0, col1) x [row0, row1): the top and
// bottom faces, and the parts of each side face outside the neighbouring
// column (faces inside the union of the columns cannot change an occlusion
// answer). The surface closes the union, so a ray is stopped exactly when it
// enters a column.
void column_mesh(const CellsView& grid, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1, std::uint32_t row1,
                 ColumnMesh& out);

}  // namespace vantage::planning
