// PLY reader: header, then the body element by element in header order.
// `vertex` becomes typed columns, `face` (its vertex_indices list) triangles,
// any other element is parsed and skipped. Bounds are checked before every
// read and before every allocation, so a corrupt file throws PlyError (with
// the byte offset or line) and never crashes or allocates by a bogus count.
#include "io/core/read_file.hpp"
#include "io/ply/ply_body.hpp"

namespace vantage::io {
namespace {

using ply_detail::ElementDecl;
using ply_detail::Encoding;
using ply_detail::fail_at_line;
using ply_detail::Header;
using ply_detail::is_index_list;
using ply_detail::PropertyDecl;
using ply_detail::scalar_name;

// Checks what the body parsers rely on: scalar vertex columns, one integer
// index list per face.
void check_semantics(const Header& h, std::string_view file) {
  for (const ElementDecl& e : h.elements) {
    if (e.name == "vertex") {
      for (const PropertyDecl& p : e.properties) {
        if (p.is_list) {
          fail_at_line(file, e.line, "element 'vertex': list property '" + p.name + "' is not supported");
        }
      }
    } else if (e.name == "face") {
      const PropertyDecl* list = nullptr;
      for (const PropertyDecl& p : e.properties) {
        if (is_index_list(p)) list = &p;
      }
      if (list == nullptr) {
        fail_at_line(file, e.line, "element 'face': no 'property list <count> <index> vertex_indices'");
      }
      if (!ply_detail::is_integer(list->type)) {
        fail_at_line(file, e.line,
                     "element 'face': vertex_indices of type " + std::string(scalar_name(list->type)) +
                         " (must be an integer type)");
      }
    }
  }
}

}  // namespace

PlyMesh parse_ply(std::string_view bytes, std::string_view name, const PlyOptions& options) {
  const Header h = ply_detail::parse_header(bytes, name);
  check_semantics(h, name);
  PlyMesh mesh;
  mesh.comments = h.comments;
  if (h.encoding == Encoding::ascii) {
    ply_detail::read_ascii_body(bytes, h, name, options, mesh);
  } else {
    ply_detail::read_binary_body(bytes, h, name, options, mesh);
  }
  return mesh;
}

PlyMesh read_ply(const std::filesystem::path& path, const PlyOptions& options) {
  return parse_ply(read_whole_file<PlyError>(path), path.string(), options);
}

PlyMesh read_ply(const std::filesystem::path& path) { return read_ply(path, PlyOptions{}); }

}  // namespace vantage::io
