#include "slam/tagmap/detection_model.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace tagfleet::slam {

DetectionModel::DetectionModel(int num_antennas, double cell_m, double half_extent_m, int max_count,
                               std::vector<std::vector<float>> rate, double far_rate)
    : cell_m_(cell_m),
      half_extent_m_(half_extent_m),
      side_(static_cast<int>(std::lround(2.0 * half_extent_m / cell_m))),
      max_count_(std::max(1, max_count)),
      rate_(std::move(rate)),
      far_rate_(far_rate) {
  (void)num_antennas;
  log_q_.resize(rate_.size());
  log_not_q_.resize(rate_.size());
  for (size_t a = 0; a < rate_.size(); ++a) {
    log_q_[a].resize(rate_[a].size());
    log_not_q_[a].resize(rate_[a].size());
    for (size_t i = 0; i < rate_[a].size(); ++i) {
      const double q = std::clamp<double>(rate_[a][i], 1e-6, 1.0 - 1e-6);
      log_q_[a][i] = static_cast<float>(std::log(q));
      log_not_q_[a][i] = static_cast<float>(std::log1p(-q));
    }
  }
}

int DetectionModel::Cell(const Eigen::Vector2d& p) const {
  const int col = static_cast<int>(std::floor((p.x() + half_extent_m_) / cell_m_));
  const int row = static_cast<int>(std::floor((p.y() + half_extent_m_) / cell_m_));
  if (col < 0 || row < 0 || col >= side_ || row >= side_) return -1;
  return row * side_ + col;
}

double DetectionModel::Rate(int antenna, const Eigen::Vector2d& tag_in_robot) const {
  const int c = Cell(tag_in_robot);
  return c < 0 ? far_rate_ : rate_[antenna][c];
}

double DetectionModel::LogLikelihood(int antenna, const Eigen::Vector2d& tag_in_robot,
                                     uint32_t count) const {
  const int c = Cell(tag_in_robot);
  const double k = std::min<double>(count, max_count_);
  if (c < 0) {
    const double q = std::clamp(far_rate_, 1e-6, 1.0 - 1e-6);
    return k * std::log(q) + (max_count_ - k) * std::log1p(-q);
  }
  return k * log_q_[antenna][c] + (max_count_ - k) * log_not_q_[antenna][c];
}

double DetectionModel::ReachM(double min_rate) const {
  double reach = 0.0;
  for (const auto& grid : rate_) {
    for (int row = 0; row < side_; ++row) {
      for (int col = 0; col < side_; ++col) {
        if (grid[row * side_ + col] < min_rate) continue;
        const double x = (col + 0.5) * cell_m_ - half_extent_m_;
        const double y = (row + 0.5) * cell_m_ - half_extent_m_;
        reach = std::max(reach, std::hypot(x, y) + cell_m_);
      }
    }
  }
  return reach;
}

DetectionModelTrainer::DetectionModelTrainer(int num_antennas, const DetectionModelOptions& options)
    : options_(options),
      side_(static_cast<int>(std::lround(2.0 * options.half_extent_m / options.cell_m))),
      num_antennas_(num_antennas),
      trials_(num_antennas, std::vector<double>(side_ * side_, 0.0)),
      counts_(num_antennas, std::vector<double>(side_ * side_, 0.0)) {}

void DetectionModelTrainer::Add(const Pose2& robot_pose, const Fingerprint& fingerprint,
                                std::span<const Eigen::Vector2d> tag_positions) {
  ++num_inquiries_;
  const Pose2 inv = robot_pose.Inverse();
  const double h = options_.half_extent_m;
  const int na = std::min<int>(num_antennas_, static_cast<int>(fingerprint.num_antennas()));
  // Counts of this inquiry per antenna, looked up per tag.
  std::vector<std::unordered_map<TagIndex, uint32_t>> seen(na);
  for (int a = 0; a < na; ++a) {
    for (const TagCount& c : fingerprint.antennas[a]) {
      seen[a][c.tag] = c.count;
      max_count_ = std::max(max_count_, c.count);
    }
  }
  for (size_t k = 0; k < tag_positions.size(); ++k) {
    const Eigen::Vector2d& tag = tag_positions[k];
    if (!std::isfinite(tag.x())) continue;
    const Eigen::Vector2d local = inv.TransformPoint(tag);
    const bool inside = std::abs(local.x()) < h && std::abs(local.y()) < h;
    for (int a = 0; a < na; ++a) {
      auto it = seen[a].find(static_cast<TagIndex>(k));
      const double count = it == seen[a].end() ? 0.0 : it->second;
      if (!inside) {
        far_trials_ += 1.0;
        far_counts_ += count;
        continue;
      }
      const int col = static_cast<int>(std::floor((local.x() + h) / options_.cell_m));
      const int row = static_cast<int>(std::floor((local.y() + h) / options_.cell_m));
      if (col < 0 || row < 0 || col >= side_ || row >= side_) continue;
      trials_[a][row * side_ + col] += 1.0;
      counts_[a][row * side_ + col] += count;
    }
  }
}

DetectionModel DetectionModelTrainer::Fit() const {
  const double n = static_cast<double>(max_count_);
  const int r = options_.smoothing_cells;
  std::vector<std::vector<float>> rate(num_antennas_, std::vector<float>(side_ * side_, 0.0f));
  for (int a = 0; a < num_antennas_; ++a) {
    for (int row = 0; row < side_; ++row) {
      for (int col = 0; col < side_; ++col) {
        double t = 0.0, c = 0.0;
        for (int dr = -r; dr <= r; ++dr) {
          for (int dc = -r; dc <= r; ++dc) {
            const int rr = row + dr, cc = col + dc;
            if (rr < 0 || cc < 0 || rr >= side_ || cc >= side_) continue;
            t += trials_[a][rr * side_ + cc];
            c += counts_[a][rr * side_ + cc];
          }
        }
        // Each inquiry of a tag is max_count Bernoulli trials.
        const double q =
            (c + options_.prior_rate * options_.prior_trials) / (t * n + options_.prior_trials);
        rate[a][row * side_ + col] = static_cast<float>(q);
      }
    }
  }
  const double far = (far_counts_ + options_.prior_rate * options_.prior_trials) /
                     (far_trials_ * n + options_.prior_trials);
  return DetectionModel(num_antennas_, options_.cell_m, options_.half_extent_m,
                        static_cast<int>(max_count_), std::move(rate), far);
}

}  // namespace tagfleet::slam
