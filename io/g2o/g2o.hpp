// g2o text pose graphs (Kümmerle et al. 2011): `VERTEX_SE3:QUAT id x y z qx qy
// qz qw`, `EDGE_SE3:QUAT i j x y z qx qy qz qw` + the upper triangle of the
// 6x6 information (21 numbers, row by row), and `FIX id`. Vertex ids may be
// any integers; they map to node indices in file order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "kernels/core/pose_graph_types.hpp"

namespace vantage::io {

// Malformed input: names the file, the line, the tag and the field.
class G2oError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct G2oGraph {
  PoseGraph graph;                // fixed: FIX lines, else the first vertex
  std::vector<std::int64_t> ids;  // node index -> vertex id in the file
};

// Unknown tags are an error (not skipped), so a graph is never half read.
G2oGraph read_g2o(const std::filesystem::path& path);

// Same tags; through a temporary file beside `path`, then renamed.
void write_g2o(const std::filesystem::path& path, const G2oGraph& g);

}  // namespace vantage::io
