// Internal to io/ply: the two body parsers and what they share.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "io/ply/ply.hpp"
#include "io/ply/ply_header.hpp"

namespace vantage::io::ply_detail {

inline bool is_coordinate(const std::string& name) { return name == "x" || name == "y" || name == "z"; }

inline bool is_index_list(const PropertyDecl& p) {
  return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
}

inline std::string where(const ElementDecl& e, std::size_t row, const PropertyDecl& p) {
  return "element '" + e.name + "' row " + std::to_string(row) + " property '" + p.name + "'";
}

inline std::uint64_t vertex_count_of(const Header& h) {
  for (const ElementDecl& e : h.elements) {
    if (e.name == "vertex") return e.count;
  }
  return 0;
}

// Parse the body after h.body_offset into `mesh` (vertex columns, triangles);
// throw PlyError naming the byte (binary) or line (ASCII) of any problem.
void read_binary_body(std::string_view bytes, const Header& h, std::string_view file, const PlyOptions& options,
                      PlyMesh& mesh);
void read_ascii_body(std::string_view bytes, const Header& h, std::string_view file, const PlyOptions& options,
                     PlyMesh& mesh);

}  // namespace vantage::io::ply_detail
