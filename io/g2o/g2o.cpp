#include "io/g2o/g2o.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <sstream>
#include <string>
#include <system_error>
#include <unordered_map>

#include <Eigen/Eigenvalues>

#include "io/core/atomic_file.hpp"
#include "io/core/read_file.hpp"

namespace vantage::io {
namespace {

// Poses and information entries beyond these are not a pose graph: the
// solver's squares of them would overflow.
constexpr double kMaxCoordinate = 1e6;
constexpr double kMaxInformation = 1e15;

[[noreturn]] void fail(const std::string& path, std::size_t line, const std::string& what) {
  throw G2oError(path + ": line " + std::to_string(line) + ": " + what);
}

const char* const pose_fields[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};

// Reads the pose fields; quaternion must be non-zero (it is normalised).
Eigen::Isometry3d read_pose(const std::string& path, std::size_t line, const std::string& tag,
                            const std::vector<std::string>& tok, std::size_t first) {
  double v[7];
  for (std::size_t k = 0; k < 7; ++k) {
    const std::string& s = tok[first + k];
    const auto r = std::from_chars(s.data(), s.data() + s.size(), v[k]);
    if (r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v[k]))
      fail(path, line, tag + " field " + pose_fields[k] + ": '" + s + "' is not a finite number");
    if (k < 3 && !(std::fabs(v[k]) <= kMaxCoordinate))
      fail(path, line, tag + " field " + pose_fields[k] + ": '" + s + "' is beyond ±1e6");
  }
  // Scaled first, so a huge but finite quaternion normalises without overflow.
  const double largest = std::max({std::fabs(v[3]), std::fabs(v[4]), std::fabs(v[5]), std::fabs(v[6])});
  const Eigen::Quaterniond q(v[6] / largest, v[3] / largest, v[4] / largest, v[5] / largest);
  if (!(largest > 0.0)) fail(path, line, tag + ": zero quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = q.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
  return T;
}

std::int64_t read_id(const std::string& path, std::size_t line, const std::string& tag, const std::string& field,
                     const std::string& s) {
  std::int64_t id = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), id);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    fail(path, line, tag + " field " + field + ": '" + s + "' is not an integer id");
  return id;
}

}  // namespace

G2oGraph parse_g2o(std::string_view text, const std::string& path) {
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
  for (std::size_t pos = 0; pos < text.size();) {
    std::size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    const std::string line(text.substr(pos, eol - pos));
    pos = eol + 1;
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
          if (res.ec != std::errc() || res.ptr != s.data() + s.size() || !(std::fabs(v) <= kMaxInformation))
            fail(path, line_no,
                 tag + " information(" + std::to_string(r) + "," + std::to_string(c) + "): '" + s +
                     "' is not a finite number within ±1e15");
          e.edge.information(r, c) = v;
          e.edge.information(c, r) = v;
        }
      // Every error direction weighs >= 0: a negative weight rewards error.
      if (!positive_semidefinite(e.edge.information)) {
        const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(e.edge.information);
        fail(path, line_no,
             tag + " information: not positive semi-definite (smallest eigenvalue " +
                 std::to_string(eig.eigenvalues().minCoeff()) + ")");
      }
      edges.push_back(e);
    } else if (tag == "FIX") {
      for (std::size_t k = 1; k < tok.size(); ++k)
        fixes.emplace_back(line_no, read_id(path, line_no, tag, "id", tok[k]));
    } else {
      fail(path, line_no, "unsupported tag '" + tag + "' (VERTEX_SE3:QUAT, EDGE_SE3:QUAT and FIX are read)");
    }
  }
  if (out.ids.empty()) throw G2oError(path + ": no VERTEX_SE3:QUAT");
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

G2oGraph read_g2o(const std::filesystem::path& path) {
  return parse_g2o(read_whole_file<G2oError>(path), path.string());
}

void write_g2o(const std::filesystem::path& path, const G2oGraph& g) {
  const auto& G = g.graph;
  if (g.ids.size() != G.T_world_node.size())
    throw G2oError(path.string() + ": " + std::to_string(g.ids.size()) + " ids for " +
                   std::to_string(G.T_world_node.size()) + " nodes");
  std::ostringstream out;
  out.precision(17);
  auto pose = [&](const Eigen::Isometry3d& T) {
    const Eigen::Quaterniond q(T.linear());
    out << T.translation().x() << ' ' << T.translation().y() << ' ' << T.translation().z() << ' ' << q.x() << ' '
        << q.y() << ' ' << q.z() << ' ' << q.w();
  };
  for (std::size_t i = 0; i < G.T_world_node.size(); ++i) {
    if (!G.T_world_node[i].matrix().allFinite())
      throw G2oError(path.string() + ": vertex " + std::to_string(g.ids[i]) + " has a non-finite pose");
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
  AtomicFile<G2oError> file(path);
  file.write(out.str());
  file.commit();
}

}  // namespace vantage::io
