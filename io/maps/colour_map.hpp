// Colour ramps for quality and navigation images: the cool-warm diverging map
// (Moreland 2009 end colours), interpolated linearly in CIELAB through a
// neutral grey, so equal steps in value are equal perceived steps and the
// order cold -> neutral -> warm reads at a glance. Colder = better (the
// paper's figures): quality 1 is cool blue, quality 0 warm red.
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include "io/maps/image.hpp"

namespace vantage::io {

inline constexpr Rgb kCoolEnd = {59, 76, 192};    // Moreland's cool end
inline constexpr Rgb kNeutral = {221, 221, 221};  // the middle grey
inline constexpr Rgb kWarmEnd = {180, 4, 38};     // Moreland's warm end

// t in [0, 1] (clamped; NaN gives the neutral grey): 0 warm, 0.5 neutral, 1 cool.
Rgb cool_warm(double t);

// "Higher is better" scores such as AP in [0, 1]: colder = better.
inline Rgb quality_colour(double quality) { return cool_warm(quality); }

// sRGB <-> CIELAB (D65), exposed for tests and for blending overlays.
std::array<double, 3> srgb_to_lab(Rgb c);
Rgb lab_to_srgb(const std::array<double, 3>& lab);

// A world grid (row 0 south, as GridGeometry) as an image, north up:
// value v maps to quality_colour((v - lo) / (hi - lo)); NaN cells get `unknown`.
RgbImage colourize_grid(std::span<const float> values, std::uint32_t cols, std::uint32_t rows, double lo, double hi,
                        Rgb unknown = {0, 0, 0});

}  // namespace vantage::io
