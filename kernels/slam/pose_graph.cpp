#include "kernels/slam/pose_graph.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>
#include <amd.h>

#include "kernels/core/parallel.hpp"

namespace vantage::slam {

EdgeLinearisation edge_residual(const Eigen::Isometry3d& T_world_from,
                                const Eigen::Isometry3d& T_world_to, const PoseEdge& e) {
  const Eigen::Matrix3d Ra = T_world_from.linear();
  const Eigen::Matrix3d Rb = T_world_to.linear();
  const Eigen::Matrix3d Rm = e.T_from_to.linear();
  const Eigen::Vector3d v = Ra.transpose() * (T_world_to.translation() - T_world_from.translation());
  const Eigen::Matrix3d E = Ra.transpose() * Rb * Rm.transpose();
  EdgeLinearisation L;
  L.r.head<3>() = v - e.T_from_to.translation();
  L.r.tail<3>() = so3_log(E);
  const Eigen::Matrix3d Jinv = so3_right_jacobian_inv(L.r.tail<3>());
  L.J_from.setZero();
  L.J_to.setZero();
  // d r_t: -Ra^T dp_from + [v]x dw_from + Ra^T dp_to.
  L.J_from.block<3, 3>(0, 0) = -Ra.transpose();
  L.J_from.block<3, 3>(0, 3) = skew(v);
  L.J_to.block<3, 3>(0, 0) = Ra.transpose();
  // d r_w: Exp(-dw_from) E = E Exp(-E^T dw_from); E' = E Exp(Rm dw_to).
  L.J_from.block<3, 3>(3, 3) = -Jinv * E.transpose();
  L.J_to.block<3, 3>(3, 3) = Jinv * Rm;
  return L;
}

Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& T, const Vector6d& d) {
  Eigen::Isometry3d out = T;
  out.translation() += d.head<3>();
  out.linear() = T.linear() * so3_exp(d.tail<3>());
  return out;
}

namespace {

void check(const PoseGraph& g) {
  const std::size_t n = g.T_world_node.size();
  if (!g.fixed.empty() && g.fixed.size() != n)
    throw std::invalid_argument("pose graph: fixed has " + std::to_string(g.fixed.size()) +
                                " flags for " + std::to_string(n) + " nodes");
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    if (e.from >= n || e.to >= n || e.from == e.to)
      throw std::invalid_argument("pose graph: edge " + std::to_string(i) + " joins nodes " +
                                  std::to_string(e.from) + " and " + std::to_string(e.to) +
                                  " of " + std::to_string(n));
    if (!e.information.allFinite())
      throw std::invalid_argument("pose graph: edge " + std::to_string(i) + " has a non-finite information");
  }
}

double chi2_of(const std::vector<Eigen::Isometry3d>& T, const std::vector<PoseEdge>& edges,
               std::size_t grain) {
  return par::reduce(
      edges.size(), grain, 0.0,
      [&](std::size_t begin, std::size_t end) {
        double s = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
          const auto& e = edges[i];
          const Vector6d r = edge_residual(T[e.from], T[e.to], e).r;
          s += r.dot(e.information * r);
        }
        return s;
      },
      [](double a, double b) { return a + b; });
}

// Fixed block-sparse layout of the upper triangle of H over the free nodes,
// in a fill-reducing order: AMD on the graph of 6x6 blocks (one vertex per
// node), so CHOLMOD factors in natural order and never permutes H again.
struct Layout {
  std::vector<int> var;                  // node -> free block index (AMD order), -1 if fixed
  std::vector<std::size_t> col_start;    // scalar column -> value index of its first entry
  std::vector<std::size_t> diag_row0;    // free block c -> offset of row 6c in its columns
  std::vector<std::ptrdiff_t> edge_off;  // edge -> offset of its off-diagonal block in the column, -1 none
  Eigen::SparseMatrix<double> H;
};

Layout make_layout(const PoseGraph& g) {
  Layout L;
  const std::size_t n = g.T_world_node.size();
  std::vector<int> node_of_free;
  std::vector<int> free_of_node(n, -1);
  for (std::size_t i = 0; i < n; ++i) {
    const bool is_fixed = g.fixed.empty() ? i == 0 : g.fixed[i] != 0;
    if (!is_fixed) {
      free_of_node[i] = static_cast<int>(node_of_free.size());
      node_of_free.push_back(static_cast<int>(i));
    }
  }
  const int free = static_cast<int>(node_of_free.size());
  // Block adjacency (both triangles, no diagonal) for AMD.
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(free));
  for (const auto& e : g.edges) {
    const int a = free_of_node[e.from], b = free_of_node[e.to];
    if (a < 0 || b < 0 || a == b) continue;
    adj[static_cast<std::size_t>(a)].push_back(b);
    adj[static_cast<std::size_t>(b)].push_back(a);
  }
  std::vector<std::int32_t> Ap(static_cast<std::size_t>(free) + 1, 0), Ai;
  for (int c = 0; c < free; ++c) {
    auto& a = adj[static_cast<std::size_t>(c)];
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
    Ai.insert(Ai.end(), a.begin(), a.end());
    Ap[static_cast<std::size_t>(c) + 1] = static_cast<std::int32_t>(Ai.size());
  }
  std::vector<std::int32_t> order(static_cast<std::size_t>(free));
  if (free > 0 && amd_order(free, Ap.data(), Ai.data(), order.data(), nullptr, nullptr) < AMD_OK)
    throw std::runtime_error("pose graph: AMD ordering failed");
  L.var.assign(n, -1);
  for (int k = 0; k < free; ++k)
    L.var[static_cast<std::size_t>(node_of_free[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])])] = k;

  std::vector<std::vector<int>> rows(static_cast<std::size_t>(free));  // block column -> block rows < c
  for (const auto& e : g.edges) {
    const int a = L.var[e.from], b = L.var[e.to];
    if (a < 0 || b < 0 || a == b) continue;
    rows[static_cast<std::size_t>(std::max(a, b))].push_back(std::min(a, b));
  }
  for (auto& r : rows) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  const Eigen::Index dim = 6 * free;
  L.col_start.assign(static_cast<std::size_t>(dim) + 1, 0);
  L.diag_row0.assign(static_cast<std::size_t>(free), 0);
  std::size_t nnz = 0;
  for (int c = 0; c < free; ++c) {
    const auto& rc = rows[static_cast<std::size_t>(c)];
    L.diag_row0[static_cast<std::size_t>(c)] = 6 * rc.size();
    for (int jj = 0; jj < 6; ++jj) {
      L.col_start[static_cast<std::size_t>(6 * c + jj)] = nnz;
      nnz += 6 * rc.size() + static_cast<std::size_t>(jj + 1);
    }
  }
  L.col_start[static_cast<std::size_t>(dim)] = nnz;
  // Compressed column storage written directly: per column the off-diagonal
  // blocks' rows (ascending), then the diagonal block's rows 6c .. 6c+jj.
  L.H.resize(dim, dim);
  L.H.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = L.H.outerIndexPtr();
  int* inner = L.H.innerIndexPtr();
  for (int c = 0; c < free; ++c) {
    const auto& rc = rows[static_cast<std::size_t>(c)];
    for (int jj = 0; jj < 6; ++jj) {
      const int col = 6 * c + jj;
      std::size_t k = L.col_start[static_cast<std::size_t>(col)];
      outer[col] = static_cast<int>(k);
      for (int r : rc)
        for (int ii = 0; ii < 6; ++ii) inner[k++] = 6 * r + ii;
      for (int ii = 0; ii <= jj; ++ii) inner[k++] = 6 * c + ii;
    }
  }
  outer[dim] = static_cast<int>(nnz);
  std::fill(L.H.valuePtr(), L.H.valuePtr() + nnz, 0.0);
  L.edge_off.assign(g.edges.size(), -1);
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const int a = L.var[g.edges[i].from], b = L.var[g.edges[i].to];
    if (a < 0 || b < 0 || a == b) continue;
    const auto& rc = rows[static_cast<std::size_t>(std::max(a, b))];
    const auto m = std::lower_bound(rc.begin(), rc.end(), std::min(a, b)) - rc.begin();
    L.edge_off[i] = 6 * m;
  }
  return L;
}

struct EdgeBlocks {
  Matrix6d Haa, Hbb, Hab;  // a = from, b = to
  Vector6d ga, gb;
};

}  // namespace

double chi2(const PoseGraph& g) {
  check(g);
  return chi2_of(g.T_world_node, g.edges, 256);
}

PoseGraphResult optimise(PoseGraph& g, const PoseGraphParams& p) {
  check(g);
  PoseGraphResult res;
  const std::size_t grain = std::max<std::size_t>(p.grain, 1);
  res.chi2_initial = chi2_of(g.T_world_node, g.edges, grain);
  res.chi2_final = res.chi2_initial;
  Layout L = make_layout(g);
  const Eigen::Index dim = L.H.rows();
  if (dim == 0 || g.edges.empty()) {
    res.converged = true;
    res.termination = "nothing to optimise";
    return res;
  }
  double* values = L.H.valuePtr();
  const std::size_t nnz = static_cast<std::size_t>(L.H.nonZeros());
  std::vector<double> h(nnz);
  Eigen::VectorXd grad(dim), diag(dim);
  std::vector<EdgeBlocks> blocks(g.edges.size());
  auto diag_index = [&](Eigen::Index c, int jj) {
    return L.col_start[static_cast<std::size_t>(6 * c + jj)] + L.diag_row0[static_cast<std::size_t>(c)] +
           static_cast<std::size_t>(jj);
  };

  // H = sum J^T W J and g = J^T W r over edges: blocks in parallel, summed in edge order.
  auto linearise = [&]() {
    par::for_each(g.edges.size(), grain, [&](std::size_t i) {
      const auto& e = g.edges[i];
      const auto lin = edge_residual(g.T_world_node[e.from], g.T_world_node[e.to], e);
      const Matrix6d WJa = e.information * lin.J_from;
      const Matrix6d WJb = e.information * lin.J_to;
      const Vector6d Wr = e.information * lin.r;
      auto& B = blocks[i];
      B.Haa.noalias() = lin.J_from.transpose() * WJa;
      B.Hbb.noalias() = lin.J_to.transpose() * WJb;
      B.Hab.noalias() = lin.J_from.transpose() * WJb;
      B.ga.noalias() = lin.J_from.transpose() * Wr;
      B.gb.noalias() = lin.J_to.transpose() * Wr;
    });
    std::fill(h.begin(), h.end(), 0.0);
    grad.setZero();
    auto add_diag = [&](int c, const Matrix6d& M) {
      for (int jj = 0; jj < 6; ++jj) {
        const std::size_t base = L.col_start[static_cast<std::size_t>(6 * c + jj)] + L.diag_row0[static_cast<std::size_t>(c)];
        for (int ii = 0; ii <= jj; ++ii) h[base + static_cast<std::size_t>(ii)] += M(ii, jj);
      }
    };
    for (std::size_t i = 0; i < g.edges.size(); ++i) {
      const int a = L.var[g.edges[i].from], b = L.var[g.edges[i].to];
      const auto& B = blocks[i];
      if (a >= 0) {
        add_diag(a, B.Haa);
        grad.segment<6>(6 * a) += B.ga;
      }
      if (b >= 0) {
        add_diag(b, B.Hbb);
        grad.segment<6>(6 * b) += B.gb;
      }
      if (L.edge_off[i] < 0) continue;
      // Upper block (row node < column node): H_{a b} = Hab if a < b, else H_{b a} = Hab^T.
      const int c = std::max(a, b);
      const Matrix6d M = a < b ? B.Hab : Matrix6d(B.Hab.transpose());
      for (int jj = 0; jj < 6; ++jj) {
        const std::size_t base = L.col_start[static_cast<std::size_t>(6 * c + jj)] + static_cast<std::size_t>(L.edge_off[i]);
        for (int ii = 0; ii < 6; ++ii) h[base + static_cast<std::size_t>(ii)] += M(ii, jj);
      }
    }
    for (Eigen::Index c = 0; c < dim / 6; ++c)
      for (int jj = 0; jj < 6; ++jj)
        diag(6 * c + jj) = std::clamp(h[diag_index(c, jj)], 1e-6, 1e32);
  };

  // Supernodal LL^T of the upper triangle, in the order the layout already has.
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Upper> solver;
  solver.cholmod().nmethods = 1;
  solver.cholmod().method[0].ordering = CHOLMOD_NATURAL;
  solver.cholmod().postorder = 0;
  solver.analyzePattern(L.H);
  if (solver.info() != Eigen::Success) {
    res.termination = "CHOLMOD symbolic analysis failed";
    return res;
  }

  double cost = res.chi2_initial;
  res.chi2_history.push_back(cost);
  double lambda = p.initial_lambda, nu = 2.0;
  linearise();
  std::vector<Eigen::Isometry3d> trial(g.T_world_node.size());
  for (int it = 0; it < p.max_iterations; ++it) {
    if (grad.lpNorm<Eigen::Infinity>() < p.gradient_tolerance) {
      res.converged = true;
      res.termination = "gradient tolerance";
      break;
    }
    std::copy(h.begin(), h.end(), values);
    for (Eigen::Index c = 0; c < dim / 6; ++c)
      for (int jj = 0; jj < 6; ++jj)
        values[diag_index(c, jj)] += lambda * diag(6 * c + jj);
    solver.factorize(L.H);
    ++res.iterations;
    if (solver.info() != Eigen::Success) {
      lambda *= nu;
      nu *= 2.0;
      continue;
    }
    // chi2 = 2 F with F = 1/2 sum r^T W r; solve (H + lambda D) dx = -g for F.
    const Eigen::VectorXd dx = solver.solve(-grad);
    double x_norm = 0.0;
    for (const auto& T : g.T_world_node) x_norm += T.translation().squaredNorm();
    if (dx.norm() <= p.parameter_tolerance * (std::sqrt(x_norm) + p.parameter_tolerance)) {
      res.converged = true;
      res.termination = "parameter tolerance";
      break;
    }
    for (std::size_t i = 0; i < trial.size(); ++i) {
      const int v = L.var[i];
      trial[i] = v < 0 ? g.T_world_node[i] : apply_increment(g.T_world_node[i], dx.segment<6>(6 * v));
    }
    const double trial_cost = chi2_of(trial, g.edges, grain);
    // Predicted decrease of F: -g.dx - dx^T H dx / 2 = (lambda dx^T D dx - g.dx) / 2.
    const double predicted = 0.5 * (lambda * dx.dot(diag.cwiseProduct(dx)) - grad.dot(dx));
    const double rho = predicted > 0.0 ? 0.5 * (cost - trial_cost) / predicted : -1.0;
    if (std::isfinite(trial_cost) && rho > 0.0) {
      const double decrease = cost - trial_cost;
      g.T_world_node.swap(trial);
      cost = trial_cost;
      res.chi2_history.push_back(cost);
      ++res.accepted;
      lambda *= std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * rho - 1.0, 3));
      nu = 2.0;
      if (decrease <= p.function_tolerance * (cost + decrease)) {
        res.converged = true;
        res.termination = "function tolerance";
        break;
      }
      linearise();
    } else {
      lambda *= nu;
      nu *= 2.0;
    }
  }
  if (res.termination.empty()) res.termination = "iteration limit";
  res.chi2_final = cost;
  return res;
}

}  // namespace vantage::slam
