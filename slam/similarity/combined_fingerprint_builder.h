#ifndef TAGFLEET_SLAM_SIMILARITY_COMBINED_FINGERPRINT_BUILDER_H_
#define TAGFLEET_SLAM_SIMILARITY_COMBINED_FINGERPRINT_BUILDER_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::slam {

// How combined fingerprints are formed (Sect. IV-C.2 and the end of IV-C.3); docs/method.md gives
// the reasons for each definition.
struct CombinedFingerprintOptions {
  // ϑ_D: inquiry t-i joins the window at t while ‖p_t - p_{t-i}‖ ≤ ϑ_D on odometry positions.
  // The paper evaluates 1, 2 and 3 m; its best trajectory used 1 m.
  double window_distance_m = 1.0;
  // Minimum averaging density ("e.g., three per meter"): a window is used only if
  // n_t ≥ min_inquiries_per_m · max(path_length_m, window_distance_m). 0 disables the check.
  double min_inquiries_per_m = 3.0;
  // "While the robot is moving": an inquiry counts as moving if its odometry position is at least
  // this far from that of the last inquiry that counted as moving. Others join no window.
  double min_step_m = 0.02;
  // Caps the odometry path a window may span at this multiple of window_distance_m, so that a
  // robot circling within ϑ_D does not grow its window (and the builder's memory) without bound.
  double max_path_factor = 3.0;

  // InvalidArgument unless window_distance_m > 0, min_inquiries_per_m ≥ 0, min_step_m > 0 and
  // max_path_factor ≥ 1, all finite.
  Status Validate() const;
};

// Forms the combined fingerprints of one robot, incrementally. Feed it the robot's inquiries in
// seq and stamp order, each with the robot's odometry pose at the inquiry stamp (interpolated by
// the caller). Memory and work per inquiry are O(window): the builder keeps only the moving
// inquiries within max_path_factor · ϑ_D of path of the newest one.
class CombinedFingerprintBuilder {
 public:
  enum class Outcome {
    kNotMoving,  // Not moving; joins no window and forms none.
    kTooSparse,  // Moving and kept for later windows, but its window fails the minimum density.
    kFormed,     // Moving, and a combined fingerprint was formed at it.
  };
  struct Step {
    Outcome outcome = Outcome::kNotMoving;
    std::optional<CombinedFingerprint> combined;  // Set iff outcome == kFormed.
    // Whether the inquiry can be a window member: a store that keeps raw inquiries for S_term
    // keeps this flag with each one, so that a window is "the moving inquiries in
    // [oldest_seq, newest_seq]".
    bool moving() const { return outcome != Outcome::kNotMoving; }
  };

  static StatusOr<CombinedFingerprintBuilder> Create(const CombinedFingerprintOptions& options);

  // InvalidArgument (and no state change) if seq does not increase, the stamp decreases, the
  // robot or the number of antennas differs from the first inquiry, or counts are not canonical.
  StatusOr<Step> Add(uint64_t seq, const Inquiry& inquiry, const Pose2& odom_pose);

  const CombinedFingerprintOptions& options() const { return options_; }
  // Moving inquiries currently kept; bounded by max_path_factor · ϑ_D / min_step_m + 1.
  size_t history_size() const { return history_.size(); }

 private:
  struct Entry {
    uint64_t seq = 0;
    double x_m = 0.0;
    double y_m = 0.0;
    double path_m = 0.0;  // Odometry path from the first moving inquiry to this one.
    Fingerprint fingerprint;
  };

  explicit CombinedFingerprintBuilder(const CombinedFingerprintOptions& options)
      : options_(options) {}
  Status Check(uint64_t seq, const Inquiry& inquiry) const;

  CombinedFingerprintOptions options_;
  bool started_ = false;
  std::string robot_;
  size_t num_antennas_ = 0;
  uint64_t last_seq_ = 0;
  double last_stamp_s_ = 0.0;
  // Position of the last moving inquiry (of the first inquiry until one moves).
  double ref_x_m_ = 0.0;
  double ref_y_m_ = 0.0;
  double path_m_ = 0.0;
  std::deque<Entry> history_;               // Moving inquiries, oldest first.
  std::vector<const Fingerprint*> window_;  // Reused for each window.
};

}  // namespace tagfleet::slam

#endif  // TAGFLEET_SLAM_SIMILARITY_COMBINED_FINGERPRINT_BUILDER_H_
