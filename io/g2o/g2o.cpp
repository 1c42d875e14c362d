#include "io/g2o/g2o.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <unordered_map>

namespace vantage::io {
namespace {

[[noreturn]] void fail(const std::filesystem::path& path, std::size_t line, const std::string& what) {
  throw G2oError(path.string() + ": line " + std::to_string(line) + ": " + what);
}

const char* const pose_fields[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};

// Reads the pose fields; quaternion must be non-zero (it is normalised).
Eigen::Isometry3d read_pose(const std::filesystem::path& path, std::size_t line, const std::string& tag,
                            const std::vector<std::string>& tok, std::size_t first) {
  double v[7];
  for (std::size_t k = 0; k < 7; ++k) {
    const std::string& s = tok[first + k];
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v[k]);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v[k]))
      fail(path, line, tag + " field " + pose_fields[k] + ": '" + s + "' is not a finite number");
  }
  const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
  if (!(q.norm() > 1e-12)) fail(path, line, tag + ": zero quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

std::int64_t read_id(const std::filesystem::path& path, std::size_t line, const std::string& tag,
                     const std::string& field, const std::string& s) {
  std::int64_t id = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), id);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(path, line, tag + " field " + field + ": '" + s + "' is not an integer id");
  return id;
}

}  // namespace

G2oGraph read_g2o(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw G2oError(path.string() + ": cannot read the file");
  G2oGraph out;
  std::unordered_map<std::int64_t, std::uint32_t> index;
  struct PendingEdge {
    std::size_t line;
    std::int64_t a, b;
    PoseEdge edge;
  };
  std::vector<PendingEdge> edges;
  std::vector<std::pair<std::size_t, std::int64_t>> fixes;
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    std::istringstream ls(line);
    std::vector<std::string> tok;
    for (std::string t; ls >> t;) tok.push_back(t);
    if (tok.empty() || tok[0][0] == '#') continue;
    const std::string& tag = tok[0];
    if (tag == "VERTEX_SE3:QUAT") {
      if (tok.size() != 9) fail(path, line_no, tag + ": " + std::to_string(tok.size() - 1) + " values, expected 8");
      const std::int64_t id = read_id(path, line_no, tag, "id", tok[1]);
      if (!index.emplace(id, static_cast<std::uint32_t>(out.ids.size())).second)
        fail(path, line_no, tag + ": vertex id " + tok[1] + " defined twice");
      out.ids.push_back(id);
      out.graph.T_world_node.push_back(read_pose(path, line_no, tag, tok, 2));
    } else if (tag == "EDGE_SE3:QUAT") {
      if (tok.size() != 31) fail(path, line_no, tag + ": " + std::to_string(tok.size() - 1) + " values, expected 30");
      PendingEdge e{
          line_no, read_id(path, line_no, tag, "from", tok[1]), read_id(path, line_no, tag, "to", tok[2]), {}};
      e.edge.T_from_to = read_pose(path, line_no, tag, tok, 3);
      std::size_t k = 10;
      for (int r = 0; r < 6; ++r)
        for (int c = r; c < 6; ++c, ++k) {
          double v = 0.0;
          const std::string& s = tok[k];
          const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
          if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !std::isfinite(v))
            fail(path, line_no,
                 tag + " information(" + std::to_string(r) + "," + std::to_string(c) + "): '" + s +
                     "' is not a finite number");
          e.edge.information(r, c) = v;
          e.edge.information(c, r) = v;
        }
      edges.push_back(e);
    } else if (tag == "FIX") {
      for (std::size_t k = 1; k < tok.size(); ++k)
        fixes.emplace_back(line_no, read_id(path, line_no, tag, "id", tok[k]));
    } else {
      fail(path, line_no, "unsupported tag '" + tag + "' (VERTEX_SE3:QUAT, EDGE_SE3:QUAT and FIX are read)");
    }
  }
  if (out.ids.empty()) throw G2oError(path.string() + ": no VERTEX_SE3:QUAT");
  auto node = [&](std::size_t line, std::int64_t id, const char* field) {
    const auto it = index.find(id);
    if (it == index.end())
      fail(path, line,
           std::string("EDGE_SE3:QUAT field ") + field + ": vertex " + std::to_string(id) + " is not defined");
    return it->second;
  };
  for (auto& e : edges) {
    e.edge.from = node(e.line, e.a, "from");
    e.edge.to = node(e.line, e.b, "to");
    if (e.edge.from == e.edge.to)
      fail(path, e.line, "EDGE_SE3:QUAT joins vertex " + std::to_string(e.a) + " to itself");
    out.graph.edges.push_back(e.edge);
  }
  out.graph.fixed.assign(out.ids.size(), 0);
  if (fixes.empty()) out.graph.fixed[0] = 1;
  for (const auto& [line, id] : fixes) {
    const auto it = index.find(id);
    if (it == index.end()) fail(path, line, "FIX: vertex " + std::to_string(id) + " is not defined");
    out.graph.fixed[it->second] = 1;
  }
  return out;
}

void write_g2o(const std::filesystem::path& path, const G2oGraph& g) {
  const auto& G = g.graph;
  if (g.ids.size() != G.T_world_node.size())
    throw G2oError(path.string() + ": " + std::to_string(g.ids.size()) + " ids for " +
                   std::to_string(G.T_world_node.size()) + " nodes");
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    if (!out) throw G2oError(tmp.string() + ": cannot write");
    out.precision(17);
    auto pose = [&](const Eigen::Isometry3d& T) {
      const Eigen::Quaterniond q(T.linear());
      out << T.translation().x() << ' ' << T.translation().y() << ' ' << T.translation().z() << ' ' << q.x() << ' '
          << q.y() << ' ' << q.z() << ' ' << q.w();
    };
    for (std::size_t i = 0; i < G.T_world_node.size(); ++i) {
      out << "VERTEX_SE3:QUAT " << g.ids[i] << ' ';
      pose(G.T_world_node[i]);
      out << '\n';
    }
    for (const auto& e : G.edges) {
      out << "EDGE_SE3:QUAT " << g.ids[e.from] << ' ' << g.ids[e.to] << ' ';
      pose(e.T_from_to);
      for (int r = 0; r < 6; ++r)
        for (int c = r; c < 6; ++c) out << ' ' << e.information(r, c);
      out << '\n';
    }
    for (std::size_t i = 0; i < G.fixed.size(); ++i)
      if (G.fixed[i]) out << "FIX " << g.ids[i] << '\n';
    out.flush();
    if (!out) throw G2oError(tmp.string() + ": write failed");
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace vantage::io
