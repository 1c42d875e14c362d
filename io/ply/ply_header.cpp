// PLY header: `ply`, `format <encoding> 1.0`, then comment / obj_info /
// element / property lines up to `end_header`. Every error names the line.
#include <charconv>

#include "io/ply/ply_header.hpp"

namespace vantage::io::ply_detail {
namespace {

// A header longer than this is not a PLY header (stops a scan of a huge file).
constexpr std::size_t kMaxHeaderBytes = 1u << 20;

std::vector<std::string_view> split_words(std::string_view line) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t j = i;
    while (j < line.size() && line[j] != ' ' && line[j] != '\t') ++j;
    if (j > i) words.push_back(line.substr(i, j - i));
    i = j;
  }
  return words;
}

Scalar scalar_or_fail(std::string_view word, std::string_view file, std::size_t line) {
  if (auto t = scalar_from_name(word)) return *t;
  fail_at_line(file, line,
               "property: unknown type " + quoted(word) +
                   " (expected char uchar short ushort int uint float double or "
                   "int8 uint8 int16 uint16 int32 uint32 float32 float64)");
}

}  // namespace

std::string quoted(std::string_view token) {
  std::string out = "'";
  const std::size_t n = std::min<std::size_t>(token.size(), 40);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(token[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      constexpr char hex[] = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  if (token.size() > n) out += "...";
  return out + "'";
}

Header parse_header(std::string_view bytes, std::string_view file) {
  Header h;
  if (bytes.empty()) fail_at_line(file, 1, "empty file, expected the magic line 'ply'");
  std::size_t pos = 0;
  std::size_t line_no = 0;
  bool have_format = false;
  bool done = false;
  while (!done) {
    if (pos >= bytes.size()) fail_at_line(file, line_no + 1, "header ends without 'end_header'");
    if (pos > kMaxHeaderBytes) {
      fail_at_line(file, line_no + 1, "no 'end_header' in the first 1 MiB: not a PLY header");
    }
    const std::size_t eol = bytes.find('\n', pos);
    if (eol == std::string_view::npos) {
      fail_at_line(file, line_no + 1, "header ends without 'end_header' (no line break)");
    }
    std::string_view line = bytes.substr(pos, eol - pos);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos = eol + 1;
    ++line_no;
    const std::vector<std::string_view> w = split_words(line);

    if (line_no == 1) {
      if (line != "ply") fail_at_line(file, 1, "bad magic " + quoted(line) + ", expected 'ply'");
      continue;
    }
    if (w.empty()) fail_at_line(file, line_no, "empty header line");
    const std::string_view key = w[0];
    if (key == "comment") {
      const std::size_t at = line.find("comment") + 7;
      std::string_view text = line.substr(at);
      if (!text.empty() && (text[0] == ' ' || text[0] == '\t')) text.remove_prefix(1);
      h.comments.emplace_back(text);
    } else if (key == "obj_info") {
      // Free text some writers add; carries nothing we use.
    } else if (key == "format") {
      if (have_format) fail_at_line(file, line_no, "format: declared twice");
      if (!h.elements.empty()) fail_at_line(file, line_no, "format: must come before any element");
      if (w.size() != 3) fail_at_line(file, line_no, "format: expected 'format <encoding> 1.0'");
      if (w[1] == "ascii") {
        h.encoding = Encoding::ascii;
      } else if (w[1] == "binary_little_endian") {
        h.encoding = Encoding::binary_little_endian;
      } else if (w[1] == "binary_big_endian") {
        h.encoding = Encoding::binary_big_endian;
      } else {
        fail_at_line(file, line_no, "format: unknown encoding " + quoted(w[1]));
      }
      if (w[2] != "1.0" && w[2] != "1") {
        fail_at_line(file, line_no, "format: unsupported version " + quoted(w[2]));
      }
      have_format = true;
    } else if (key == "element") {
      if (!have_format) fail_at_line(file, line_no, "element: before the format line");
      if (w.size() != 3) fail_at_line(file, line_no, "element: expected 'element <name> <count>'");
      ElementDecl e;
      e.name = std::string(w[1]);
      e.line = line_no;
      const char* b = w[2].data();
      const char* end = b + w[2].size();
      const auto res = std::from_chars(b, end, e.count);
      if (res.ec != std::errc() || res.ptr != end) {
        fail_at_line(file, line_no, "element '" + e.name + "': bad count " + quoted(w[2]));
      }
      for (const ElementDecl& other : h.elements) {
        if (other.name == e.name) fail_at_line(file, line_no, "element '" + e.name + "' declared twice");
      }
      if (e.name == "vertex" && e.count > UINT32_MAX) {
        fail_at_line(file, line_no, "element 'vertex': count " + std::string(w[2]) + " exceeds 32-bit vertex indices");
      }
      h.elements.push_back(std::move(e));
    } else if (key == "property") {
      if (h.elements.empty()) fail_at_line(file, line_no, "property: before any element");
      ElementDecl& e = h.elements.back();
      PropertyDecl p;
      if (w.size() >= 2 && w[1] == "list") {
        if (w.size() != 5) {
          fail_at_line(file, line_no, "property list: expected 'property list <count type> <type> <name>'");
        }
        p.is_list = true;
        p.count_type = scalar_or_fail(w[2], file, line_no);
        p.type = scalar_or_fail(w[3], file, line_no);
        p.name = std::string(w[4]);
        if (!is_integer(p.count_type)) {
          fail_at_line(file, line_no,
                       "property list '" + p.name + "': count type " + quoted(w[2]) + " is not an integer type");
        }
      } else {
        if (w.size() != 3) fail_at_line(file, line_no, "property: expected 'property <type> <name>'");
        p.type = scalar_or_fail(w[1], file, line_no);
        p.name = std::string(w[2]);
      }
      for (const PropertyDecl& other : e.properties) {
        if (other.name == p.name) {
          fail_at_line(file, line_no, "element '" + e.name + "': property '" + p.name + "' declared twice");
        }
      }
      e.properties.push_back(std::move(p));
    } else if (key == "end_header") {
      if (w.size() != 1) fail_at_line(file, line_no, "end_header: unexpected words after it");
      done = true;
    } else {
      fail_at_line(file, line_no, "unknown header keyword " + quoted(key));
    }
  }
  if (!have_format) fail_at_line(file, line_no, "end_header: no format line in the header");
  for (const ElementDecl& e : h.elements) {
    if (e.count > 0 && e.properties.empty()) {
      fail_at_line(file, e.line, "element '" + e.name + "': " + std::to_string(e.count) + " rows but no properties");
    }
  }
  h.body_offset = pos;
  h.body_line = line_no + 1;
  return h;
}

}  // namespace vantage::io::ply_detail
