#include "io/maps/draw.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace vantage::io {
namespace {

// Rows of each digit, top to bottom, 3 bits each (bit 2 = left column).
constexpr std::uint8_t kDigits[10][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7},
                                         {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1},
                                         {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7}};

void put(RgbImage& image, long x, long y, Rgb c) {
  if (x >= 0 && y >= 0 && x < static_cast<long>(image.width) && y < static_cast<long>(image.height)) {
    image.set(static_cast<std::uint32_t>(x), static_cast<std::uint32_t>(y), c);
  }
}

// Squared distance from p to the segment a-b.
double segment_dist2(double px, double py, double ax, double ay, double bx, double by) {
  const double dx = bx - ax, dy = by - ay;
  const double len2 = dx * dx + dy * dy;
  const double t = len2 > 0 ? std::clamp(((px - ax) * dx + (py - ay) * dy) / len2, 0.0, 1.0) : 0.0;
  const double ex = ax + t * dx - px, ey = ay + t * dy - py;
  return ex * ex + ey * ey;
}

}  // namespace

RgbImage upscale(const RgbImage& image, std::uint32_t k) {
  if (k == 0) throw MapError("upscale: factor 0");
  RgbImage out(image.width * k, image.height * k);
  for (std::uint32_t y = 0; y < out.height; ++y) {
    for (std::uint32_t x = 0; x < out.width; ++x) out.set(x, y, image.at(x / k, y / k));
  }
  return out;
}

void draw_line(RgbImage& image, double x0, double y0, double x1, double y1, Rgb colour, double width) {
  if (!std::isfinite(x0) || !std::isfinite(y0) || !std::isfinite(x1) || !std::isfinite(y1) || !(width > 0)) return;
  const double r = 0.5 * std::max(width, 1.0);
  // Only the pixels of the segment's bounding box, clipped to the image.
  const long xa = std::max(0L, static_cast<long>(std::floor(std::min(x0, x1) - r)));
  const long xb = std::min(static_cast<long>(image.width) - 1, static_cast<long>(std::ceil(std::max(x0, x1) + r)));
  const long ya = std::max(0L, static_cast<long>(std::floor(std::min(y0, y1) - r)));
  const long yb = std::min(static_cast<long>(image.height) - 1, static_cast<long>(std::ceil(std::max(y0, y1) + r)));
  for (long y = ya; y <= yb; ++y) {
    for (long x = xa; x <= xb; ++x) {
      if (segment_dist2(static_cast<double>(x), static_cast<double>(y), x0, y0, x1, y1) <= r * r)
        put(image, x, y, colour);
    }
  }
}

void fill_disc(RgbImage& image, double cx, double cy, double radius, Rgb colour) {
  if (!std::isfinite(cx) || !std::isfinite(cy) || !(radius > 0) || !std::isfinite(radius)) return;
  const long xa = std::max(0L, static_cast<long>(std::floor(cx - radius)));
  const long xb = std::min(static_cast<long>(image.width) - 1, static_cast<long>(std::ceil(cx + radius)));
  const long ya = std::max(0L, static_cast<long>(std::floor(cy - radius)));
  const long yb = std::min(static_cast<long>(image.height) - 1, static_cast<long>(std::ceil(cy + radius)));
  for (long y = ya; y <= yb; ++y) {
    for (long x = xa; x <= xb; ++x) {
      const double dx = static_cast<double>(x) - cx, dy = static_cast<double>(y) - cy;
      if (dx * dx + dy * dy <= radius * radius) put(image, x, y, colour);
    }
  }
}

void draw_digits(RgbImage& image, int x, int y, std::string_view text, Rgb colour, int scale) {
  if (scale < 1) return;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (ch < '0' || ch > '9') continue;
    const long left = x + static_cast<long>(i) * 4 * scale;
    for (int row = 0; row < 5; ++row) {
      for (int col = 0; col < 3; ++col) {
        if (((kDigits[ch - '0'][row] >> (2 - col)) & 1) == 0) continue;
        for (int dy = 0; dy < scale; ++dy) {
          for (int dx = 0; dx < scale; ++dx) put(image, left + col * scale + dx, y + row * scale + dy, colour);
        }
      }
    }
  }
}

}  // namespace vantage::io
