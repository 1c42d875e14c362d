// Binary greymap (Netpbm P5, maxval 255): what ROS map_server reads.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "io/maps/image.hpp"

namespace vantage::io {

// Header "P5\n# <comment>\n<w> <h>\n255\n" then the rows; written atomically.
void write_pgm(const std::filesystem::path& path, const GrayImage& image, std::string_view comment = {});
std::string encode_pgm(const GrayImage& image, std::string_view comment = {});

// Reads P5 with maxval <= 255 (comments allowed in the header). Errors name
// the file, the header field and the byte offset.
GrayImage read_pgm(const std::filesystem::path& path);
GrayImage parse_pgm(std::string_view bytes, std::string_view name);

}  // namespace vantage::io
