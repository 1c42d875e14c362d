#include "kernels/slam/pose_graph.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <amd.h>
#include <omp.h>
#include <Eigen/Cholesky>
#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include "kernels/core/parallel.hpp"

namespace vantage::slam {
namespace {

// CHOLMOD's supernodal factorisation opens OpenMP regions (a team of four per
// large supernode update). Beside TBB's threads they cost more than they give
// (bench_slam BM_ParkingGarage, supernodal: about 90 ms with them, 50 ms
// without). max-active-levels is an ICV of the calling thread's data
// environment (OpenMP 5.0, as libgomp implements it): set to 0 for the call,
// it makes CHOLMOD's regions serial on this thread only, nowhere else in the
// process, and the thread's own value comes back on return.
class SerialOpenMpScope {
 public:
  SerialOpenMpScope() : saved_(omp_get_max_active_levels()) { omp_set_max_active_levels(0); }
  ~SerialOpenMpScope() { omp_set_max_active_levels(saved_); }
  SerialOpenMpScope(const SerialOpenMpScope&) = delete;
  SerialOpenMpScope& operator=(const SerialOpenMpScope&) = delete;

 private:
  int saved_;
};

}  // namespace

EdgeLinearisation edge_residual(const Eigen::Isometry3d& T_world_from, const Eigen::Isometry3d& T_world_to,
                                const PoseEdge& e) {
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

PriorLinearisation prior_residual(const Eigen::Isometry3d& T_world_node, const NodePrior& prior) {
  PriorLinearisation L;
  L.r.head<3>() = T_world_node.translation() - prior.T_world_node.translation();
  L.r.tail<3>() = so3_log(prior.T_world_node.linear().transpose() * T_world_node.linear());
  // Log(Rm^T R Exp(dw)) = r_w + Jr^-1(r_w) dw to first order.
  L.J.setZero();
  L.J.block<3, 3>(0, 0).setIdentity();
  L.J.block<3, 3>(3, 3) = so3_right_jacobian_inv(L.r.tail<3>());
  return L;
}

Eigen::Isometry3d apply_increment(const Eigen::Isometry3d& T, const Vector6d& d) {
  Eigen::Isometry3d out = T;
  out.translation() += d.head<3>();
  out.linear() = T.linear() * so3_exp(d.tail<3>());
  return out;
}

void validate(const PoseGraph& g) {
  const std::size_t n = g.T_world_node.size();
  if (!g.fixed.empty() && g.fixed.size() != n)
    throw std::invalid_argument("pose graph: fixed has " + std::to_string(g.fixed.size()) + " flags for " +
                                std::to_string(n) + " nodes");
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const auto& e = g.edges[i];
    if (e.from >= n || e.to >= n || e.from == e.to)
      throw std::invalid_argument("pose graph: edge " + std::to_string(i) + " joins nodes " + std::to_string(e.from) +
                                  " and " + std::to_string(e.to) + " of " + std::to_string(n));
    if (!e.information.allFinite())
      throw std::invalid_argument("pose graph: edge " + std::to_string(i) + " has a non-finite information");
    if (!positive_semidefinite(e.information))
      throw std::invalid_argument("pose graph: edge " + std::to_string(i) +
                                  " has an information matrix that is not symmetric positive semi-definite");
  }
  for (std::size_t i = 0; i < g.priors.size(); ++i) {
    const auto& q = g.priors[i];
    const std::string what = "pose graph: prior " + std::to_string(i) + " (node " + std::to_string(q.node) + ")";
    if (q.node >= n) throw std::invalid_argument(what + " names a node of " + std::to_string(n));
    if (!q.T_world_node.matrix().allFinite()) throw std::invalid_argument(what + " has a non-finite pose");
    if (!q.information.allFinite()) throw std::invalid_argument(what + " has a non-finite information");
    if (!positive_semidefinite(q.information))
      throw std::invalid_argument(what + " has an information matrix that is not symmetric positive semi-definite");
  }
  for (std::size_t i = 0; i < n; ++i)
    if (!g.T_world_node[i].matrix().allFinite())
      throw std::invalid_argument("pose graph: node " + std::to_string(i) + " has a non-finite pose");
}

namespace {

// The residual alone (what chi2 needs), without the Jacobians.
Vector6d edge_error(const Eigen::Isometry3d& T_world_from, const Eigen::Isometry3d& T_world_to, const PoseEdge& e) {
  const Eigen::Matrix3d Rt = T_world_from.linear().transpose();
  Vector6d r;
  r.head<3>() = Rt * (T_world_to.translation() - T_world_from.translation()) - e.T_from_to.translation();
  r.tail<3>() = so3_log(Rt * T_world_to.linear() * e.T_from_to.linear().transpose());
  return r;
}

double chi2_of(const std::vector<Eigen::Isometry3d>& T, const std::vector<PoseEdge>& edges,
               const std::vector<NodePrior>& priors, std::size_t grain) {
  double total = par::reduce(
      edges.size(), grain, 0.0,
      [&](std::size_t begin, std::size_t end) {
        double s = 0.0;
        for (std::size_t i = begin; i < end; ++i) {
          const auto& e = edges[i];
          const Vector6d r = edge_error(T[e.from], T[e.to], e);
          s += r.dot(e.information * r);
        }
        return s;
      },
      [](double a, double b) { return a + b; });
  for (const auto& q : priors) {  // in order, after the edges
    const Vector6d r = prior_residual(T[q.node], q).r;
    total += r.dot(q.information * r);
  }
  return total;
}

// Fixed block-sparse layout of one triangle of H over the free nodes, in a
// fill-reducing order: AMD on the graph of 6x6 blocks (one vertex per node),
// so CHOLMOD factors in natural order and never permutes H again. CHOLMOD
// takes, without a transpose (a fresh copy of H per factorisation), the upper
// triangle for its simplicial and the lower triangle for its supernodal
// factorisation, so the layout is built for the triangle the factor needs.
// Entry (6c+ii, 6c+jj) of a diagonal block sits at diag_pos[6c+jj] + ii - jj.
struct Layout {
  bool upper = true;
  std::vector<int> var;                  // node -> free block index (AMD order), -1 if fixed
  std::vector<std::size_t> diag_pos;     // scalar column -> value index of its diagonal entry
  std::vector<std::size_t> off_start;    // scalar column -> value index of its first off-diagonal entry
  std::vector<std::ptrdiff_t> edge_off;  // edge -> offset of its off-diagonal block in the column, -1 none
  Eigen::SparseMatrix<double> H;
};

// Free nodes in AMD order on the block graph: node -> block index, -1 if fixed.
std::vector<int> block_order(const PoseGraph& g) {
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
  if (Ai.empty()) {  // no edge between free nodes (e.g. one node with its prior): AMD refuses an empty pattern
    for (int c = 0; c < free; ++c) order[static_cast<std::size_t>(c)] = c;
  } else if (amd_order(free, Ap.data(), Ai.data(), order.data(), nullptr, nullptr) < AMD_OK) {
    throw std::runtime_error("pose graph: AMD ordering failed");
  }
  std::vector<int> var(n, -1);
  for (int k = 0; k < free; ++k)
    var[static_cast<std::size_t>(node_of_free[static_cast<std::size_t>(order[static_cast<std::size_t>(k)])])] = k;
  return var;
}

Layout make_layout(const PoseGraph& g, std::vector<int> var, bool upper) {
  Layout L;
  L.upper = upper;
  L.var = std::move(var);
  int free = 0;
  for (int v : L.var) free = std::max(free, v + 1);
  // Block column c -> the other block rows of that triangle (< c upper, > c lower).
  std::vector<std::vector<int>> rows(static_cast<std::size_t>(free));
  for (const auto& e : g.edges) {
    const int a = L.var[e.from], b = L.var[e.to];
    if (a < 0 || b < 0 || a == b) continue;
    const auto [col, row] =
        upper ? std::pair{std::max(a, b), std::min(a, b)} : std::pair{std::min(a, b), std::max(a, b)};
    rows[static_cast<std::size_t>(col)].push_back(row);
  }
  for (auto& r : rows) {
    std::sort(r.begin(), r.end());
    r.erase(std::unique(r.begin(), r.end()), r.end());
  }
  const Eigen::Index dim = 6 * free;
  L.diag_pos.assign(static_cast<std::size_t>(dim), 0);
  L.off_start.assign(static_cast<std::size_t>(dim), 0);
  std::size_t nnz = 0;
  for (int c = 0; c < free; ++c) {
    const std::size_t off = 6 * rows[static_cast<std::size_t>(c)].size();
    for (int jj = 0; jj < 6; ++jj) {
      const auto col = static_cast<std::size_t>(6 * c + jj);
      const auto diag_len = static_cast<std::size_t>(upper ? jj + 1 : 6 - jj);
      // Rows ascending: upper = off-diagonal blocks, then 6c .. 6c+jj;
      // lower = 6c+jj .. 6c+5, then the off-diagonal blocks.
      L.off_start[col] = upper ? nnz : nnz + diag_len;
      L.diag_pos[col] = upper ? nnz + off + diag_len - 1 : nnz;
      nnz += off + diag_len;
    }
  }
  L.H.resize(dim, dim);
  L.H.resizeNonZeros(static_cast<Eigen::Index>(nnz));
  int* outer = L.H.outerIndexPtr();
  int* inner = L.H.innerIndexPtr();
  std::size_t k = 0;
  for (int c = 0; c < free; ++c) {
    const auto& rc = rows[static_cast<std::size_t>(c)];
    for (int jj = 0; jj < 6; ++jj) {
      outer[6 * c + jj] = static_cast<int>(k);
      if (!upper)
        for (int ii = jj; ii < 6; ++ii) inner[k++] = 6 * c + ii;
      for (int r : rc)
        for (int ii = 0; ii < 6; ++ii) inner[k++] = 6 * r + ii;
      if (upper)
        for (int ii = 0; ii <= jj; ++ii) inner[k++] = 6 * c + ii;
    }
  }
  outer[dim] = static_cast<int>(nnz);
  std::fill(L.H.valuePtr(), L.H.valuePtr() + nnz, 0.0);
  L.edge_off.assign(g.edges.size(), -1);
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const int a = L.var[g.edges[i].from], b = L.var[g.edges[i].to];
    if (a < 0 || b < 0 || a == b) continue;
    const int col = upper ? std::max(a, b) : std::min(a, b);
    const int row = upper ? std::min(a, b) : std::max(a, b);
    const auto& rc = rows[static_cast<std::size_t>(col)];
    L.edge_off[i] = 6 * (std::lower_bound(rc.begin(), rc.end(), row) - rc.begin());
  }
  return L;
}

struct EdgeBlocks {
  Matrix6d Haa, Hbb, Hab;  // a = from, b = to
  Vector6d ga, gb;
};

}  // namespace

double chi2(const PoseGraph& g) {
  validate(g);
  return chi2_of(g.T_world_node, g.edges, g.priors, 256);
}

PoseGraphResult optimise(PoseGraph& g, const PoseGraphParams& p) {
  validate(g);
  const SerialOpenMpScope serial_openmp;
  PoseGraphResult res;
  const std::size_t grain = std::max<std::size_t>(p.grain, 1);
  res.chi2_initial = chi2_of(g.T_world_node, g.edges, g.priors, grain);
  res.chi2_final = res.chi2_initial;
  const bool supernodal = p.factorisation == CholmodFactorisation::supernodal;
  Layout L = make_layout(g, block_order(g), !supernodal);
  const Eigen::Index dim = L.H.rows();
  if (dim == 0 || (g.edges.empty() && g.priors.empty())) {
    res.converged = true;
    res.termination = "nothing to optimise";
    return res;
  }
  // H is summed straight into the matrix CHOLMOD reads; damping touches only
  // the diagonal, so the undamped diagonal is kept aside (h_diag), not a copy of H.
  double* h = L.H.valuePtr();
  const std::size_t nnz = static_cast<std::size_t>(L.H.nonZeros());
  Eigen::VectorXd grad(dim), diag(dim), h_diag(dim);
  std::vector<EdgeBlocks> blocks(g.edges.size());
  auto diag_index = [&](Eigen::Index c, int jj) { return L.diag_pos[static_cast<std::size_t>(6 * c + jj)]; };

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
    std::fill(h, h + nnz, 0.0);
    grad.setZero();
    auto add_diag = [&](int c, const Matrix6d& M) {
      for (int jj = 0; jj < 6; ++jj) {
        double* col = h + L.diag_pos[static_cast<std::size_t>(6 * c + jj)] - jj;
        for (int ii = L.upper ? 0 : jj; ii <= (L.upper ? jj : 5); ++ii) col[ii] += M(ii, jj);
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
      // The block of the stored triangle: H_{a b} = Hab if a is its row, else H_{b a} = Hab^T.
      const int c = L.upper ? std::max(a, b) : std::min(a, b);
      const Matrix6d M = c == b ? B.Hab : Matrix6d(B.Hab.transpose());
      for (int jj = 0; jj < 6; ++jj) {
        double* col = h + L.off_start[static_cast<std::size_t>(6 * c + jj)] + L.edge_off[i];
        for (int ii = 0; ii < 6; ++ii) col[ii] += M(ii, jj);
      }
    }
    for (const auto& q : g.priors) {  // in order, after the edges: diagonal blocks only
      const int a = L.var[q.node];
      if (a < 0) continue;
      const auto lin = prior_residual(g.T_world_node[q.node], q);
      const Matrix6d WJ = q.information * lin.J;
      add_diag(a, lin.J.transpose() * WJ);
      grad.segment<6>(6 * a) += WJ.transpose() * lin.r;
    }
    for (Eigen::Index c = 0; c < dim / 6; ++c)
      for (int jj = 0; jj < 6; ++jj) {
        h_diag(6 * c + jj) = h[diag_index(c, jj)];
        diag(6 * c + jj) = std::clamp(h_diag(6 * c + jj), 1e-6, 1e32);
      }
  };

  // One symbolic analysis (the pattern never changes), then one numeric
  // factorisation per LM step, in the order the layout already has.
  auto run = [&](auto& solver) {
    solver.cholmod().print = 0;  // a kernel writes nothing: failures come back as solver.info()
    solver.cholmod().nmethods = 1;
    solver.cholmod().method[0].ordering = CHOLMOD_NATURAL;
    solver.cholmod().postorder = 0;
    for (int k = 0; k < 3; ++k) {  // one merge rule at every width (see PoseGraphParams)
      solver.cholmod().nrelax[k] = static_cast<std::size_t>(std::max(p.supernode_always_merge_columns, 1));
      solver.cholmod().zrelax[k] = p.supernode_max_zero_fraction;
    }
    solver.analyzePattern(L.H);
    if (solver.info() != Eigen::Success) {
      res.termination = "CHOLMOD symbolic analysis failed";
      return;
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
      for (Eigen::Index c = 0; c < dim / 6; ++c)
        for (int jj = 0; jj < 6; ++jj) h[diag_index(c, jj)] = h_diag(6 * c + jj) + lambda * diag(6 * c + jj);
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
      const double trial_cost = chi2_of(trial, g.edges, g.priors, grain);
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
    res.chi2_final = cost;
  };
  if (supernodal) {
    Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower> solver;
    run(solver);
  } else {
    Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Upper> solver;
    solver.setMode(Eigen::CholmodLDLt);  // CHOLMOD's simplicial LDL^T, kept as LDL^T
    run(solver);
  }
  if (res.termination.empty()) res.termination = "iteration limit";
  return res;
}

}  // namespace vantage::slam
