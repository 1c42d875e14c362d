// g2o text pose graphs (Kümmerle et al. 2011): `VERTEX_SE3:QUAT id x y z qx qy
// qz qw`, `EDGE_SE3:QUAT i j x y z qx qy qz qw` + the upper triangle of the
// 6x6 information (21 numbers, row by row), and `FIX id`. Vertex ids may be
// any integers; they map to node indices in file order.
#pragma once

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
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
// Poses beyond ±1e6, information entries beyond ±1e15 and information
// matrices that are not positive semi-definite are refused.
G2oGraph read_g2o(const std::filesystem::path& path);
// The same from text in memory; `name` stands for the file in messages.
G2oGraph parse_g2o(std::string_view text, const std::string& name);

// Same tags; written whole or not at all (io/core/atomic_file.hpp).
void write_g2o(const std::filesystem::path& path, const G2oGraph& g);

}  // namespace vantage::io
