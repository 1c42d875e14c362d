// PNG (8-bit grey or RGB) through libpng, written atomically; plus a small
// header reader that needs no decoder and a full decode for tests.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "io/maps/image.hpp"

namespace vantage::io {

void write_png(const std::filesystem::path& path, const GrayImage& image);
void write_png(const std::filesystem::path& path, const RgbImage& image);
std::string encode_png(const GrayImage& image);
std::string encode_png(const RgbImage& image);

// The IHDR chunk: signature, chunk length/type and CRC are checked.
struct PngInfo {
  std::uint32_t width = 0;
  std::uint32_t height = 0;
  int bit_depth = 0;
  int colour_type = 0;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
  int channels() const;
};
PngInfo read_png_info(const std::filesystem::path& path);
PngInfo parse_png_info(std::string_view bytes, std::string_view name);

// Decodes any PNG to 8-bit RGB (libpng converts); MapError on a corrupt file.
RgbImage read_png(const std::filesystem::path& path);

}  // namespace vantage::io
