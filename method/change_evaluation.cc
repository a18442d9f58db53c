#include "method/change_evaluation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

namespace tagfleet::method {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::min<double>(v.size() - 1, std::floor(q * v.size())))];
}

// Every robot's inquiries at their true poses, for passes through a true place.
struct TruthInquiries {
  std::vector<slam::PassInquiry> all;
  double start_s = kInf, end_s = -kInf;
};

TruthInquiries InquiriesAtTruth(const io::Dataset& dataset) {
  TruthInquiries out;
  const std::vector<std::string> robots = dataset.Robots();
  for (uint32_t r = 0; r < robots.size(); ++r) {
    const slam::Trajectory truth = dataset.GroundTruthOf(robots[r]);
    for (const slam::Inquiry* q : dataset.InquiriesOf(robots[r])) {
      out.start_s = std::min(out.start_s, q->stamp_s);
      out.end_s = std::max(out.end_s, q->stamp_s);
      if (!truth.empty()) out.all.push_back({r, q->stamp_s, truth.At(q->stamp_s), false});
    }
  }
  return out;
}

}  // namespace

ChangeEvaluation EvaluateChanges(const io::Dataset& dataset,
                                 const std::vector<io::TagChangeLogRow>& detected,
                                 const std::vector<slam::Epc>& estimated,
                                 const slam::DetectionModel& model, const slam::Pose2& map_to_truth,
                                 const ChangeScoring& scoring) {
  ChangeEvaluation e;
  e.detected = detected.size();
  const TruthInquiries inquiries = InquiriesAtTruth(dataset);
  if (inquiries.end_s > inquiries.start_s) e.hours = (inquiries.end_s - inquiries.start_s) / 3600.0;
  std::map<slam::Epc, std::vector<const io::TagChangeLogRow*>> by_tag;
  for (const io::TagChangeLogRow& r : detected) by_tag[r.epc].push_back(&r);
  // Changes after the data end (the simulator's horizon may be longer) neither count as missed
  // nor make a tag a changed one.
  std::map<slam::Epc, std::vector<const io::TagChangeTruth*>> truth_by_tag;
  for (const io::TagChangeTruth& t : dataset.tag_changes)
    if (t.stamp_s <= inquiries.end_s) truth_by_tag[t.epc].push_back(&t);
  const double reach = std::max(0.5, model.ReachM());

  std::vector<double> delays[3];
  for (const auto& [epc, truths] : truth_by_tag) {
    for (size_t i = 0; i < truths.size(); ++i) {
      const io::TagChangeTruth& t = *truths[i];
      const double next = i + 1 < truths.size() ? truths[i + 1]->stamp_s : kInf;
      ChangeKindScore& score = t.kind == slam::TagChangeKind::kMoved     ? e.moved
                               : t.kind == slam::TagChangeKind::kMissing ? e.missing
                                                                         : e.appeared;
      ++score.truth;
      const io::TagChangeLogRow* hit = nullptr;
      auto it = by_tag.find(epc);
      if (it != by_tag.end()) {
        for (const io::TagChangeLogRow* r : it->second) {
          if (r->change.detected_s < t.stamp_s || r->change.detected_s >= next) continue;
          // A moved tag found at its new place after a missing report counts as found either way.
          const bool kind_ok =
              r->change.kind == t.kind || (t.kind == slam::TagChangeKind::kMoved &&
                                           r->change.kind == slam::TagChangeKind::kAppeared);
          if (kind_ok) {
            hit = r;
            break;
          }
        }
      }
      double close = kInf;
      if (hit != nullptr) {
        ++score.hit;
        delays[static_cast<int>(t.kind)].push_back(hit->change.detected_s - t.stamp_s);
        if (slam::HasNewPosition(hit->change.kind) && slam::HasNewPosition(t.kind)) {
          const Eigen::Vector2d p =
              map_to_truth.TransformPoint({hit->change.new_x_m, hit->change.new_y_m});
          close = (p - Eigen::Vector2d(t.x_m, t.y_m)).norm();
          score.close += close <= scoring.close_m;
        }
      }
      if (t.kind != slam::TagChangeKind::kMoved) continue;
      std::vector<slam::PassInquiry> near;
      for (const slam::PassInquiry& q : inquiries.all) {
        if (q.stamp_s >= t.stamp_s && q.stamp_s < next &&
            std::hypot(q.pose.x_m - t.x_m, q.pose.y_m - t.y_m) <= reach)
          near.push_back(q);
      }
      std::vector<slam::TagPass> passes =
          slam::SplitIntoPasses(near, {t.x_m, t.y_m}, model, scoring.passes);
      std::erase_if(passes, [&](const slam::TagPass& p) {
        return p.detect_probability < scoring.pass_probability;
      });
      if (passes.size() < 2) continue;
      ++e.moved_passed_twice;
      e.moved_within_two_passes +=
          hit != nullptr && close <= scoring.close_m && hit->change.detected_s <= passes[1].end_s;
    }
  }
  for (ChangeKindScore* s : {&e.moved, &e.appeared, &e.missing}) {
    const int k = s == &e.moved ? 0 : s == &e.appeared ? 1 : 2;
    s->median_delay_s = Quantile(delays[k], 0.5);
    s->p90_delay_s = Quantile(delays[k], 0.9);
  }
  for (const slam::Epc& epc : estimated) {
    if (truth_by_tag.count(epc)) continue;
    ++e.unchanged_tags;
    auto it = by_tag.find(epc);
    if (it == by_tag.end()) continue;
    bool flagged = false;
    for (const io::TagChangeLogRow* r : it->second)
      flagged |= r->change.kind != slam::TagChangeKind::kAppeared;
    e.unchanged_flagged += flagged;
  }
  return e;
}

nlohmann::json ChangeEvaluationJson(const ChangeEvaluation& e) {
  auto kind = [](const ChangeKindScore& s) {
    return nlohmann::json{{"truth", s.truth},
                          {"hit", s.hit},
                          {"within_0_6_m", s.close},
                          {"median_delay_s", s.median_delay_s},
                          {"p90_delay_s", s.p90_delay_s}};
  };
  return {{"hours", e.hours},
          {"detected", e.detected},
          {"moved", kind(e.moved)},
          {"missing", kind(e.missing)},
          {"appeared", kind(e.appeared)},
          {"moved_passed_twice", e.moved_passed_twice},
          {"moved_within_two_passes", e.moved_within_two_passes},
          {"unchanged_tags", e.unchanged_tags},
          {"unchanged_flagged", e.unchanged_flagged}};
}

std::string FormatChangeEvaluation(const ChangeEvaluation& e) {
  char buf[1024];
  auto pct = [](size_t a, size_t b) { return b > 0 ? 100.0 * a / b : 0.0; };
  std::snprintf(buf, sizeof buf,
                "inventory changes over %.2f h: %zu detected\n"
                "  moved:    %zu of %zu found (%zu within 0.6 m), median delay %.0f s, p90 %.0f s; "
                "%zu of %zu passed twice found within two passes (%.1f%%)\n"
                "  missing:  %zu of %zu found, median delay %.0f s, p90 %.0f s\n"
                "  appeared: %zu of %zu found (%zu within 0.6 m), median delay %.0f s, p90 %.0f s\n"
                "  unchanged tags flagged moved or missing: %zu of %zu (%.2f%%)\n",
                e.hours, e.detected, e.moved.hit, e.moved.truth, e.moved.close,
                e.moved.median_delay_s, e.moved.p90_delay_s, e.moved_within_two_passes,
                e.moved_passed_twice, pct(e.moved_within_two_passes, e.moved_passed_twice),
                e.missing.hit, e.missing.truth, e.missing.median_delay_s, e.missing.p90_delay_s,
                e.appeared.hit, e.appeared.truth, e.appeared.close, e.appeared.median_delay_s,
                e.appeared.p90_delay_s, e.unchanged_flagged, e.unchanged_tags,
                pct(e.unchanged_flagged, e.unchanged_tags));
  return buf;
}

}  // namespace tagfleet::method
