#include "io/maps/colour_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace vantage::io {
namespace {

// D65 reference white.
constexpr double kXn = 0.95047, kYn = 1.0, kZn = 1.08883;

double to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }
double to_gamma(double c) { return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055; }

double lab_f(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d * d * d ? std::cbrt(t) : t / (3 * d * d) + 4.0 / 29.0;
}
double lab_f_inv(double t) {
  constexpr double d = 6.0 / 29.0;
  return t > d ? t * t * t : 3 * d * d * (t - 4.0 / 29.0);
}

std::array<double, 3> lerp(const std::array<double, 3>& a, const std::array<double, 3>& b, double t) {
  return {a[0] + (b[0] - a[0]) * t, a[1] + (b[1] - a[1]) * t, a[2] + (b[2] - a[2]) * t};
}

}  // namespace

std::array<double, 3> srgb_to_lab(Rgb c) {
  const double r = to_linear(c[0] / 255.0), g = to_linear(c[1] / 255.0), b = to_linear(c[2] / 255.0);
  const double x = 0.4124564 * r + 0.3575761 * g + 0.1804375 * b;
  const double y = 0.2126729 * r + 0.7151522 * g + 0.0721750 * b;
  const double z = 0.0193339 * r + 0.1191920 * g + 0.9503041 * b;
  const double fx = lab_f(x / kXn), fy = lab_f(y / kYn), fz = lab_f(z / kZn);
  return {116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)};
}

Rgb lab_to_srgb(const std::array<double, 3>& lab) {
  const double fy = (lab[0] + 16.0) / 116.0;
  const double x = kXn * lab_f_inv(fy + lab[1] / 500.0);
  const double y = kYn * lab_f_inv(fy);
  const double z = kZn * lab_f_inv(fy - lab[2] / 200.0);
  const double rgb[3] = {3.2404542 * x - 1.5371385 * y - 0.4985314 * z, -0.9692660 * x + 1.8760108 * y + 0.0415560 * z,
                         0.0556434 * x - 0.2040259 * y + 1.0572252 * z};
  Rgb out{};
  for (int k = 0; k < 3; ++k) {
    const double v = to_gamma(std::clamp(rgb[k], 0.0, 1.0));
    out[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  }
  return out;
}

Rgb cool_warm(double t) {
  if (std::isnan(t)) return kNeutral;
  t = std::clamp(t, 0.0, 1.0);
  if (t == 0.0) return kWarmEnd;
  if (t == 1.0) return kCoolEnd;
  if (t == 0.5) return kNeutral;
  const auto warm = srgb_to_lab(kWarmEnd), mid = srgb_to_lab(kNeutral), cool = srgb_to_lab(kCoolEnd);
  return t < 0.5 ? lab_to_srgb(lerp(warm, mid, 2.0 * t)) : lab_to_srgb(lerp(mid, cool, 2.0 * t - 1.0));
}

RgbImage colourize_grid(std::span<const float> values, std::uint32_t cols, std::uint32_t rows, double lo, double hi,
                        Rgb unknown) {
  if (values.size() != static_cast<std::size_t>(cols) * rows) {
    throw MapError("colourize_grid: " + std::to_string(values.size()) + " values for a " + std::to_string(cols) +
                   " x " + std::to_string(rows) + " grid");
  }
  if (!(hi > lo) || !std::isfinite(lo) || !std::isfinite(hi)) {
    throw MapError("colourize_grid: value range [" + std::to_string(lo) + ", " + std::to_string(hi) + "] is empty");
  }
  RgbImage image(cols, rows);
  for (std::uint32_t row = 0; row < rows; ++row) {
    for (std::uint32_t col = 0; col < cols; ++col) {
      const float v = values[static_cast<std::size_t>(row) * cols + col];
      image.set(col, rows - 1 - row, std::isnan(v) ? unknown : quality_colour((v - lo) / (hi - lo)));
    }
  }
  return image;
}

}  // namespace vantage::io
