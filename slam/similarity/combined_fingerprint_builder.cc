#include "slam/similarity/combined_fingerprint_builder.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace tagfleet::slam {
namespace {

// Absorbs rounding in accumulated path lengths when n_t meets the density bound exactly.
constexpr double kDensitySlack = 1e-9;

bool FiniteAtLeast(double value, double min, bool strict) {
  return std::isfinite(value) && (strict ? value > min : value >= min);
}

}  // namespace

Status CombinedFingerprintOptions::Validate() const {
  if (!FiniteAtLeast(window_distance_m, 0.0, true)) {
    return InvalidArgumentError("window_distance_m must be > 0, got " +
                                std::to_string(window_distance_m));
  }
  if (!FiniteAtLeast(min_inquiries_per_m, 0.0, false)) {
    return InvalidArgumentError("min_inquiries_per_m must be >= 0, got " +
                                std::to_string(min_inquiries_per_m));
  }
  if (!FiniteAtLeast(min_step_m, 0.0, true)) {
    return InvalidArgumentError("min_step_m must be > 0, got " + std::to_string(min_step_m));
  }
  if (!FiniteAtLeast(max_path_factor, 1.0, false)) {
    return InvalidArgumentError("max_path_factor must be >= 1, got " +
                                std::to_string(max_path_factor));
  }
  return Status::Ok();
}

StatusOr<CombinedFingerprintBuilder> CombinedFingerprintBuilder::Create(
    const CombinedFingerprintOptions& options) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate().WithContext("combined fingerprint options"));
  return CombinedFingerprintBuilder(options);
}

Status CombinedFingerprintBuilder::Check(uint64_t seq, const Inquiry& inquiry) const {
  if (started_) {
    if (seq <= last_seq_) {
      return InvalidArgumentError("inquiry seq " + std::to_string(seq) + " does not follow " +
                                  std::to_string(last_seq_));
    }
    if (inquiry.stamp_s < last_stamp_s_) {
      return InvalidArgumentError("inquiry seq " + std::to_string(seq) + " has stamp " +
                                  std::to_string(inquiry.stamp_s) + " before the previous " +
                                  std::to_string(last_stamp_s_));
    }
    if (inquiry.robot != robot_) {
      return InvalidArgumentError("inquiry of robot '" + inquiry.robot +
                                  "' fed to the builder of robot '" + robot_ + "'");
    }
    if (inquiry.fingerprint.num_antennas() != num_antennas_) {
      return InvalidArgumentError("inquiry seq " + std::to_string(seq) + " has " +
                                  std::to_string(inquiry.fingerprint.num_antennas()) +
                                  " antennas, expected " + std::to_string(num_antennas_));
    }
  }
  for (const SparseCounts& counts : inquiry.fingerprint.antennas) {
    if (!IsCanonical(counts)) {
      return InvalidArgumentError("inquiry seq " + std::to_string(seq) +
                                  " has counts that are not sorted, unique and nonzero");
    }
  }
  return Status::Ok();
}

StatusOr<CombinedFingerprintBuilder::Step> CombinedFingerprintBuilder::Add(uint64_t seq,
                                                                           const Inquiry& inquiry,
                                                                           const Pose2& odom_pose) {
  TAGFLEET_RETURN_IF_ERROR(Check(seq, inquiry));
  last_seq_ = seq;
  last_stamp_s_ = inquiry.stamp_s;
  const double x = odom_pose.x_m;
  const double y = odom_pose.y_m;
  if (!started_) {
    // A single pose shows no motion: the first inquiry only sets the reference position.
    started_ = true;
    robot_ = inquiry.robot;
    num_antennas_ = inquiry.fingerprint.num_antennas();
    ref_x_m_ = x;
    ref_y_m_ = y;
    return Step{};
  }

  const double step_m = std::hypot(x - ref_x_m_, y - ref_y_m_);
  if (!(step_m >= options_.min_step_m)) return Step{};
  ref_x_m_ = x;
  ref_y_m_ = y;
  path_m_ += step_m;
  history_.push_back(Entry{seq, x, y, path_m_, inquiry.fingerprint});

  // An inquiry more than the cap of path behind the newest can join no window, now or later.
  const double max_path_m = options_.max_path_factor * options_.window_distance_m;
  while (path_m_ - history_.front().path_m > max_path_m) history_.pop_front();

  // The window: walk back from t and stop at the first inquiry outside ϑ_D (IV-C.2, "recent
  // measurements f_{t-i}, i = 0, 1, ..., for which ... holds"), so a place left and re-entered
  // later does not pull in its older inquiries.
  const double max_d2 = options_.window_distance_m * options_.window_distance_m;
  size_t first = history_.size() - 1;
  while (first > 0) {
    const Entry& e = history_[first - 1];
    const double dx = x - e.x_m;
    const double dy = y - e.y_m;
    if (dx * dx + dy * dy > max_d2) break;
    --first;
  }
  const size_t n = history_.size() - first;
  const double window_path_m = path_m_ - history_[first].path_m;

  const double required =
      options_.min_inquiries_per_m * std::max(window_path_m, options_.window_distance_m);
  if (static_cast<double>(n) + kDensitySlack < required) return Step{Outcome::kTooSparse, {}};

  window_.clear();
  for (size_t i = first; i < history_.size(); ++i) window_.push_back(&history_[i].fingerprint);
  Step step{Outcome::kFormed, CombineWindow(window_, history_[first].seq, seq)};
  step.combined->path_length_m = window_path_m;
  return step;
}

}  // namespace tagfleet::slam
