#include "kernels/planning/path_cost.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <utility>

namespace vantage::planning {
namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
constexpr int dcol[8] = {1, 1, 0, -1, -1, -1, 0, 1};
constexpr int drow[8] = {0, 1, 1, 1, 0, -1, -1, -1};

double heading_turn(int from, int to) {
  int d = std::abs(from - to);
  d = std::min(d, 8 - d);
  return d * (std::numbers::pi / 4.0);
}

}  // namespace

double turn_factor(double turn_rad, const PathCostParams& p) { return 1.0 + p.turn_gain * (1.0 - std::cos(turn_rad)); }

double step_cost(double d_ec, double turn_rad, double dh, float nav_next, const PathCostParams& p) {
  if (!(nav_next > p.min_navigability)) return inf;
  const double rise = std::abs(dh);
  if (std::atan2(rise, d_ec) > p.theta_max_rad) return inf;  // steeper than theta_max
  return d_ec * turn_factor(turn_rad, p) * (1.0 + rise / (d_ec * std::sin(p.theta_max_rad))) /
         nav_next;  // (23), as read in docs/decisions.md
}

double CostField::cell_cost(std::uint32_t cell) const {
  const std::uint32_t c = grid.col_of(cell), r = grid.row_of(cell);
  if (c < col0 || r < row0 || c >= col0 + cols || r >= row0 + rows) return inf;
  const std::size_t w = static_cast<std::size_t>(r - row0) * cols + (c - col0);
  double best = inf;
  for (int h = 0; h < 8; ++h) best = std::min(best, cost[w * 8 + h]);
  return best;
}

int CostField::arrival_heading(std::uint32_t cell) const {
  const std::uint32_t c = grid.col_of(cell), r = grid.row_of(cell);
  if (c < col0 || r < row0 || c >= col0 + cols || r >= row0 + rows) return -1;
  const std::size_t w = static_cast<std::size_t>(r - row0) * cols + (c - col0);
  int best = -1;
  for (int h = 0; h < 8; ++h)
    if (cost[w * 8 + h] < inf && (best < 0 || cost[w * 8 + h] < cost[w * 8 + best])) best = h;
  return best;
}

std::vector<std::uint32_t> CostField::path_to(std::uint32_t cell) const {
  std::vector<std::uint32_t> path;
  const int h = arrival_heading(cell);
  if (h < 0) return path;
  const std::uint32_t c = grid.col_of(cell), r = grid.row_of(cell);
  std::uint32_t s = ((r - row0) * cols + (c - col0)) * 8 + static_cast<std::uint32_t>(h);
  while (s != no_cell) {
    const std::uint32_t w = s / 8;
    path.push_back((row0 + w / cols) * grid.cols + col0 + w % cols);
    s = parent[s];
  }
  std::reverse(path.begin(), path.end());
  return path;
}

void trajectory_costs(const CellsView& g, const RobotOnGrid& robot, const PathCostParams& p,
                      std::span<const std::uint32_t> goals, CostField& out) {
  const GridGeometry& geo = g.geometry;
  if (!p.blocked.empty() && p.blocked.size() != geo.size())
    throw std::invalid_argument("trajectory_costs: blocked has " + std::to_string(p.blocked.size()) +
                                " cells, grid has " + std::to_string(geo.size()));
  out = CostField{};
  out.grid = geo;
  const std::uint32_t start = geo.cell_at(robot.x, robot.y);
  if (start == no_cell) return;
  const int reach = static_cast<int>(std::ceil(p.window_m / geo.cell_m));
  const int sc = static_cast<int>(geo.col_of(start)), sr = static_cast<int>(geo.row_of(start));
  const int c0 = std::max(0, sc - reach), r0 = std::max(0, sr - reach);
  const int c1 = std::min(static_cast<int>(geo.cols) - 1, sc + reach);
  const int r1 = std::min(static_cast<int>(geo.rows) - 1, sr + reach);
  out.col0 = static_cast<std::uint32_t>(c0);
  out.row0 = static_cast<std::uint32_t>(r0);
  out.cols = static_cast<std::uint32_t>(c1 - c0 + 1);
  out.rows = static_cast<std::uint32_t>(r1 - r0 + 1);
  const std::size_t wcells = static_cast<std::size_t>(out.cols) * out.rows;
  out.cost.assign(wcells * 8, inf);
  out.parent.assign(wcells * 8, no_cell);

  // Navigability and h_min per window cell; the robot's footprint is driven ground.
  std::vector<float> nav(wcells), hmin(wcells);
  for (std::uint32_t wr = 0; wr < out.rows; ++wr)
    for (std::uint32_t wc = 0; wc < out.cols; ++wc) {
      const std::uint32_t cell = (out.row0 + wr) * geo.cols + out.col0 + wc;
      const std::size_t w = static_cast<std::size_t>(wr) * out.cols + wc;
      nav[w] = g.nav[cell];
      hmin[w] = g.h_min[cell];
      const double dx = geo.centre_x(cell) - robot.x, dy = geo.centre_y(cell) - robot.y;
      // The robot stands on its own cell: whatever the few points the blind
      // cone lets through say (a stray low return, a drop's edge after the base
      // stopped a little off its target), it is driven ground at the robot's
      // height, or a robot parked on a poorly scanned cell could never leave.
      // The pose and the newest scan's points share one frame, so the robot's
      // height agrees with the cells it has just scanned around it. Cells of
      // the footprint that say nothing, unknown or holding only points that
      // are neither ground nor obstacle (C_nc 0.5: a few stray returns through
      // the blind cone), are driven ground too; a cell with obstacle or
      // ground points keeps its C_nc.
      const bool silent = g.count[cell] == 0 || (g.n_pf[cell] == 0 && g.n_po[cell] == 0);
      if (cell == start || (silent && std::hypot(dx, dy) <= p.footprint_m)) {
        nav[w] = 1.0f;
        hmin[w] = static_cast<float>(robot.ground_z);
      }
      if (!p.blocked.empty() && p.blocked[cell] && cell != start) nav[w] = 0.0f;  // refused by the base
    }
  std::vector<std::uint8_t> goal(wcells, 0);
  std::size_t goals_left = 0;
  for (const std::uint32_t cell : goals) {
    const std::uint32_t c = geo.col_of(cell), r = geo.row_of(cell);
    if (cell >= geo.size() || c < out.col0 || r < out.row0 || c >= out.col0 + out.cols || r >= out.row0 + out.rows)
      continue;
    const std::size_t w = static_cast<std::size_t>(r - out.row0) * out.cols + (c - out.col0);
    if (!goal[w]) ++goals_left;
    goal[w] = 1;
  }
  const bool stop_at_goals = !goals.empty();

  const double yaw8 = robot.yaw / (std::numbers::pi / 4.0);
  const int h0 = ((static_cast<int>(std::lround(yaw8)) % 8) + 8) % 8;
  const std::size_t ws = static_cast<std::size_t>(sr - r0) * out.cols + (sc - c0);
  out.start_state = static_cast<std::uint32_t>(ws * 8 + h0);
  out.cost[out.start_state] = 0.0;

  using Item = std::pair<double, std::uint32_t>;  // (cost, state): ties broken by state index
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  open.push({0.0, out.start_state});
  std::vector<std::uint8_t> done(wcells * 8, 0);
  auto passable = [&](int wc, int wr) {
    return wc >= 0 && wr >= 0 && wc < static_cast<int>(out.cols) && wr < static_cast<int>(out.rows) &&
           nav[static_cast<std::size_t>(wr) * out.cols + wc] > p.min_navigability;
  };
  while (!open.empty()) {
    const auto [d, s] = open.top();
    open.pop();
    if (done[s]) continue;
    done[s] = 1;
    ++out.settled;
    const std::uint32_t w = s / 8;
    const int h = static_cast<int>(s % 8);
    if (stop_at_goals && goal[w]) {
      goal[w] = 0;
      if (--goals_left == 0) break;
    }
    const int wc = static_cast<int>(w % out.cols), wr = static_cast<int>(w / out.cols);
    for (int k = 0; k < 8; ++k) {
      const int nc = wc + dcol[k], nr = wr + drow[k];
      if (!passable(nc, nr)) continue;
      const bool diagonal = (k % 2) == 1;
      if (diagonal && !(passable(wc + dcol[k], wr) && passable(wc, wr + drow[k]))) continue;
      const std::size_t nw = static_cast<std::size_t>(nr) * out.cols + nc;
      const double d_ec = geo.cell_m * (diagonal ? std::numbers::sqrt2 : 1.0);
      const double step = step_cost(d_ec, heading_turn(h, k), static_cast<double>(hmin[nw]) - hmin[w], nav[nw], p);
      if (!(step < inf)) continue;
      const std::uint32_t ns = static_cast<std::uint32_t>(nw * 8 + k);
      if (d + step < out.cost[ns]) {
        out.cost[ns] = d + step;
        out.parent[ns] = s;
        open.push({d + step, ns});
      }
    }
  }
}

}  // namespace vantage::planning
