#include "io/maps/png.hpp"

#include <png.h>

#include <array>
#include <cstring>

#include "io/core/atomic_file.hpp"
#include "io/core/read_file.hpp"

namespace vantage::io {
namespace {

// libpng's simplified API reports errors through image.message, never longjmp.
std::string encode(const void* pixels, std::uint32_t width, std::uint32_t height, std::size_t expected,
                   std::size_t have, png_uint_32 format, std::string_view what) {
  if (width == 0 || height == 0 || have != expected) {
    throw MapError(std::string(what) + ": image " + std::to_string(width) + " x " + std::to_string(height) + " with " +
                   std::to_string(have) + " bytes of pixels (needs " + std::to_string(expected) + ", non-empty)");
  }
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  image.width = width;
  image.height = height;
  image.format = format;
  png_alloc_size_t size = 0;
  if (!png_image_write_to_memory(&image, nullptr, &size, 0, pixels, 0, nullptr)) {
    throw MapError(std::string(what) + ": PNG encoding failed: " + image.message);
  }
  std::string out(size, '\0');
  if (!png_image_write_to_memory(&image, out.data(), &size, 0, pixels, 0, nullptr)) {
    throw MapError(std::string(what) + ": PNG encoding failed: " + image.message);
  }
  out.resize(size);
  return out;
}

void write_atomic(const std::filesystem::path& path, const std::string& bytes) {
  AtomicFile<MapError> file(path);
  file.write(bytes);
  file.commit();
}

std::uint32_t be32(std::string_view b, std::size_t at) {
  return (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at])) << 24) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 1])) << 16) |
         (static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 2])) << 8) |
         static_cast<std::uint32_t>(static_cast<unsigned char>(b[at + 3]));
}

// CRC-32 of PNG chunks (ISO 3309 polynomial, reflected), bit by bit.
std::uint32_t crc32(std::string_view data) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (const char ch : data) {
    c ^= static_cast<unsigned char>(ch);
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return c ^ 0xFFFFFFFFu;
}

}  // namespace

int PngInfo::channels() const {
  switch (colour_type) {
    case 0: return 1;
    case 2: return 3;
    case 3: return 1;
    case 4: return 2;
    case 6: return 4;
  }
  return 0;
}

std::string encode_png(const GrayImage& image) {
  return encode(image.pixels.data(), image.width, image.height, static_cast<std::size_t>(image.width) * image.height,
                image.pixels.size(), PNG_FORMAT_GRAY, "PNG image");
}

std::string encode_png(const RgbImage& image) {
  return encode(image.rgb.data(), image.width, image.height, 3 * static_cast<std::size_t>(image.width) * image.height,
                image.rgb.size(), PNG_FORMAT_RGB, "PNG image");
}

void write_png(const std::filesystem::path& path, const GrayImage& image) {
  write_atomic(
      path, encode(image.pixels.data(), image.width, image.height, static_cast<std::size_t>(image.width) * image.height,
                   image.pixels.size(), PNG_FORMAT_GRAY, path.string()));
}

void write_png(const std::filesystem::path& path, const RgbImage& image) {
  write_atomic(path, encode(image.rgb.data(), image.width, image.height,
                            3 * static_cast<std::size_t>(image.width) * image.height, image.rgb.size(), PNG_FORMAT_RGB,
                            path.string()));
}

PngInfo parse_png_info(std::string_view b, std::string_view name) {
  static constexpr std::array<unsigned char, 8> signature = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  auto fail = [&](std::size_t at, const std::string& what) -> void {
    throw MapError(std::string(name) + ": byte " + std::to_string(at) + ": " + what);
  };
  if (b.size() < 8 || std::memcmp(b.data(), signature.data(), 8) != 0) fail(0, "bad PNG signature");
  if (b.size() < 8 + 8 + 13 + 4) fail(b.size(), "truncated: no complete IHDR chunk");
  if (be32(b, 8) != 13) fail(8, "IHDR length " + std::to_string(be32(b, 8)) + ", expected 13");
  if (b.substr(12, 4) != "IHDR") fail(12, "first chunk is not IHDR");
  if (crc32(b.substr(12, 17)) != be32(b, 29)) fail(29, "IHDR CRC mismatch");
  PngInfo info;
  info.width = be32(b, 16);
  info.height = be32(b, 20);
  info.bit_depth = static_cast<unsigned char>(b[24]);
  info.colour_type = static_cast<unsigned char>(b[25]);
  if (info.width == 0 || info.height == 0) fail(16, "zero width or height");
  if (info.channels() == 0) fail(25, "colour type " + std::to_string(info.colour_type) + " is not a PNG colour type");
  return info;
}

PngInfo read_png_info(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file<MapError>(path);
  return parse_png_info(bytes, path.string());
}

RgbImage read_png(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file<MapError>(path);
  png_image image;
  std::memset(&image, 0, sizeof(image));
  image.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size())) {
    throw MapError(path.string() + ": not a readable PNG: " + image.message);
  }
  if (static_cast<std::uint64_t>(image.width) * image.height > (1ull << 28)) {
    png_image_free(&image);
    throw MapError(path.string() + ": PNG of " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                   " pixels is too large to decode");
  }
  image.format = PNG_FORMAT_RGB;
  RgbImage out;
  out.width = image.width;
  out.height = image.height;
  out.rgb.resize(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, out.rgb.data(), 0, nullptr)) {
    const std::string msg = image.message;
    png_image_free(&image);
    throw MapError(path.string() + ": PNG decoding failed: " + msg);
  }
  return out;
}

}  // namespace vantage::io
