#include "slam/tagmap/tag_map.h"

#include <algorithm>
#include <cmath>

namespace tagfleet::slam {
namespace {

int64_t HashKey(int64_t cx, int64_t cy) { return (cx << 32) ^ (cy & 0xffffffff); }

}  // namespace

TagMap::TagMap(DetectionModel model, const TagMapOptions& options)
    : model_(std::move(model)), options_(options), reach_m_(std::max(0.5, model_.ReachM())) {}

void TagMap::AddInquiry(const NodeKey& key, double stamp_s, const Fingerprint& fingerprint,
                        const Pose2& pose) {
  if (node_ids_.count(key)) {
    UpdatePose(key, pose);
    return;
  }
  const size_t id = nodes_.size();
  nodes_.push_back({key, stamp_s, fingerprint, pose, pose, 0.0, 0.0});
  node_ids_.emplace(key, id);
  std::unordered_set<TagIndex> tags;
  for (const auto& antenna : fingerprint.antennas)
    for (const TagCount& c : antenna) tags.insert(c.tag);
  for (TagIndex t : tags) detections_[t].push_back(id);
  changed_.push_back(id);
}

void TagMap::UpdatePose(const NodeKey& key, const Pose2& pose) {
  auto it = node_ids_.find(key);
  if (it == node_ids_.end()) return;
  Node& n = nodes_[it->second];
  n.pose = pose;
  if (std::hypot(pose.x_m - n.computed_pose.x_m, pose.y_m - n.computed_pose.y_m) >
          options_.moved_m ||
      std::abs(WrapAngle(pose.theta_rad - n.computed_pose.theta_rad)) > options_.moved_rad) {
    changed_.push_back(it->second);
  }
}

void TagMap::SetPoseVariance(const NodeKey& key, double position_var_m2, double heading_var_rad2) {
  auto it = node_ids_.find(key);
  if (it == node_ids_.end()) return;
  Node& n = nodes_[it->second];
  if (n.position_var_m2 == position_var_m2 && n.heading_var_rad2 == heading_var_rad2) return;
  n.position_var_m2 = std::max(0.0, position_var_m2);
  n.heading_var_rad2 = std::max(0.0, heading_var_rad2);
  changed_.push_back(it->second);
}

uint32_t TagMap::CountOf(const Node& n, size_t antenna, TagIndex tag) const {
  const SparseCounts& counts = n.fingerprint.antennas[antenna];
  auto it = std::lower_bound(counts.begin(), counts.end(), tag,
                             [](const TagCount& c, TagIndex t) { return c.tag < t; });
  return it != counts.end() && it->tag == tag ? it->count : 0;
}

void TagMap::BuildHash() {
  hash_.clear();
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const auto cx = static_cast<int64_t>(std::floor(nodes_[i].pose.x_m / reach_m_));
    const auto cy = static_cast<int64_t>(std::floor(nodes_[i].pose.y_m / reach_m_));
    hash_[HashKey(cx, cy)].push_back(i);
  }
}

void TagMap::ComputeWeights() {
  weight_.assign(nodes_.size(), 1.0);
  const double r = options_.correlation_m;
  if (!(r > 0.0)) return;
  std::unordered_map<int64_t, std::vector<size_t>> cells;
  auto cell_of = [&](double v) { return static_cast<int64_t>(std::floor(v / r)); };
  for (size_t i = 0; i < nodes_.size(); ++i)
    cells[HashKey(cell_of(nodes_[i].pose.x_m), cell_of(nodes_[i].pose.y_m))].push_back(i);
  for (size_t i = 0; i < nodes_.size(); ++i) {
    const Pose2& p = nodes_[i].pose;
    const int64_t cx = cell_of(p.x_m), cy = cell_of(p.y_m);
    int n = 0;
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = cells.find(HashKey(cx + dx, cy + dy));
        if (it == cells.end()) continue;
        for (size_t j : it->second)
          n += std::hypot(nodes_[j].pose.x_m - p.x_m, nodes_[j].pose.y_m - p.y_m) <= r;
      }
    }
    weight_[i] = 1.0 / std::max(1, n);
  }
}

std::vector<double> TagMap::WeightsAmong(const std::vector<size_t>& ids) const {
  const double r = options_.correlation_m;
  auto cell_of = [&](double v) { return static_cast<int64_t>(std::floor(v / r)); };
  std::unordered_map<int64_t, std::vector<size_t>> cells;
  for (size_t i = 0; i < ids.size(); ++i) {
    const Pose2& p = nodes_[ids[i]].pose;
    cells[HashKey(cell_of(p.x_m), cell_of(p.y_m))].push_back(i);
  }
  std::vector<double> weight(ids.size(), 1.0);
  for (size_t i = 0; i < ids.size(); ++i) {
    const Pose2& p = nodes_[ids[i]].pose;
    const int64_t cx = cell_of(p.x_m), cy = cell_of(p.y_m);
    int n = 0;
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = cells.find(HashKey(cx + dx, cy + dy));
        if (it == cells.end()) continue;
        for (size_t j : it->second) {
          const Pose2& q = nodes_[ids[j]].pose;
          n += std::hypot(q.x_m - p.x_m, q.y_m - p.y_m) <= r;
        }
      }
    }
    weight[i] = 1.0 / std::max(1, n);
  }
  return weight;
}

template <typename F>
void TagMap::ForNodesNear(double x, double y, double radius, F&& f) const {
  const auto cx0 = static_cast<int64_t>(std::floor((x - radius) / reach_m_));
  const auto cx1 = static_cast<int64_t>(std::floor((x + radius) / reach_m_));
  const auto cy0 = static_cast<int64_t>(std::floor((y - radius) / reach_m_));
  const auto cy1 = static_cast<int64_t>(std::floor((y + radius) / reach_m_));
  for (int64_t cx = cx0; cx <= cx1; ++cx) {
    for (int64_t cy = cy0; cy <= cy1; ++cy) {
      auto it = hash_.find(HashKey(cx, cy));
      if (it == hash_.end()) continue;
      for (size_t id : it->second) {
        const Node& n = nodes_[id];
        if (std::hypot(n.pose.x_m - x, n.pose.y_m - y) <= radius) f(id);
      }
    }
  }
}

std::vector<PassInquiry> TagMap::InquiriesNear(TagIndex tag, const Eigen::Vector2d& place,
                                               double from_s, double to_s) const {
  std::vector<PassInquiry> out;
  ForNodesNear(place.x(), place.y(), reach_m_, [&](size_t id) {
    const Node& n = nodes_[id];
    if (n.stamp_s < from_s || n.stamp_s >= to_s) return;
    bool detected = false;
    for (size_t a = 0; a < n.fingerprint.antennas.size() && !detected; ++a)
      detected = CountOf(n, a, tag) > 0;
    out.push_back({n.key.robot, n.stamp_s, n.pose, detected});
  });
  return out;
}

double TagMap::VisitWindowStart(TagIndex tag, double since_s) const {
  const double none = -std::numeric_limits<double>::infinity();
  if (options_.max_visits <= 0) return none;
  std::vector<double> stamps;
  for (size_t d : detections_.at(tag))
    if (nodes_[d].stamp_s >= since_s) stamps.push_back(nodes_[d].stamp_s);
  std::sort(stamps.begin(), stamps.end(), std::greater<>());
  int visits = stamps.empty() ? 0 : 1;
  for (size_t i = 1; i < stamps.size(); ++i) {
    if (stamps[i - 1] - stamps[i] <= options_.changes.passes.gap_s) continue;
    if (++visits > options_.max_visits) return stamps[i - 1] - options_.changes.passes.gap_s;
  }
  return none;
}

TagMapEntry TagMap::ComputeEntry(TagIndex tag, double since_s, std::vector<TagObservation>& obs,
                                 std::vector<size_t>& members) {
  std::vector<char>& used = used_;
  used.resize(nodes_.size(), 0);
  obs.clear();
  members.clear();
  const double from_s = std::max(since_s, VisitWindowStart(tag, since_s));
  for (size_t d : detections_[tag]) {
    if (nodes_[d].stamp_s < from_s) continue;
    ForNodesNear(nodes_[d].pose.x_m, nodes_[d].pose.y_m, reach_m_, [&](size_t id) {
      if (!used[id] && nodes_[id].stamp_s >= from_s) {
        used[id] = 1;
        members.push_back(id);
      }
    });
  }
  TagMapEntry entry;
  entry.tag = tag;
  entry.since_s = since_s;
  // Since a move, the tag's evidence is its inquiries from then on: they share fading only with
  // each other, so their weights (TagMapOptions::correlation_m) count only each other.
  const bool windowed = std::isfinite(since_s) && options_.correlation_m > 0.0;
  std::vector<double> local_weight;
  if (windowed) local_weight = WeightsAmong(members);
  for (size_t m = 0; m < members.size(); ++m) {
    const size_t id = members[m];
    used[id] = 0;
    const Node& n = nodes_[id];
    TagObservation o;
    o.pose = n.pose;
    o.weight = windowed ? local_weight[m] : weight_[id];
    o.position_var_m2 = n.position_var_m2;
    o.heading_var_rad2 = n.heading_var_rad2;
    o.counts.resize(n.fingerprint.antennas.size());
    bool hit = false;
    for (size_t a = 0; a < o.counts.size(); ++a) {
      o.counts[a] = CountOf(n, a, tag);
      hit |= o.counts[a] > 0;
    }
    if (hit) {
      ++entry.num_reads;
      if (n.stamp_s >= entry.last_seen_s) {
        entry.last_seen_s = n.stamp_s;
        entry.last_robot = n.key.robot;
      }
    }
    obs.push_back(std::move(o));
  }
  entry.estimate = EstimateTagPosition(obs, model_, options_.posterior);
  entry.state = StateOf(entry.estimate);
  return entry;
}

std::vector<TagIndex> TagMap::Recompute(
    const std::function<bool()>& cancelled,
    const std::function<void(size_t done, size_t total)>& progress) {
  if (changed_.empty() && pending_.empty()) return {};
  BuildHash();
  // Stale tags: those seen by a changed node or by any node within reach of one (the changed
  // node is a non-detection for them), those whose place is within reach of one (a tag that is
  // gone is seen by none of the new nodes) and those a cancelled call left.
  std::unordered_set<TagIndex> stale(pending_.begin(), pending_.end());
  pending_.clear();
  std::vector<char> visited(nodes_.size(), 0);
  const bool changes = options_.changes.enabled;
  for (size_t id : changed_) {
    const Node& c = nodes_[id];
    ForNodesNear(c.pose.x_m, c.pose.y_m, reach_m_, [&](size_t nb) {
      if (visited[nb]) return;
      visited[nb] = 1;
      for (const auto& antenna : nodes_[nb].fingerprint.antennas)
        for (const TagCount& t : antenna) stale.insert(t.tag);
    });
    if (!changes) continue;
    const auto cx = static_cast<int64_t>(std::floor(c.pose.x_m / reach_m_));
    const auto cy = static_cast<int64_t>(std::floor(c.pose.y_m / reach_m_));
    for (int64_t dx = -1; dx <= 1; ++dx) {
      for (int64_t dy = -1; dy <= 1; ++dy) {
        auto it = tag_hash_.find(HashKey(cx + dx, cy + dy));
        if (it != tag_hash_.end()) stale.insert(it->second.begin(), it->second.end());
      }
    }
  }
  changed_.clear();
  ComputeWeights();

  std::vector<TagIndex> recomputed(stale.begin(), stale.end());
  std::sort(recomputed.begin(), recomputed.end());
  std::vector<TagObservation> obs;
  std::vector<size_t> members;
  for (size_t r = 0; r < recomputed.size(); ++r) {
    const TagIndex tag = recomputed[r];
    if (progress) progress(r, recomputed.size());
    if (cancelled && cancelled()) {
      pending_.assign(recomputed.begin() + r, recomputed.end());
      recomputed.resize(r);
      break;
    }
    if (detections_.find(tag) == detections_.end()) continue;
    auto prev = entries_.find(tag);
    const double since =
        prev != entries_.end() ? prev->second.since_s : -std::numeric_limits<double>::infinity();
    TagMapEntry entry = ComputeEntry(tag, since, obs, members);
    if (changes) DetectChanges(tag, entry, obs, members);
    entries_[tag] = std::move(entry);
  }
  for (Node& n : nodes_) n.computed_pose = n.pose;
  if (changes) {
    tag_hash_.clear();
    for (const auto& [tag, e] : entries_) {
      if (!e.estimate.valid) continue;
      tag_hash_[HashKey(static_cast<int64_t>(std::floor(e.estimate.mean.x() / reach_m_)),
                        static_cast<int64_t>(std::floor(e.estimate.mean.y() / reach_m_)))]
          .push_back(tag);
    }
  }
  if (progress) progress(recomputed.size(), recomputed.size());
  return recomputed;
}

}  // namespace tagfleet::slam
