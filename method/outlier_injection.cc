#include "method/outlier_injection.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <set>
#include <unordered_map>
#include <utility>

namespace tagfleet::method {
namespace {

using slam::NodeKey;
using slam::Pose2;

// Nodes with a true pose, hashed by 1 m cells of their true position.
class TruthIndex {
 public:
  TruthIndex(const slam::PoseGraph& graph, std::span<const std::optional<Pose2>> truth)
      : truth_(truth) {
    for (size_t n = 0; n < truth.size() && n < graph.num_nodes(); ++n) {
      if (!truth[n]) continue;
      known_.push_back(n);
      cells_[Cell(std::floor(truth[n]->x_m), std::floor(truth[n]->y_m))].push_back(n);
    }
  }
  const std::vector<size_t>& known() const { return known_; }
  const Pose2& pose(size_t n) const { return *truth_[n]; }
  // Nodes whose true position lies within `radius_m` of `p`, in increasing id.
  std::vector<size_t> Near(const Eigen::Vector2d& p, double radius_m) const {
    std::vector<size_t> out;
    const int64_t x0 = static_cast<int64_t>(std::floor(p.x() - radius_m));
    const int64_t x1 = static_cast<int64_t>(std::floor(p.x() + radius_m));
    const int64_t y0 = static_cast<int64_t>(std::floor(p.y() - radius_m));
    const int64_t y1 = static_cast<int64_t>(std::floor(p.y() + radius_m));
    for (int64_t x = x0; x <= x1; ++x) {
      for (int64_t y = y0; y <= y1; ++y) {
        const auto it = cells_.find(Cell(static_cast<double>(x), static_cast<double>(y)));
        if (it == cells_.end()) continue;
        for (const size_t n : it->second)
          if ((pose(n).translation() - p).norm() <= radius_m) out.push_back(n);
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  static int64_t Cell(double x, double y) {
    return (static_cast<int64_t>(x) << 32) ^ (static_cast<int64_t>(y) & 0xffffffff);
  }
  std::span<const std::optional<Pose2>> truth_;
  std::vector<size_t> known_;
  std::unordered_map<int64_t, std::vector<size_t>> cells_;
};

// The most common information matrix among the same-heading loop closures (every closure of a
// calibration bin carries that bin's), else among all closures.
std::optional<Eigen::Matrix3d> TypicalInformation(const slam::PoseGraph& graph) {
  for (const bool same_heading_only : {true, false}) {
    std::vector<std::pair<Eigen::Matrix3d, size_t>> counts;
    for (const slam::GraphEdge& e : graph.edges()) {
      if (e.kind != slam::EdgeKind::kLoopClosure) continue;
      if (same_heading_only && std::abs(slam::WrapAngle(e.measurement.theta_rad)) > M_PI / 2)
        continue;
      auto it = std::find_if(counts.begin(), counts.end(),
                             [&](const auto& c) { return c.first == e.information; });
      if (it == counts.end())
        counts.emplace_back(e.information, 1);
      else
        ++it->second;
    }
    if (counts.empty()) continue;
    // First of the most frequent, so that ties go to the earliest closure.
    return std::max_element(counts.begin(), counts.end(),
                            [](const auto& a, const auto& b) { return a.second < b.second; })
        ->first;
  }
  return std::nullopt;
}

class Injector {
 public:
  Injector(const slam::PoseGraph& graph, std::span<const std::optional<Pose2>> truth,
           const OutlierInjectionOptions& options, InjectionResult& result)
      : graph_(graph), index_(graph, truth), o_(options), result_(result), rng_(options.seed) {}

  Status Flips(size_t count) { return Singles(count, OutlierKind::kFlip); }
  Status Aliases(size_t count) { return Singles(count, OutlierKind::kAlias); }

  Status Groups(size_t count) {
    size_t made = 0;
    for (size_t attempt = 0; made < count && attempt < kAttemptsPerClosure * count; ++attempt) {
      const std::optional<size_t> b0 = RandomNode();
      if (!b0) return Status::Ok();
      const std::optional<size_t> a0 = AliasOf(*b0);
      if (!a0) continue;
      const Eigen::Vector2d offset =
          index_.pose(*a0).translation() - index_.pose(*b0).translation();
      const NodeKey k0 = graph_.node(*b0).key;
      const size_t want = std::min<size_t>(static_cast<size_t>(o_.group_size), count - made);
      std::vector<std::pair<size_t, size_t>> members{{*a0, *b0}};
      for (int step = 1; members.size() < want && step < 4 * o_.group_size; ++step) {
        const auto b =
            graph_.FindNode({k0.robot, k0.index + static_cast<uint32_t>(step * o_.group_stride)});
        if (!b || !Known(*b)) break;
        const Pose2& pb = index_.pose(*b);
        const Eigen::Vector2d target = pb.translation() + offset;
        std::optional<size_t> best;
        double best_d = o_.along_tolerance_m;
        for (const size_t a : index_.Near(target, o_.along_tolerance_m)) {
          if (!OtherPass(a, *b) || !SameHeading(a, *b) || used_.count(Pair(a, *b))) continue;
          const double d = (index_.pose(a).translation() - target).norm();
          if (d <= best_d) best_d = d, best = a;
        }
        if (best) members.emplace_back(*best, *b);
      }
      // A group of two is hardly a group; a lone wrong closure is the alias kind.
      if (members.size() < std::min<size_t>(3, want)) continue;
      for (const auto& [a, b] : members)
        TAGFLEET_RETURN_IF_ERROR(Add(a, b, OutlierKind::kGroup, next_group_));
      ++next_group_;
      made += members.size();
    }
    return Status::Ok();
  }

 private:
  static constexpr size_t kAttemptsPerClosure = 200;

  // known() is in increasing id.
  bool Known(size_t n) const {
    return std::binary_search(index_.known().begin(), index_.known().end(), n);
  }
  std::optional<size_t> RandomNode() {
    if (index_.known().empty()) return std::nullopt;
    std::uniform_int_distribution<size_t> pick(0, index_.known().size() - 1);
    return index_.known()[pick(rng_)];
  }
  bool OtherPass(size_t a, size_t b) const {
    const NodeKey ka = graph_.node(a).key, kb = graph_.node(b).key;
    if (ka.robot != kb.robot) return true;
    const uint32_t gap = ka.index > kb.index ? ka.index - kb.index : kb.index - ka.index;
    return gap >= o_.min_index_gap;
  }
  bool SameHeading(size_t a, size_t b) const {
    return std::abs(slam::WrapAngle(index_.pose(a).theta_rad - index_.pose(b).theta_rad)) <=
           o_.max_heading_rad;
  }
  static std::pair<size_t, size_t> Pair(size_t a, size_t b) {
    return {std::min(a, b), std::max(a, b)};
  }

  std::optional<size_t> Pick(const std::vector<size_t>& candidates) {
    if (candidates.empty()) return std::nullopt;
    std::uniform_int_distribution<size_t> pick(0, candidates.size() - 1);
    return candidates[pick(rng_)];
  }
  std::optional<size_t> SamePlaceOf(size_t b) {
    std::vector<size_t> c;
    for (const size_t a : index_.Near(index_.pose(b).translation(), o_.same_place_m))
      if (OtherPass(a, b) && SameHeading(a, b) && !used_.count(Pair(a, b))) c.push_back(a);
    return Pick(c);
  }
  std::optional<size_t> AliasOf(size_t b) {
    const Pose2& pb = index_.pose(b);
    std::vector<size_t> c;
    const double radius = std::hypot(o_.alias_max_m, o_.along_tolerance_m);
    for (const size_t a : index_.Near(pb.translation(), radius)) {
      if (!OtherPass(a, b) || !SameHeading(a, b) || used_.count(Pair(a, b))) continue;
      const Eigen::Vector2d d = pb.Between(index_.pose(a)).translation();
      if (std::abs(d.x()) <= o_.along_tolerance_m && std::abs(d.y()) >= o_.alias_min_m &&
          std::abs(d.y()) <= o_.alias_max_m)
        c.push_back(a);
    }
    return Pick(c);
  }

  Status Singles(size_t count, OutlierKind kind) {
    size_t made = 0;
    for (size_t attempt = 0; made < count && attempt < kAttemptsPerClosure * count; ++attempt) {
      const std::optional<size_t> b = RandomNode();
      if (!b) return Status::Ok();
      const std::optional<size_t> a = kind == OutlierKind::kFlip ? SamePlaceOf(*b) : AliasOf(*b);
      if (!a) continue;
      TAGFLEET_RETURN_IF_ERROR(Add(*a, *b, kind, -1));
      ++made;
    }
    return Status::Ok();
  }

  Status Add(size_t a, size_t b, OutlierKind kind, int group) {
    // Older node first, as the pipeline adds its closures (match, then query).
    const NodeKey ka = graph_.node(a).key, kb = graph_.node(b).key;
    const bool a_first = ka.robot != kb.robot || ka.index < kb.index;
    const NodeKey from = a_first ? ka : kb, to = a_first ? kb : ka;
    const Pose2 z = kind == OutlierKind::kFlip ? Pose2(0.0, 0.0, M_PI) : Pose2::Identity();
    InjectedClosure c;
    c.edge = result_.graph.num_edges();
    c.kind = kind;
    c.group = group;
    c.true_distance_m = (index_.pose(a).translation() - index_.pose(b).translation()).norm();
    TAGFLEET_RETURN_IF_ERROR(
        result_.graph.AddEdge(slam::EdgeKind::kLoopClosure, from, to, z, result_.information));
    used_.insert(Pair(a, b));
    result_.injected.push_back(c);
    return Status::Ok();
  }

  const slam::PoseGraph& graph_;
  TruthIndex index_;
  const OutlierInjectionOptions& o_;
  InjectionResult& result_;
  std::mt19937_64 rng_;
  std::set<std::pair<size_t, size_t>> used_;
  int next_group_ = 0;
};

}  // namespace

const char* OutlierKindName(OutlierKind kind) {
  switch (kind) {
    case OutlierKind::kFlip:
      return "flip";
    case OutlierKind::kAlias:
      return "alias";
    case OutlierKind::kGroup:
      return "group";
    case OutlierKind::kMixed:
      return "mixed";
  }
  return "unknown";
}

std::optional<OutlierKind> ParseOutlierKind(std::string_view name) {
  for (const OutlierKind k : kAllOutlierKinds)
    if (name == OutlierKindName(k)) return k;
  return std::nullopt;
}

std::vector<std::string> OutlierKindNames() {
  std::vector<std::string> names;
  for (const OutlierKind k : kAllOutlierKinds) names.push_back(OutlierKindName(k));
  return names;
}

Status OutlierInjectionOptions::Validate() const {
  if (!(fraction >= 0.0 && fraction <= 1.0))
    return InvalidArgumentError("outlier fraction must lie in [0, 1]");
  if (!(alias_min_m > 0.0 && alias_max_m >= alias_min_m) || !std::isfinite(alias_max_m))
    return InvalidArgumentError("outlier alias range must satisfy 0 < min <= max");
  if (!(along_tolerance_m > 0.0) || !(same_place_m > 0.0) || !(max_heading_rad > 0.0))
    return InvalidArgumentError("outlier tolerances must be > 0");
  if (group_size < 1 || group_stride < 1)
    return InvalidArgumentError("outlier group size and stride must be >= 1");
  return Status::Ok();
}

StatusOr<InjectionResult> InjectOutliers(const slam::PoseGraph& graph,
                                         std::span<const std::optional<Pose2>> truth,
                                         const OutlierInjectionOptions& options) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  if (truth.size() != graph.num_nodes())
    return InvalidArgumentError("one true pose (or none) per graph node is needed");
  InjectionResult result;
  result.graph = graph;
  const size_t closures = graph.NumEdgesOfKind(slam::EdgeKind::kLoopClosure);
  result.requested =
      static_cast<size_t>(std::llround(options.fraction * static_cast<double>(closures)));
  const std::optional<Eigen::Matrix3d> information = TypicalInformation(graph);
  if (result.requested == 0 || !information) return result;
  result.information = *information;
  Injector injector(graph, truth, options, result);
  const size_t n = result.requested;
  switch (options.kind) {
    case OutlierKind::kFlip:
      TAGFLEET_RETURN_IF_ERROR(injector.Flips(n));
      break;
    case OutlierKind::kAlias:
      TAGFLEET_RETURN_IF_ERROR(injector.Aliases(n));
      break;
    case OutlierKind::kGroup:
      TAGFLEET_RETURN_IF_ERROR(injector.Groups(n));
      break;
    case OutlierKind::kMixed:
      TAGFLEET_RETURN_IF_ERROR(injector.Flips(n / 3));
      TAGFLEET_RETURN_IF_ERROR(injector.Aliases(n / 3));
      TAGFLEET_RETURN_IF_ERROR(injector.Groups(n - 2 * (n / 3)));
      break;
  }
  return result;
}

}  // namespace tagfleet::method
