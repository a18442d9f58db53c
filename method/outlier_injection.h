#ifndef TAGFLEET_METHOD_OUTLIER_INJECTION_H_
#define TAGFLEET_METHOD_OUTLIER_INJECTION_H_

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/status.h"
#include "slam/core/pose2.h"
#include "slam/graph/pose_graph.h"

namespace tagfleet::method {

// Wrong loop closures of the kinds a fingerprint matcher makes, for measuring closure selection.
// Random closures are not among them: they contradict the odometry so badly that any χ² test
// rejects them.
//   flip:  two passes of the same place in the same direction, linked with heading π (the
//          mirrored hypothesis taken for the true one, or the reverse).
//   alias: a node linked, as if at the same place, to another pass's node in the neighbouring
//          aisle (a place that looks alike), heading right.
//   group: a stretch of one pass linked node by node to another pass in the neighbouring aisle,
//          always with the same offset, so the wrong closures agree with each other.
//   mixed: a third of the count of each.
enum class OutlierKind { kFlip, kAlias, kGroup, kMixed };
inline constexpr OutlierKind kAllOutlierKinds[] = {OutlierKind::kFlip, OutlierKind::kAlias,
                                                   OutlierKind::kGroup, OutlierKind::kMixed};
const char* OutlierKindName(OutlierKind kind);
std::optional<OutlierKind> ParseOutlierKind(std::string_view name);
std::vector<std::string> OutlierKindNames();  // In kAllOutlierKinds order.

struct OutlierInjectionOptions {
  // Wrong closures to add, as a fraction of the graph's loop closures (rounded to nearest).
  double fraction = 0.0;
  OutlierKind kind = OutlierKind::kMixed;
  uint64_t seed = 1;
  // The neighbouring aisle: a node of another pass with a heading within max_heading_rad, whose
  // true position is [alias_min_m, alias_max_m] to the side and at most along_tolerance_m ahead
  // or behind. The defaults cover the supermarket's aisle pitch (4.7 m) and the warehouse's
  // (3.8 m).
  double alias_min_m = 3.0;
  double alias_max_m = 6.0;
  double along_tolerance_m = 0.5;
  double max_heading_rad = 0.5;
  // A flip links two passes at most this far apart (truly the same place).
  double same_place_m = 0.5;
  // Nodes of one robot count as another pass when their indices differ by at least this.
  uint32_t min_index_gap = 30;
  // Closures per group and the node step between them along the pass.
  int group_size = 8;
  int group_stride = 2;

  bool enabled() const { return fraction > 0.0; }
  [[nodiscard]] Status Validate() const;
};

struct InjectedClosure {
  size_t edge = 0;  // Edge id in InjectionResult::graph.
  OutlierKind kind = OutlierKind::kFlip;
  int group = -1;                // Groups are numbered from 0; -1 for flips and aliases.
  double true_distance_m = 0.0;  // Between the two nodes' true positions.
};

struct InjectionResult {
  slam::PoseGraph graph;  // The input graph with the wrong closures appended.
  std::vector<InjectedClosure> injected;
  size_t requested = 0;  // round(fraction · loop closures); fewer are made if no pair is found.
  // The information given to every wrong closure: the most common one among the graph's
  // same-heading closures (the calibrated covariance of a typical bin).
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
};

// Appends wrong loop closures to a copy of `graph`. `truth` holds each node's true pose (nullopt
// where unknown), indexed like graph.nodes(). The measurement of every wrong closure is what a
// real closure between those nodes would carry if the matcher were right: zero displacement
// (heading π for flips). Deterministic for a seed.
[[nodiscard]] StatusOr<InjectionResult> InjectOutliers(
    const slam::PoseGraph& graph, std::span<const std::optional<slam::Pose2>> truth,
    const OutlierInjectionOptions& options);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_OUTLIER_INJECTION_H_
