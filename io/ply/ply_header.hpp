// Internal to io/ply: the parsed PLY header and the error helpers the reader
// shares between its header, binary and ASCII parts.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/ply/ply.hpp"
#include "io/ply/ply_types.hpp"

namespace vantage::io::ply_detail {

enum class Encoding { ascii, binary_little_endian, binary_big_endian };

struct PropertyDecl {
  std::string name;
  bool is_list = false;
  Scalar type = Scalar::f32;       // the value type (of the items, for a list)
  Scalar count_type = Scalar::u8;  // lists only
};

struct ElementDecl {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PropertyDecl> properties;
  std::size_t line = 0;  // header line that declared it
};

struct Header {
  Encoding encoding = Encoding::ascii;
  std::vector<ElementDecl> elements;
  std::vector<std::string> comments;
  std::size_t body_offset = 0;  // first byte after end_header's line break
  std::size_t body_line = 0;    // line number of that byte (ASCII bodies)
};

// "<file>: line N: <what>" / "<file>: byte N: <what>".
[[noreturn]] inline void fail_at_line(std::string_view file, std::size_t line, const std::string& what) {
  throw PlyError(std::string(file) + ": line " + std::to_string(line) + ": " + what);
}
[[noreturn]] inline void fail_at_byte(std::string_view file, std::size_t byte, const std::string& what) {
  throw PlyError(std::string(file) + ": byte " + std::to_string(byte) + ": " + what);
}

// Quotes a token for a message, cut to a readable length and made printable.
std::string quoted(std::string_view token);

// Parses and checks the header (magic, format, elements, properties).
Header parse_header(std::string_view bytes, std::string_view file);

}  // namespace vantage::io::ply_detail
