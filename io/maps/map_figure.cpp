#include "io/maps/map_figure.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "io/maps/draw.hpp"

namespace vantage::io {

RgbImage map_figure(std::span<const float> values, const GridGeometry& grid,
                    std::span<const std::array<double, 2>> path, std::span<const std::array<double, 2>> scans,
                    const MapFigureStyle& style) {
  if (style.scale == 0) throw MapError("map_figure: scale 0");
  if (!(grid.cell_m > 0)) throw MapError("map_figure: cell_m must be > 0");
  RgbImage img = upscale(colourize_grid(values, grid.cols, grid.rows, style.lo, style.hi, style.unknown), style.scale);
  const GridPixels gp{grid.origin_x, grid.origin_y, grid.cell_m, grid.rows, style.scale};
  for (std::size_t i = 1; i < path.size(); ++i) {
    draw_line(img, gp.px(path[i - 1][0]), gp.py(path[i - 1][1]), gp.px(path[i][0]), gp.py(path[i][1]), style.path,
              style.path_width_px);
  }
  // Disc and label sized so a two-digit number fits inside the disc.
  const int digit_scale = std::max(1, static_cast<int>(style.scale) / 3);
  for (std::size_t i = 0; i < scans.size(); ++i) {
    const double cx = gp.px(scans[i][0]), cy = gp.py(scans[i][1]);
    const std::string label = std::to_string(style.first_number + static_cast<int>(i));
    const double width = (4.0 * static_cast<double>(label.size()) - 1.0) * digit_scale;
    fill_disc(img, cx, cy, 0.5 * width + 3.0 * digit_scale, style.scan);
    // Centred: the label's pixels span [left, left + width - 1] around cx.
    draw_digits(img, static_cast<int>(std::lround(cx - 0.5 * (width - 1.0))),
                static_cast<int>(std::lround(cy - 0.5 * (5.0 * digit_scale - 1.0))), label, style.scan_label,
                digit_scale);
  }
  return img;
}

}  // namespace vantage::io
