#include "io/obj/obj.hpp"

#include <cctype>
#include <charconv>
#include <cmath>
#include <map>
#include <string_view>

#include "io/core/read_file.hpp"

namespace vantage::io {
namespace {

constexpr std::string_view skipped[] = {
    "vt",   "vn",    "vp",       "l",        "p",    "s",      "usemtl", "mtllib",     "cstype",    "deg",   "bmat",
    "step", "curv",  "curv2",    "surf",     "parm", "trim",   "hole",   "scrv",       "sp",        "end",   "con",
    "mg",   "bevel", "c_interp", "d_interp", "lod",  "maplib", "usemap", "shadow_obj", "trace_obj", "ctech", "stech"};

struct Parser {
  const std::string& name;
  std::size_t line = 0;
  ObjMesh mesh;
  std::map<std::string, std::uint32_t> group_index;
  std::uint32_t group = 0;
  bool group_open = false;  // a group name was set (else faces go to "default")

  [[noreturn]] void fail(const std::string& what, std::string_view value) const {
    throw ObjError(name + ":" + std::to_string(line) + ": " + what + " ('" + std::string(value) + "')");
  }

  std::uint32_t group_for(const std::string& g) {
    auto [it, added] = group_index.emplace(g, static_cast<std::uint32_t>(mesh.groups.size()));
    if (added) mesh.groups.push_back(g);
    return it->second;
  }

  float number(std::string_view tok, const char* field) const {
    float v = 0.0f;
    const auto [end, ec] = std::from_chars(tok.data(), tok.data() + tok.size(), v);
    if (ec != std::errc() || end != tok.data() + tok.size())
      fail(std::string("vertex ") + field + " is not a number", tok);
    if (!std::isfinite(v)) fail(std::string("vertex ") + field + " is not finite", tok);
    return v;
  }

  std::uint32_t vertex_ref(std::string_view tok) const {
    const std::string_view idx = tok.substr(0, tok.find('/'));
    long long i = 0;
    const auto [end, ec] = std::from_chars(idx.data(), idx.data() + idx.size(), i);
    if (idx.empty() || ec != std::errc() || end != idx.data() + idx.size())
      fail("face vertex index is not an integer", tok);
    const auto n = static_cast<long long>(mesh.vertices.size());
    const long long k = i > 0 ? i - 1 : n + i;  // negative: relative to the last vertex
    if (i == 0 || k < 0 || k >= n)
      fail("face vertex index out of range (" + std::to_string(n) + " vertices so far)", tok);
    return static_cast<std::uint32_t>(k);
  }

  void parse_line(std::string_view text) {
    if (auto hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
    std::vector<std::string_view> tok;
    for (std::size_t i = 0; i < text.size();) {
      while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      const std::size_t b = i;
      while (i < text.size() && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      if (i > b) tok.push_back(text.substr(b, i - b));
    }
    if (tok.empty()) return;
    const std::string_view key = tok[0];
    if (key == "v") {
      if (tok.size() != 4 && tok.size() != 5 && tok.size() != 7 && tok.size() != 8)
        fail("vertex needs x y z (got " + std::to_string(tok.size() - 1) + " numbers)", text);
      mesh.vertices.push_back({number(tok[1], "x"), number(tok[2], "y"), number(tok[3], "z")});
    } else if (key == "f") {
      if (tok.size() < 4) fail("face needs at least 3 vertices", text);
      if (!group_open) group = group_for("default"), group_open = true;
      const std::uint32_t a = vertex_ref(tok[1]);
      std::uint32_t b = vertex_ref(tok[2]);
      for (std::size_t k = 3; k < tok.size(); ++k) {  // fan: (a, b, c), (a, c, d), ...
        const std::uint32_t c = vertex_ref(tok[k]);
        mesh.faces.push_back({a, b, c});
        mesh.face_group.push_back(group);
        b = c;
      }
    } else if (key == "g" || key == "o") {
      std::string g;
      for (std::size_t k = 1; k < tok.size(); ++k) {
        if (k > 1) g.push_back(' ');
        g.append(tok[k]);
      }
      group = group_for(g.empty() ? "default" : g);
      group_open = true;
    } else {
      for (auto s : skipped)
        if (key == s) return;
      fail("unknown keyword", key);
    }
  }
};

}  // namespace

ObjMesh parse_obj(const std::string& text, const std::string& name) {
  Parser p{name};
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view line(text.data() + start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++p.line;
    p.parse_line(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  return std::move(p.mesh);
}

ObjMesh read_obj(const std::filesystem::path& path) {
  return parse_obj(read_whole_file<ObjError>(path), path.string());
}

}  // namespace vantage::io
