#include "slam/graph/pairwise_consistency.h"

#include <Eigen/Dense>
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace tagfleet::slam {
namespace {

// One node's place on its robot's odometry chain: the chain's composed odometry up to the node
// and the variances accumulated along it.
struct ChainPoint {
  size_t chain = 0;
  Pose2 pose;              // Chain start to the node.
  double var_xy_m2 = 0.0;  // Σ of the edges' mean xy variance.
  double var_theta = 0.0;  // Σ of the edges' heading variance (rad²).
  double path_m = 0.0;     // Σ of the edges' translation length.
};

struct Odometry {
  Pose2 pose;  // From a to b.
  double var_xy_m2 = 0.0;
  double var_theta = 0.0;
};

Odometry Between(const ChainPoint& a, const ChainPoint& b) {
  Odometry o;
  o.pose = a.pose.Between(b.pose);
  const double dtheta = std::abs(b.var_theta - a.var_theta);
  const double length = std::abs(b.path_m - a.path_m);
  // Heading noise picked up along the chain displaces its end by up to the remaining path
  // length; spread evenly, that adds var_θ · L² / 3.
  o.var_xy_m2 = std::abs(b.var_xy_m2 - a.var_xy_m2) + dtheta * length * length / 3.0;
  o.var_theta = dtheta;
  return o;
}

struct Closure {
  size_t edge = 0;
  size_t from = 0, to = 0;
  Pose2 z;
  double var_xy_m2 = 0.0;
  double var_theta = 0.0;
};

void Variances(const Eigen::Matrix3d& information, double& var_xy_m2, double& var_theta) {
  const Eigen::Matrix3d cov = information.inverse();
  var_xy_m2 = 0.5 * (cov(0, 0) + cov(1, 1));
  var_theta = cov(2, 2);
}

std::vector<ChainPoint> Chains(const PoseGraph& graph) {
  std::vector<ChainPoint> points(graph.num_nodes());
  std::vector<size_t> order(graph.num_nodes());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(),
            [&](size_t a, size_t b) { return graph.node(a).key < graph.node(b).key; });
  size_t chains = 0;
  for (size_t k = 0; k < order.size(); ++k) {
    const size_t n = order[k];
    const NodeKey key = graph.node(n).key;
    const GraphEdge* odometry = nullptr;
    if (k > 0 && key.index > 0) {
      const size_t prev = order[k - 1];
      const NodeKey pk = graph.node(prev).key;
      if (pk.robot == key.robot && pk.index + 1 == key.index) {
        for (const size_t e : graph.EdgesOf(n)) {
          const GraphEdge& edge = graph.edges()[e];
          if (edge.kind == EdgeKind::kOdometry && edge.from == prev && edge.to == n) {
            odometry = &edge;
            break;
          }
        }
      }
    }
    if (odometry == nullptr) {
      points[n].chain = chains++;
      continue;
    }
    const ChainPoint& p = points[odometry->from];
    ChainPoint& c = points[n];
    c.chain = p.chain;
    c.pose = p.pose * odometry->measurement;
    double vxy = 0.0, vth = 0.0;
    Variances(odometry->information, vxy, vth);
    c.var_xy_m2 = p.var_xy_m2 + vxy;
    c.var_theta = p.var_theta + vth;
    c.path_m = p.path_m + odometry->measurement.translation().norm();
  }
  return points;
}

class Bitset {
 public:
  explicit Bitset(size_t n, bool value = false)
      : words_((n + 63) / 64, value ? ~uint64_t{0} : uint64_t{0}) {}
  bool test(size_t i) const { return (words_[i / 64] >> (i % 64)) & 1u; }
  void reset(size_t i) { words_[i / 64] &= ~(uint64_t{1} << (i % 64)); }
  void set(size_t i) { words_[i / 64] |= uint64_t{1} << (i % 64); }
  Bitset& operator&=(const Bitset& o) {
    for (size_t w = 0; w < words_.size(); ++w) words_[w] &= o.words_[w];
    return *this;
  }
  size_t CountAnd(const Bitset& o, size_t n) const {
    size_t count = 0;
    for (size_t w = 0; w < words_.size(); ++w) {
      uint64_t bits = words_[w] & o.words_[w];
      if (w == words_.size() - 1 && n % 64 != 0) bits &= (uint64_t{1} << (n % 64)) - 1;
      count += static_cast<size_t>(std::popcount(bits));
    }
    return count;
  }

 private:
  std::vector<uint64_t> words_;
};

}  // namespace

Status PairwiseConsistencyOptions::Validate() const {
  if (!(chi2_bound > 0.0) || !std::isfinite(chi2_bound))
    return InvalidArgumentError("pairwise consistency chi2_bound must be finite and > 0");
  if (max_seeds < 1) return InvalidArgumentError("pairwise consistency max_seeds must be >= 1");
  return Status::Ok();
}

StatusOr<PairwiseConsistencyResult> SelectPairwiseConsistentClosures(
    const PoseGraph& graph, const PairwiseConsistencyOptions& options) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  PairwiseConsistencyResult result;
  const std::vector<ChainPoint> chain = Chains(graph);
  std::vector<Closure> closures;
  for (size_t e = 0; e < graph.num_edges(); ++e) {
    const GraphEdge& edge = graph.edges()[e];
    if (edge.kind != EdgeKind::kLoopClosure) continue;
    Closure c{e, edge.from, edge.to, edge.measurement};
    Variances(edge.information, c.var_xy_m2, c.var_theta);
    closures.push_back(c);
  }
  const size_t n = closures.size();
  if (n == 0) return result;

  // consistent[i] has bit j set unless the pair (i, j) closes an odometry cycle over the bound.
  std::vector<Bitset> consistent(n, Bitset(n, true));
  for (size_t i = 0; i < n; ++i) {
    const Closure& ci = closures[i];
    const size_t cu = chain[ci.from].chain, cv = chain[ci.to].chain;
    for (size_t j = i + 1; j < n; ++j) {
      const Closure& cj = closures[j];
      size_t uj = cj.from, vj = cj.to;
      Pose2 zj = cj.z;
      const bool aligned = chain[uj].chain == cu && chain[vj].chain == cv;
      if (!aligned && !(chain[vj].chain == cu && chain[uj].chain == cv)) continue;
      if (!aligned) {
        std::swap(uj, vj);
        zj = zj.Inverse();
      }
      const Odometry ou = Between(chain[ci.from], chain[uj]);
      const Odometry ov = Between(chain[ci.to], chain[vj]);
      // vⱼ in uᵢ's frame, once through closure i and once through closure j.
      const Pose2 via_i = ci.z * ov.pose;
      const Pose2 via_j = ou.pose * zj;
      const Pose2 e = via_j.Between(via_i);
      const double var_xy = ci.var_xy_m2 + cj.var_xy_m2 + ou.var_xy_m2 + ov.var_xy_m2 +
                            ci.var_theta * ov.pose.translation().squaredNorm() +
                            ou.var_theta * zj.translation().squaredNorm();
      const double var_theta = ci.var_theta + cj.var_theta + ou.var_theta + ov.var_theta;
      const double dtheta = WrapAngle(e.theta_rad);
      const double chi2 = e.translation().squaredNorm() / var_xy + dtheta * dtheta / var_theta;
      ++result.pairs_tested;
      if (!(chi2 <= options.chi2_bound)) {
        ++result.pairs_inconsistent;
        consistent[i].reset(j);
        consistent[j].reset(i);
      }
    }
  }

  // Greedy maximum clique: from each seed, walk every closure in decreasing degree and take it
  // if it is consistent with all taken so far.
  const Bitset all(n, true);
  std::vector<size_t> degree(n);
  for (size_t i = 0; i < n; ++i) degree[i] = consistent[i].CountAnd(all, n);
  std::vector<size_t> order(n);
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return degree[a] > degree[b]; });
  std::vector<size_t> best;
  const size_t seeds = std::min(n, static_cast<size_t>(options.max_seeds));
  for (size_t s = 0; s < seeds; ++s) {
    const size_t seed = order[s];
    if (degree[seed] <= best.size()) break;  // No clique through it can be larger.
    Bitset candidates = consistent[seed];
    std::vector<size_t> clique{seed};
    for (const size_t u : order) {
      if (u == seed || !candidates.test(u)) continue;
      clique.push_back(u);
      candidates &= consistent[u];
    }
    if (clique.size() > best.size()) best = std::move(clique);
  }

  Bitset kept(n, false);
  for (const size_t i : best) kept.set(i);
  for (size_t i = 0; i < n; ++i) {
    if (kept.test(i)) {
      result.kept.push_back(closures[i].edge);
    } else {
      result.rejected.push_back(closures[i].edge);
      result.rejected_conflicts.push_back(best.size() - consistent[i].CountAnd(kept, n));
    }
  }
  return result;
}

}  // namespace tagfleet::slam
