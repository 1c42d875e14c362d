#include "kernels/planning/frontier.hpp"

#include <stdexcept>
#include <string>

namespace vantage::planning {

void frontier_cells(const CellsView& g, std::uint32_t col0, std::uint32_t row0, std::uint32_t col1, std::uint32_t row1,
                    const FrontierParams& p, std::vector<std::uint32_t>& out) {
  out.clear();
  if (!p.explorable.empty() && p.explorable.size() != g.size())
    throw std::invalid_argument("frontier_cells: explorable has " + std::to_string(p.explorable.size()) +
                                " cells, grid has " + std::to_string(g.size()));
  const std::uint32_t wc = col1 - col0, wr = row1 - row0;
  const std::size_t n = static_cast<std::size_t>(wc) * wr;
  auto cell_of = [&](std::size_t w) {
    return (row0 + static_cast<std::uint32_t>(w / wc)) * g.geometry.cols + col0 + static_cast<std::uint32_t>(w % wc);
  };
  const double blind2 = p.blind_radius_m * p.blind_radius_m;
  auto unknown = [&](std::uint32_t cell) {
    if (g.count[cell] > 0 || (!p.explorable.empty() && !p.explorable[cell])) return false;
    const double dx = g.geometry.centre_x(cell) - p.robot_x, dy = g.geometry.centre_y(cell) - p.robot_y;
    return !(dx * dx + dy * dy <= blind2);  // the robot's own blind disk is no frontier
  };
  // Size of each unknown cell's 4-connected region (flood fill, window only).
  std::vector<std::uint32_t> region(n, 0), stack, members;
  std::vector<std::uint8_t> large(1, 0);  // per region id (1-based)
  for (std::size_t s = 0; s < n; ++s) {
    if (region[s] != 0 || !unknown(cell_of(s))) continue;
    const auto id = static_cast<std::uint32_t>(large.size());
    large.push_back(0);
    bool edge = false;
    members.clear();
    stack.assign(1, static_cast<std::uint32_t>(s));
    region[s] = id;
    while (!stack.empty()) {
      const std::uint32_t w = stack.back();
      stack.pop_back();
      members.push_back(w);
      const std::uint32_t c = w % wc, r = w / wc;
      if (c == 0 || r == 0 || c + 1 == wc || r + 1 == wr) edge = true;
      const std::uint32_t nb[4] = {c > 0 ? w - 1 : w, c + 1 < wc ? w + 1 : w, r > 0 ? w - wc : w,
                                   r + 1 < wr ? w + wc : w};
      for (const std::uint32_t v : nb)
        if (v != w && region[v] == 0 && unknown(cell_of(v))) {
          region[v] = id;
          stack.push_back(v);
        }
    }
    large[id] = edge || members.size() >= p.min_unknown_cells;
  }
  for (std::size_t w = 0; w < n; ++w) {
    const std::uint32_t cell = cell_of(w);
    if (g.count[cell] == 0 || !(g.nav[cell] > p.min_navigability)) continue;
    const std::uint32_t c = static_cast<std::uint32_t>(w % wc), r = static_cast<std::uint32_t>(w / wc);
    const std::size_t nb[4] = {c > 0 ? w - 1 : w, c + 1 < wc ? w + 1 : w, r > 0 ? w - wc : w, r + 1 < wr ? w + wc : w};
    for (const std::size_t v : nb)
      if (v != w && region[v] != 0 && large[region[v]]) {
        out.push_back(cell);
        break;
      }
  }
}

}  // namespace vantage::planning
