// The exploration's map figures (quality.png, navmap.png): a grid coloured by
// the cool-warm ramp (colder = better), upscaled, with the driven path and the
// numbered scan positions drawn on top. North up.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "io/maps/colour_map.hpp"
#include "io/maps/image.hpp"
#include "kernels/core/grid_geometry.hpp"

namespace vantage::io {

struct MapFigureStyle {
  std::uint32_t scale = 4;     // pixels per cell
  double lo = 0.0, hi = 1.0;   // value range of the ramp (lo warm, hi cool)
  Rgb unknown = {48, 48, 48};  // NaN cells (unexplored)
  Rgb path = {20, 20, 20};
  double path_width_px = 2.0;
  Rgb scan = {255, 255, 255};  // disc at each scan position
  Rgb scan_label = {0, 0, 0};
  int first_number = 1;  // label of the first scan
};

// values: one per cell of `grid` (row 0 south, column 0 west; NaN = unknown);
// path and scans: world (x, y) in metres.
// Throws MapError when values do not match the grid.
RgbImage map_figure(std::span<const float> values, const GridGeometry& grid,
                    std::span<const std::array<double, 2>> path, std::span<const std::array<double, 2>> scans,
                    const MapFigureStyle& style = {});

}  // namespace vantage::io
