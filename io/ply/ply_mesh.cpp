#include <string>

#include "io/ply/ply.hpp"

namespace vantage::io {

std::size_t PlyMesh::vertex_count() const {
  if (vertex.empty()) return 0;
  return std::visit([](const auto& v) { return v.size(); }, vertex.front().values);
}

const PlyProperty* PlyMesh::find(std::string_view name) const {
  for (const PlyProperty& p : vertex) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

std::string_view ply_type_name(const PlyColumn& column) {
  switch (column.index()) {
    case 0: return "float";
    case 1: return "double";
    case 2: return "uchar";
    case 3: return "ushort";
    case 4: return "int";
    case 5: return "uint";
  }
  return "?";
}

void throw_column_error(const PlyMesh& mesh, std::string_view name, std::string_view wanted) {
  const PlyProperty* p = mesh.find(name);
  if (p == nullptr) {
    std::string have;
    for (const PlyProperty& q : mesh.vertex) have += (have.empty() ? "" : ", ") + q.name;
    throw PlyError("PLY mesh: no vertex property '" + std::string(name) +
                   "' (has: " + (have.empty() ? std::string("none") : have) + ")");
  }
  throw PlyError("PLY mesh: vertex property '" + std::string(name) + "' is " + std::string(ply_type_name(p->values)) +
                 ", not " + std::string(wanted));
}

}  // namespace vantage::io
