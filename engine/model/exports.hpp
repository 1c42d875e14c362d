// What the engine exports for its host: the merged model and the maps over the
// information grid, as plain data a controller can use directly or hand to
// the outputs library (io/outputs) to write model.ply and the map files.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace vantage {

// The registered model: every valid point that a kept triangle uses, in the
// world frame (x east, y north, z up, metres), with its normal, its quality
// AP (10) and the id of the scan it came from.
struct ModelMesh {
  std::vector<float> x, y, z, nx, ny, nz, quality;
  std::vector<std::uint32_t> scan;
  std::vector<std::array<std::uint32_t, 3>> faces;  // indices into the vertex arrays
  std::size_t vertices() const { return x.size(); }
};

// One value per cell of the information grid, NaN where the cell is unknown.
// Cell (col, row) covers [origin_x_m + col cell_m, + cell_m) x [origin_y_m +
// row cell_m, + cell_m): row 0 is the south row, column 0 the west column.
struct GridMap {
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;
  double cell_m = 0.5;
  std::uint32_t cols = 0;
  std::uint32_t rows = 0;
  std::vector<float> value;  // rows * cols, row-major
};

}  // namespace vantage
