#include "slam/tagmap/tag_passes.h"

#include <algorithm>
#include <cmath>

namespace tagfleet::slam {
namespace {

// log P(no antenna reads a tag at `tag`) for one inquiry under `model`.
double LogMiss(const DetectionModel& model, const Pose2& pose, const Eigen::Vector2d& tag) {
  const Eigen::Vector2d local = pose.Inverse().TransformPoint(tag);
  double v = 0.0;
  for (int a = 0; a < model.num_antennas(); ++a) v += model.LogLikelihood(a, local, 0);
  return v;
}

TagPass Summarise(std::span<const PassInquiry* const> run, const Eigen::Vector2d& tag,
                  const DetectionModel& model, const TagPassOptions& options) {
  TagPass pass;
  pass.robot = run.front()->robot;
  pass.start_s = run.front()->stamp_s;
  pass.end_s = run.back()->stamp_s;
  pass.inquiries = run.size();
  std::vector<double> weight(run.size(), 1.0);
  if (options.correlation_m > 0.0) {
    for (size_t i = 0; i < run.size(); ++i) {
      int near = 0;
      for (const PassInquiry* other : run) {
        near += std::hypot(other->pose.x_m - run[i]->pose.x_m,
                           other->pose.y_m - run[i]->pose.y_m) <= options.correlation_m;
      }
      weight[i] = 1.0 / std::max(1, near);
    }
  }
  for (const PassInquiry* q : run) pass.detected |= q->detected;
  auto log_miss = [&](const DetectionModel& m) {
    double v = 0.0;
    for (size_t i = 0; i < run.size(); ++i) v += weight[i] * LogMiss(m, run[i]->pose, tag);
    return v;
  };
  double miss = 0.0;
  if (model.num_gain_classes() > 0) {
    double total = 0.0;
    for (int c = 0; c < model.num_gain_classes(); ++c) {
      miss += model.gain_class_weight(c) * std::exp(log_miss(model.gain_class(c)));
      total += model.gain_class_weight(c);
    }
    if (total > 0.0) miss /= total;
  } else {
    miss = std::exp(log_miss(model));
  }
  pass.detect_probability = std::clamp(1.0 - miss, 0.0, 1.0);
  return pass;
}

}  // namespace

std::vector<TagPass> SplitIntoPasses(std::span<const PassInquiry> inquiries,
                                     const Eigen::Vector2d& tag, const DetectionModel& model,
                                     const TagPassOptions& options) {
  std::vector<const PassInquiry*> sorted;
  sorted.reserve(inquiries.size());
  for (const PassInquiry& q : inquiries) sorted.push_back(&q);
  std::sort(sorted.begin(), sorted.end(), [](const PassInquiry* a, const PassInquiry* b) {
    return a->robot != b->robot ? a->robot < b->robot : a->stamp_s < b->stamp_s;
  });
  std::vector<TagPass> passes;
  size_t begin = 0;
  for (size_t i = 1; i <= sorted.size(); ++i) {
    if (i < sorted.size() && sorted[i]->robot == sorted[begin]->robot &&
        sorted[i]->stamp_s - sorted[i - 1]->stamp_s <= options.gap_s) {
      continue;
    }
    if (i > begin) {
      passes.push_back(Summarise(std::span(sorted).subspan(begin, i - begin), tag, model, options));
    }
    begin = i;
  }
  std::sort(passes.begin(), passes.end(), [](const TagPass& a, const TagPass& b) {
    return a.start_s != b.start_s ? a.start_s < b.start_s : a.robot < b.robot;
  });
  return passes;
}

}  // namespace tagfleet::slam
