// InitializeOrientationFirst (initialization.h): two sparse linear least-squares solves.
#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <cmath>
#include <vector>

#include "slam/graph/initialization.h"
#include "slam/graph/spanning_forest.h"

namespace tagfleet::slam {
namespace {

constexpr ptrdiff_t kFixed = -1;

// Normal equations of Σ (x_j − x_i − d)ᵀ W (x_j − x_i − d) + Σ (x_i − d)ᵀ W (x_i − d) over the
// free nodes' D-vectors; fixed nodes contribute their values to the right-hand side.
template <int D>
class NormalEquations {
 public:
  using Vec = Eigen::Matrix<double, D, 1>;
  using Mat = Eigen::Matrix<double, D, D>;

  NormalEquations(const std::vector<ptrdiff_t>& var_of_node, size_t num_vars,
                  const std::vector<Vec>& fixed_value)
      : var_(var_of_node), fixed_(fixed_value), b_(Eigen::VectorXd::Zero(D * num_vars)) {}

  void AddRelative(size_t i, size_t j, const Mat& w, const Vec& d) {
    const ptrdiff_t vi = var_[i], vj = var_[j];
    if (vi == kFixed && vj == kFixed) return;
    if (vi == kFixed) {
      AddBlock(vj, vj, w);
      b_.template segment<D>(D * vj) += w * (fixed_[i] + d);
    } else if (vj == kFixed) {
      AddBlock(vi, vi, w);
      b_.template segment<D>(D * vi) += w * (fixed_[j] - d);
    } else {
      AddBlock(vi, vi, w);
      AddBlock(vj, vj, w);
      AddBlock(vi, vj, -w);
      AddBlock(vj, vi, -w);
      b_.template segment<D>(D * vi) -= w * d;
      b_.template segment<D>(D * vj) += w * d;
    }
  }

  void AddAbsolute(size_t i, const Mat& w, const Vec& d) {
    const ptrdiff_t vi = var_[i];
    if (vi == kFixed) return;
    AddBlock(vi, vi, w);
    b_.template segment<D>(D * vi) += w * d;
  }

  bool Solve(Eigen::VectorXd& x) const {
    if (b_.size() == 0) return true;
    Eigen::SparseMatrix<double> h(b_.size(), b_.size());
    h.setFromTriplets(triplets_.begin(), triplets_.end());
    const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(h);
    if (ldlt.info() != Eigen::Success) return false;
    x = ldlt.solve(b_);
    return ldlt.info() == Eigen::Success && x.allFinite();
  }

 private:
  void AddBlock(ptrdiff_t r, ptrdiff_t c, const Mat& m) {
    for (int a = 0; a < D; ++a) {
      for (int b = 0; b < D; ++b) triplets_.emplace_back(D * r + a, D * c + b, m(a, b));
    }
  }

  const std::vector<ptrdiff_t>& var_;
  const std::vector<Vec>& fixed_;
  Eigen::VectorXd b_;
  std::vector<Eigen::Triplet<double>> triplets_;
};

double HeadingWeight(const Eigen::Matrix3d& information) {
  return 1.0 / information.inverse()(2, 2);
}

double UnwrapNear(double measured_rad, double reference_rad) {
  return measured_rad + 2.0 * M_PI * std::round((reference_rad - measured_rad) / (2.0 * M_PI));
}

// The translation error that minimises the edge's χ² given its heading error e_θ.
Eigen::Vector2d BestTranslationError(const Eigen::Matrix3d& information, double e_theta) {
  const Eigen::Matrix2d omega_xy = information.topLeftCorner<2, 2>();
  return -omega_xy.ldlt().solve(information.topRightCorner<2, 1>() * e_theta);
}

}  // namespace

Status InitializeOrientationFirst(PoseGraph& graph) {
  const size_t n = graph.num_nodes();
  const auto& edges = graph.edges();
  std::vector<ptrdiff_t> var(n, kFixed);
  size_t num_vars = 0;
  for (size_t i = 0; i < n; ++i) {
    if (graph.AnchorOf(i) != i) var[i] = static_cast<ptrdiff_t>(num_vars++);
  }

  // Unwrapped headings along the spanning tree, the reference for unwrapping every measurement.
  const SpanningForest forest = BuildSpanningForest(graph);
  std::vector<Eigen::Matrix<double, 1, 1>> tree_theta(n);
  for (size_t i = 0; i < n; ++i) tree_theta[i](0) = graph.node(i).estimate.theta_rad;
  for (const size_t v : forest.order) {
    if (forest.prior_edge[v] != SpanningForest::kNone) {
      tree_theta[v](0) = edges[forest.prior_edge[v]].measurement.theta_rad;
    } else if (forest.parent_edge[v] != SpanningForest::kNone) {
      const GraphEdge& edge = edges[forest.parent_edge[v]];
      const size_t parent = edge.from == v ? edge.to : edge.from;
      tree_theta[v](0) =
          tree_theta[parent](0) + (edge.from == parent ? 1.0 : -1.0) * edge.measurement.theta_rad;
    }
  }

  NormalEquations<1> headings(var, num_vars, tree_theta);
  for (const GraphEdge& edge : edges) {
    const Eigen::Matrix<double, 1, 1> w(HeadingWeight(edge.information));
    const double z = edge.measurement.theta_rad;
    if (edge.kind == EdgeKind::kPrior) {
      headings.AddAbsolute(edge.from, w,
                           Eigen::Matrix<double, 1, 1>(UnwrapNear(z, tree_theta[edge.from](0))));
    } else {
      const double tree_delta = tree_theta[edge.to](0) - tree_theta[edge.from](0);
      headings.AddRelative(edge.from, edge.to, w,
                           Eigen::Matrix<double, 1, 1>(UnwrapNear(z, tree_delta)));
    }
  }
  Eigen::VectorXd theta_solution;
  if (!headings.Solve(theta_solution)) {
    return InternalError("orientation-first initialisation: heading system is singular");
  }
  std::vector<double> theta(n);
  for (size_t i = 0; i < n; ++i) {
    theta[i] = var[i] == kFixed ? tree_theta[i](0) : theta_solution(var[i]);
  }

  std::vector<Eigen::Vector2d> fixed_xy(n);
  for (size_t i = 0; i < n; ++i) fixed_xy[i] = graph.node(i).estimate.translation();
  NormalEquations<2> positions(var, num_vars, fixed_xy);
  for (const GraphEdge& edge : edges) {
    const Pose2& z = edge.measurement;
    const Eigen::Matrix2d omega_xy = edge.information.topLeftCorner<2, 2>();
    if (edge.kind == EdgeKind::kPrior) {
      const double e_theta = WrapAngle(theta[edge.from] - z.theta_rad);
      const Eigen::Matrix2d rz = z.rotation();
      positions.AddAbsolute(edge.from, rz * omega_xy * rz.transpose(),
                            z.translation() + rz * BestTranslationError(edge.information, e_theta));
    } else {
      const double e_theta = WrapAngle(theta[edge.to] - theta[edge.from] - z.theta_rad);
      // e_xy = M (tⱼ − tᵢ) − R_zᵀ t_z with M = R_zᵀ Rᵢᵀ, a rotation.
      const Eigen::Matrix2d m_t = Eigen::Rotation2Dd(theta[edge.from] + z.theta_rad).matrix();
      const Eigen::Matrix2d ri = Eigen::Rotation2Dd(theta[edge.from]).matrix();
      positions.AddRelative(
          edge.from, edge.to, m_t * omega_xy * m_t.transpose(),
          ri * z.translation() + m_t * BestTranslationError(edge.information, e_theta));
    }
  }
  Eigen::VectorXd xy_solution;
  if (!positions.Solve(xy_solution)) {
    return InternalError("orientation-first initialisation: position system is singular");
  }
  for (size_t i = 0; i < n; ++i) {
    if (var[i] == kFixed) continue;
    graph.SetEstimate(
        i, Pose2(xy_solution(2 * var[i]), xy_solution(2 * var[i] + 1), WrapAngle(theta[i])));
  }
  return Status::Ok();
}

}  // namespace tagfleet::slam
