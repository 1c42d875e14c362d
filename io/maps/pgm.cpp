#include "io/maps/pgm.hpp"

#include <cctype>
#include <charconv>

#include "io/core/atomic_file.hpp"
#include "io/core/read_file.hpp"

namespace vantage::io {
namespace {

void check_image(const GrayImage& image, std::string_view name) {
  if (image.width == 0 || image.height == 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height) {
    throw MapError(std::string(name) + ": image " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                   " with " + std::to_string(image.pixels.size()) + " pixels (needs a non-empty width x height)");
  }
}

// Netpbm header tokens: whitespace separated, '#' starts a comment to the end of the line.
class HeaderReader {
 public:
  HeaderReader(std::string_view bytes, std::string_view name) : b_(bytes), name_(name) {}

  std::uint32_t number(const char* field, std::uint32_t max) {
    skip_space_and_comments();
    const std::size_t start = pos_;
    std::uint32_t v = 0;
    const auto res = std::from_chars(b_.data() + pos_, b_.data() + b_.size(), v);
    if (res.ec != std::errc() || v == 0 || v > max) {
      fail(start, std::string("bad ") + field + " (expected an integer in 1.." + std::to_string(max) + ")");
    }
    pos_ = static_cast<std::size_t>(res.ptr - b_.data());
    if (pos_ >= b_.size() || !std::isspace(static_cast<unsigned char>(b_[pos_]))) {
      fail(pos_, std::string("expected whitespace after ") + field);
    }
    return v;
  }
  std::size_t pos() const { return pos_; }
  void advance(std::size_t n) { pos_ += n; }

  [[noreturn]] void fail(std::size_t at, const std::string& what) const {
    throw MapError(std::string(name_) + ": byte " + std::to_string(at) + ": " + what);
  }

 private:
  void skip_space_and_comments() {
    while (pos_ < b_.size()) {
      if (std::isspace(static_cast<unsigned char>(b_[pos_]))) {
        ++pos_;
      } else if (b_[pos_] == '#') {
        while (pos_ < b_.size() && b_[pos_] != '\n') ++pos_;
      } else {
        break;
      }
    }
  }

  std::string_view b_;
  std::string_view name_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string encode_pgm(const GrayImage& image, std::string_view comment) {
  check_image(image, "PGM image");
  if (comment.find_first_of("\r\n") != std::string_view::npos) {
    throw MapError("PGM image: comment contains a line break");
  }
  std::string out = "P5\n";
  if (!comment.empty()) out += "# " + std::string(comment) + "\n";
  out += std::to_string(image.width) + " " + std::to_string(image.height) + "\n255\n";
  out.append(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size());
  return out;
}

void write_pgm(const std::filesystem::path& path, const GrayImage& image, std::string_view comment) {
  check_image(image, path.string());
  const std::string bytes = encode_pgm(image, comment);
  AtomicFile<MapError> file(path);
  file.write(bytes);
  file.commit();
}

GrayImage parse_pgm(std::string_view bytes, std::string_view name) {
  HeaderReader h(bytes, name);
  if (bytes.size() < 2 || bytes[0] != 'P' || bytes[1] != '5') {
    h.fail(0, "bad magic, expected 'P5' (binary greymap)");
  }
  h.advance(2);
  GrayImage image;
  image.width = h.number("width", 1u << 16);
  image.height = h.number("height", 1u << 16);
  const std::uint32_t maxval = h.number("maxval", 65535);
  if (maxval > 255) h.fail(h.pos(), "maxval " + std::to_string(maxval) + ": only 8-bit greymaps are supported");
  h.advance(1);  // the single whitespace byte before the raster
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height;
  const std::size_t have = bytes.size() - h.pos();
  if (have < n) {
    h.fail(bytes.size(), "truncated raster: " + std::to_string(image.width) + " x " + std::to_string(image.height) +
                             " needs " + std::to_string(n) + " bytes, the file has " + std::to_string(have));
  }
  if (have > n) h.fail(h.pos() + n, std::to_string(have - n) + " bytes after the raster");
  image.pixels.assign(bytes.begin() + static_cast<std::ptrdiff_t>(h.pos()), bytes.end());
  for (std::size_t i = 0; i < n; ++i) {
    if (image.pixels[i] > maxval) {
      h.fail(h.pos() + i,
             "pixel value " + std::to_string(image.pixels[i]) + " exceeds maxval " + std::to_string(maxval));
    }
  }
  return image;
}

GrayImage read_pgm(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file<MapError>(path);
  return parse_pgm(bytes, path.string());
}

}  // namespace vantage::io
