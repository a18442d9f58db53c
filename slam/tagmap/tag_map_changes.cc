// Change detection of the tag map (docs/tag-mapping.md, "Inventory changes"): which tags moved,
// went missing or appeared, judged pass by pass against the detection model.
#include <algorithm>
#include <cmath>
#include <limits>

#include "slam/tagmap/tag_map.h"

namespace tagfleet::slam {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// A read from farther than this many times the sensor's reach (TagMap's reach: where the model's
// rate falls below 1 %) cannot come from the mapped place but through a reflection, whose rate
// the model puts orders of magnitude lower; nearer, a read is consistent with the place.
constexpr double kFarReaches = 2.0;

double Distance(const Pose2& pose, const Eigen::Vector2d& p) {
  return std::hypot(pose.x_m - p.x(), pose.y_m - p.y());
}

// Two estimates are of different places when their 95 % discs do not overlap and they lie
// min_move_m apart.
double MoveThreshold(const TagEstimate& a, const TagEstimate& b, double min_move_m) {
  return std::max(min_move_m, Radius95(a.covariance) + Radius95(b.covariance));
}

bool Placed(const TagEstimate& e) { return e.valid && !e.unplaced; }

}  // namespace

std::vector<TagPass> TagMap::QualifyingPasses(TagIndex tag, const Eigen::Vector2d& place,
                                              double from_s, double to_s) const {
  const std::vector<PassInquiry> near = InquiriesNear(tag, place, from_s, to_s);
  std::vector<TagPass> passes = SplitIntoPasses(near, place, model_, options_.changes.passes);
  std::erase_if(passes, [&](const TagPass& p) {
    return p.detect_probability < options_.changes.pass_probability;
  });
  return passes;
}

void TagMap::Log(TagIndex tag, TagChangeKind kind, double detected_s, double change_s,
                 const Eigen::Vector2d& old_place, const Eigen::Vector2d& new_place) {
  TagChange c;
  c.seq = changes_.size() + 1;
  c.tag = tag;
  c.kind = kind;
  c.detected_s = detected_s;
  c.change_s = change_s;
  if (HasOldPosition(kind)) {
    c.old_x_m = old_place.x();
    c.old_y_m = old_place.y();
  }
  if (HasNewPosition(kind)) {
    c.new_x_m = new_place.x();
    c.new_y_m = new_place.y();
  }
  changes_.push_back(c);
}

void TagMap::DetectChanges(TagIndex tag, TagMapEntry& entry, std::vector<TagObservation>& obs,
                           std::vector<size_t>& members) {
  const ChangeDetectionOptions& opt = options_.changes;
  History& h = history_[tag];
  const auto prev_it = entries_.find(tag);
  const TagMapEntry* prev = prev_it != entries_.end() ? &prev_it->second : nullptr;
  // The reads of the tag at or after `from_s`, and the newest stamp among them.
  auto reads_since = [&](double from_s, size_t from_node) {
    std::vector<size_t> reads;
    for (size_t d : detections_[tag])
      if (d >= from_node && nodes_[d].stamp_s >= from_s) reads.push_back(d);
    return reads;
  };
  auto newest = [&](const std::vector<size_t>& ids) {
    double t = -kInf;
    for (size_t id : ids) t = std::max(t, nodes_[id].stamp_s);
    return t;
  };

  if (h.missing && prev != nullptr) {
    // A missing tag keeps its last place until it is read again.
    const std::vector<size_t> reads = reads_since(h.missing_change_s, 0);
    bool near_old = false;
    for (size_t id : reads) near_old |= Distance(nodes_[id].pose, h.missing_place) <= reach_m_;
    TagMapEntry again;
    if (!reads.empty()) again = ComputeEntry(tag, h.missing_change_s, obs, members);
    if (reads.empty() || !again.estimate.valid || (again.estimate.unplaced && !near_old)) {
      entry = *prev;
      h.node_mark = nodes_.size();
      return;
    }
    h.missing = false;
    const double read_s = newest(reads);
    if ((again.estimate.mean - h.missing_place).norm() >
        MoveThreshold(prev->estimate, again.estimate, opt.min_move_m)) {
      Log(tag, TagChangeKind::kMoved, read_s, h.missing_change_s, h.missing_place,
          again.estimate.mean);
      h.moved = true;
      entry = std::move(again);
    } else {
      // Back where it was (or never gone): it appears again at its place.
      double first = kInf;
      for (size_t id : reads) first = std::min(first, nodes_[id].stamp_s);
      Log(tag, TagChangeKind::kAppeared, read_s, first, h.missing_place, entry.estimate.mean);
    }
  } else if (prev != nullptr && Placed(prev->estimate)) {
    // Moved: a read beyond the sensor's reach of the mapped place, new since the last round, is
    // the candidate change point; the tag re-estimated from the reads since then must lie
    // elsewhere, and no read since then may place it at the old place only.
    const Eigen::Vector2d old = prev->estimate.mean;
    double first_far = kInf;
    for (size_t id : reads_since(entry.since_s, h.node_mark))
      if (Distance(nodes_[id].pose, old) > kFarReaches * reach_m_)
        first_far = std::min(first_far, nodes_[id].stamp_s);
    if (first_far < kInf) {
      TagMapEntry moved = ComputeEntry(tag, first_far, obs, members);
      const std::vector<size_t> reads = reads_since(first_far, 0);
      bool contradicted = false;
      for (size_t id : reads) {
        contradicted |= Distance(nodes_[id].pose, old) <= reach_m_ &&
                        Distance(nodes_[id].pose, moved.estimate.mean) > reach_m_;
      }
      if (Placed(moved.estimate) && !contradicted &&
          (moved.estimate.mean - old).norm() >
              MoveThreshold(prev->estimate, moved.estimate, opt.min_move_m)) {
        Log(tag, TagChangeKind::kMoved, newest(reads), first_far, old, moved.estimate.mean);
        h.moved = true;
        entry = std::move(moved);
      }
    }
  }

  if (!h.placed_once && Placed(entry.estimate)) {
    // Appeared: placed for the first time, where earlier passes would have read it.
    h.placed_once = true;
    const std::vector<size_t> reads = reads_since(entry.since_s, 0);
    double first = kInf;
    for (size_t id : reads) first = std::min(first, nodes_[id].stamp_s);
    const std::vector<TagPass> before =
        QualifyingPasses(tag, entry.estimate.mean, entry.since_s, first);
    if (static_cast<int>(before.size()) >= opt.missed_passes)
      Log(tag, TagChangeKind::kAppeared, newest(reads), first, Eigen::Vector2d::Zero(),
          entry.estimate.mean);
  }

  if (!h.missing && Placed(entry.estimate)) {
    // Missing: qualifying passes since the last read, none of which read it.
    std::vector<TagPass> after =
        QualifyingPasses(tag, entry.estimate.mean, std::nextafter(entry.last_seen_s, kInf), kInf);
    std::erase_if(after, [](const TagPass& p) { return p.detected; });
    if (static_cast<int>(after.size()) >= opt.missed_passes) {
      h.missing = true;
      h.missing_change_s = after.front().start_s;
      h.missing_place = entry.estimate.mean;
      Log(tag, TagChangeKind::kMissing, after[opt.missed_passes - 1].end_s, h.missing_change_s,
          h.missing_place, Eigen::Vector2d::Zero());
    }
  }

  entry.state = h.missing                 ? TagState::kMissing
                : entry.estimate.unplaced ? TagState::kUnplaced
                : h.moved                 ? TagState::kMoved
                                          : TagState::kPresent;
  h.node_mark = nodes_.size();
}

}  // namespace tagfleet::slam
