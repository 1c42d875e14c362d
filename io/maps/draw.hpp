// Overlays for map images (trajectory, numbered scan positions): nearest-pixel
// upscaling, clipped lines and discs, and a 3x5-pixel digit font. Pixel
// coordinates: x right, y down, (0, 0) the centre of the top-left pixel.
#pragma once

#include <cstdint>
#include <string_view>

#include "io/maps/image.hpp"

namespace vantage::io {

// World (x east, y north) -> pixel coordinates of a north-up grid image drawn
// at `scale` pixels per cell (row 0 of the grid is the south, bottom, row).
struct GridPixels {
  double origin_x = 0.0;  // west edge, metres
  double origin_y = 0.0;  // south edge, metres
  double cell_m = 0.5;
  std::uint32_t rows = 0;
  std::uint32_t scale = 1;
  double px(double x) const { return (x - origin_x) / cell_m * scale - 0.5; }
  double py(double y) const { return (rows - (y - origin_y) / cell_m) * scale - 0.5; }
};

// Each pixel becomes a k x k block (k >= 1).
RgbImage upscale(const RgbImage& image, std::uint32_t k);

// Everything is clipped to the image; non-finite coordinates draw nothing.
void draw_line(RgbImage& image, double x0, double y0, double x1, double y1, Rgb colour, double width = 1.0);
void fill_disc(RgbImage& image, double cx, double cy, double radius, Rgb colour);
// Digits 0-9 (other characters leave a gap), each 3x5 cells of `scale` pixels,
// one cell apart; (x, y) is the top-left pixel of the first digit.
void draw_digits(RgbImage& image, int x, int y, std::string_view text, Rgb colour, int scale = 1);

}  // namespace vantage::io
