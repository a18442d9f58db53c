#include "slam/tagmap/detection_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace tagfleet::slam {

double CountLogLikelihood(uint32_t k_in, int n, double q, double concentration) {
  q = std::clamp(q, 1e-6, 1.0 - 1e-6);
  const double k = std::min<double>(k_in, n);
  if (!(concentration > 0.0)) return k * std::log(q) + (n - k) * std::log1p(-q);
  const double a = q * concentration, b = (1.0 - q) * concentration;
  return std::lgamma(k + a) + std::lgamma(n - k + b) - std::lgamma(n + concentration) -
         (std::lgamma(a) + std::lgamma(b) - std::lgamma(concentration));
}

DetectionModel::DetectionModel(int num_antennas, double cell_m, double half_extent_m, int max_count,
                               std::vector<std::vector<float>> rate, double far_rate,
                               double concentration)
    : cell_m_(cell_m),
      inv_cell_m_(1.0 / cell_m),
      half_extent_m_(half_extent_m),
      side_(static_cast<int>(std::lround(2.0 * half_extent_m / cell_m))),
      max_count_(std::max(1, max_count)),
      rate_(std::move(rate)),
      far_rate_(far_rate),
      concentration_(std::max(0.0, concentration)) {
  (void)num_antennas;
  BuildTables();
}

void DetectionModel::BuildTables() {
  const int nk = max_count_ + 1;
  log_p_.assign(rate_.size(), {});
  for (size_t a = 0; a < rate_.size(); ++a) {
    log_p_[a].resize(rate_[a].size() * nk);
    for (size_t i = 0; i < rate_[a].size(); ++i)
      for (int k = 0; k < nk; ++k)
        log_p_[a][i * nk + k] =
            static_cast<float>(CountLogLikelihood(k, max_count_, rate_[a][i], concentration_));
  }
  far_log_p_.resize(nk);
  for (int k = 0; k < nk; ++k)
    far_log_p_[k] =
        static_cast<float>(CountLogLikelihood(k, max_count_, far_rate_, concentration_));
  if (!(outlier_rate_ > 0.0) || rate_.empty()) return;
  // P_reach(k) per antenna: the mean likelihood over the cells within reach.
  const double reach = ReachM();
  std::vector<std::vector<double>> reach_p(rate_.size(), std::vector<double>(nk, 0.0));
  for (size_t a = 0; a < rate_.size(); ++a) {
    double cells = 0.0;
    for (int row = 0; row < side_; ++row) {
      for (int col = 0; col < side_; ++col) {
        const double x = (col + 0.5) * cell_m_ - half_extent_m_;
        const double y = (row + 0.5) * cell_m_ - half_extent_m_;
        if (reach > 0.0 && std::hypot(x, y) > reach) continue;
        const size_t i = static_cast<size_t>(row) * side_ + col;
        for (int k = 0; k < nk; ++k) reach_p[a][k] += std::exp(log_p_[a][i * nk + k]);
        cells += 1.0;
      }
    }
    for (double& p : reach_p[a]) p /= std::max(1.0, cells);
  }
  const double e = outlier_rate_;
  auto mix = [e](float log_p, double outlier) {
    return static_cast<float>(
        std::log((1.0 - e) * std::exp(static_cast<double>(log_p)) + e * outlier));
  };
  for (size_t a = 0; a < rate_.size(); ++a)
    for (size_t i = 0; i < rate_[a].size(); ++i)
      for (int k = 1; k < nk; ++k)
        log_p_[a][i * nk + k] = mix(log_p_[a][i * nk + k], reach_p[a][k]);
  for (int k = 1; k < nk; ++k) {
    double mean = 0.0;
    for (const auto& p : reach_p) mean += p[k];
    far_log_p_[k] = mix(far_log_p_[k], mean / static_cast<double>(reach_p.size()));
  }
}

void DetectionModel::SetOutlierRate(double outlier_rate) {
  outlier_rate_ = std::clamp(outlier_rate, 0.0, 0.5);
  BuildTables();
  for (DetectionModel& c : classes_) c.SetOutlierRate(outlier_rate_);
}

double FitOutlierRate(std::span<const double> grid_likelihood,
                      std::span<const double> outlier_likelihood) {
  const size_t n = std::min(grid_likelihood.size(), outlier_likelihood.size());
  if (n == 0) return 0.0;
  double e = 0.01;
  for (int iter = 0; iter < 200; ++iter) {
    double sum = 0.0;
    for (size_t i = 0; i < n; ++i) {
      const double o = e * outlier_likelihood[i];
      const double p = o + (1.0 - e) * grid_likelihood[i];
      sum += p > 0.0 ? o / p : 0.0;
    }
    const double next = sum / static_cast<double>(n);
    const bool done = std::abs(next - e) < 1e-7;
    e = next;
    if (done) break;
  }
  return std::clamp(e, 0.0, 0.5);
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
  const uint32_t k = std::min<uint32_t>(count, max_count_);
  if (c < 0) return far_log_p_[k];
  return log_p_[antenna][static_cast<size_t>(c) * (max_count_ + 1) + k];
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

void DetectionModel::SetGainClasses(std::vector<DetectionModel> classes,
                                    std::vector<double> weights) {
  classes_ = std::move(classes);
  class_weights_ = std::move(weights);
  class_weights_.resize(classes_.size(), 1.0);
  double sum = 0.0;
  for (double w : class_weights_) sum += w;
  for (double& w : class_weights_) w = sum > 0.0 ? w / sum : 1.0 / class_weights_.size();
}

DetectionModelTrainer::DetectionModelTrainer(int num_antennas, const DetectionModelOptions& options)
    : options_(options),
      side_(static_cast<int>(std::lround(2.0 * options.half_extent_m / options.cell_m))),
      num_antennas_(num_antennas) {}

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
  if (nearest_pose_d2_.size() < tag_positions.size()) {
    nearest_pose_d2_.resize(tag_positions.size(), std::numeric_limits<double>::infinity());
    detected_.resize(tag_positions.size(), 0);
  }
  for (int a = 0; a < na; ++a)
    for (const TagCount& c : fingerprint.antennas[a])
      if (c.tag < detected_.size() && c.count > 0) detected_[c.tag] = 1;
  for (size_t k = 0; k < tag_positions.size(); ++k) {
    const Eigen::Vector2d& tag = tag_positions[k];
    if (!std::isfinite(tag.x())) continue;
    const double dx = tag.x() - robot_pose.x_m, dy = tag.y() - robot_pose.y_m;
    nearest_pose_d2_[k] = std::min(nearest_pose_d2_[k], dx * dx + dy * dy);
    const Eigen::Vector2d local = inv.TransformPoint(tag);
    const bool inside = std::abs(local.x()) < h && std::abs(local.y()) < h;
    for (int a = 0; a < na; ++a) {
      auto it = seen[a].find(static_cast<TagIndex>(k));
      const uint32_t count = it == seen[a].end() ? 0 : it->second;
      if (!inside) {
        far_trials_ += 1.0;
        far_counts_ += count;
        continue;
      }
      const int col = static_cast<int>(std::floor((local.x() + h) / options_.cell_m));
      const int row = static_cast<int>(std::floor((local.y() + h) / options_.cell_m));
      if (col < 0 || row < 0 || col >= side_ || row >= side_) continue;
      samples_.push_back({static_cast<uint32_t>(k), static_cast<uint32_t>(row * side_ + col),
                          static_cast<uint16_t>(a),
                          static_cast<uint16_t>(std::min<uint32_t>(count, 65535))});
    }
  }
}

DetectionModel DetectionModelTrainer::FitSamples(const std::vector<char>& use) const {
  const double n = static_cast<double>(max_count_);
  const int nk = static_cast<int>(max_count_) + 1;
  const size_t cells = static_cast<size_t>(side_) * side_;
  std::vector<std::vector<double>> trials(num_antennas_, std::vector<double>(cells, 0.0));
  std::vector<std::vector<double>> counts = trials;
  // Per antenna and cell, how many samples gave each count.
  std::vector<std::vector<float>> histogram(num_antennas_, std::vector<float>(cells * nk, 0.0f));
  for (size_t i = 0; i < samples_.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const Sample& s = samples_[i];
    trials[s.antenna][s.cell] += 1.0;
    counts[s.antenna][s.cell] += s.count;
    histogram[s.antenna][s.cell * nk + std::min<int>(s.count, nk - 1)] += 1.0f;
  }
  const int r = options_.smoothing_cells;
  std::vector<std::vector<float>> rate(num_antennas_, std::vector<float>(cells, 0.0f));
  for (int a = 0; a < num_antennas_; ++a) {
    for (int row = 0; row < side_; ++row) {
      for (int col = 0; col < side_; ++col) {
        double t = 0.0, c = 0.0;
        for (int dr = -r; dr <= r; ++dr) {
          for (int dc = -r; dc <= r; ++dc) {
            const int rr = row + dr, cc = col + dc;
            if (rr < 0 || cc < 0 || rr >= side_ || cc >= side_) continue;
            t += trials[a][rr * side_ + cc];
            c += counts[a][rr * side_ + cc];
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
  // The concentration by maximum likelihood over the training counts, each cell at its fitted
  // rate, on a log grid (0 = Binomial is a candidate too).
  double best_s = 0.0;
  if (options_.fit_overdispersion) {
    const int nmax = static_cast<int>(max_count_);
    auto total = [&](double conc) {
      double ll = 0.0;
      for (int a = 0; a < num_antennas_; ++a) {
        for (size_t i = 0; i < cells; ++i) {
          for (int k = 0; k < nk; ++k) {
            const float h = histogram[a][i * nk + k];
            if (h > 0.0f) ll += h * CountLogLikelihood(k, nmax, rate[a][i], conc);
          }
        }
      }
      return ll;
    };
    double best = total(0.0);
    for (double conc = 0.125; conc <= 1024.0; conc *= std::sqrt(2.0)) {
      const double ll = total(conc);
      if (ll > best) {
        best = ll;
        best_s = conc;
      }
    }
  }
  return DetectionModel(num_antennas_, options_.cell_m, options_.half_extent_m,
                        static_cast<int>(max_count_), std::move(rate), far, best_s);
}

double DetectionModelTrainer::PathPriorM() const {
  std::vector<double> d;
  for (size_t k = 0; k < detected_.size(); ++k)
    if (detected_[k] && std::isfinite(nearest_pose_d2_[k]))
      d.push_back(std::sqrt(nearest_pose_d2_[k]));
  if (d.empty()) return 0.0;
  std::sort(d.begin(), d.end());
  return d[std::min(d.size() - 1, static_cast<size_t>(0.99 * static_cast<double>(d.size())))];
}

double DetectionModelTrainer::OutlierRate(const DetectionModel& pooled) const {
  // Every training detection's likelihood under its cell's rate and under the outlier component
  // (DetectionModel::SetOutlierRate), both from the pooled model without a mixture.
  const int nk = pooled.max_count() + 1;
  const double reach = pooled.ReachM();
  const int side = pooled.cells_per_side();
  std::vector<std::vector<double>> reach_p(num_antennas_, std::vector<double>(nk, 0.0));
  for (int a = 0; a < num_antennas_; ++a) {
    double cells = 0.0;
    for (int row = 0; row < side; ++row) {
      for (int col = 0; col < side; ++col) {
        const double x = (col + 0.5) * pooled.cell_m() - pooled.half_extent_m();
        const double y = (row + 0.5) * pooled.cell_m() - pooled.half_extent_m();
        if (reach > 0.0 && std::hypot(x, y) > reach) continue;
        for (int k = 0; k < nk; ++k)
          reach_p[a][k] += std::exp(pooled.LogLikelihoodAt(a, row * side + col, k));
        cells += 1.0;
      }
    }
    for (double& p : reach_p[a]) p /= std::max(1.0, cells);
  }
  std::vector<double> grid, outlier;
  for (const Sample& s : samples_) {
    if (s.count == 0) continue;
    const uint32_t k = std::min<uint32_t>(s.count, nk - 1);
    grid.push_back(std::exp(pooled.LogLikelihoodAt(s.antenna, static_cast<int>(s.cell), k)));
    outlier.push_back(reach_p[s.antenna][k]);
  }
  return FitOutlierRate(grid, outlier);
}

DetectionModel DetectionModelTrainer::Fit() const {
  DetectionModel pooled = FitSamples({});
  pooled.set_path_prior_m(PathPriorM());
  const double outlier_rate = options_.fit_outlier_rate ? OutlierRate(pooled) : 0.0;
  const int g = options_.gain_classes;
  if (g <= 1 || samples_.empty()) {
    pooled.SetOutlierRate(outlier_rate);
    return pooled;
  }
  // Each tag's read strength: observed over expected count under the pooled model.
  std::unordered_map<uint32_t, std::pair<double, double>> strength;  // tag -> (observed, expected)
  const int nk = static_cast<int>(max_count_);
  for (const Sample& s : samples_) {
    auto& e = strength[s.tag];
    e.first += s.count;
    e.second += nk * pooled.rate(s.antenna)[s.cell];
  }
  std::vector<std::pair<double, uint32_t>> order;
  for (const auto& [tag, e] : strength)
    if (e.second > 0.0) order.push_back({e.first / e.second, tag});
  std::sort(order.begin(), order.end());
  if (order.size() < static_cast<size_t>(g)) {
    pooled.SetOutlierRate(outlier_rate);
    return pooled;
  }
  std::unordered_map<uint32_t, int> klass;
  for (size_t i = 0; i < order.size(); ++i)
    klass[order[i].second] = static_cast<int>(i * g / order.size());
  std::vector<DetectionModel> classes;
  std::vector<double> weights;
  for (int c = 0; c < g; ++c) {
    std::vector<char> use(samples_.size(), 0);
    for (size_t i = 0; i < samples_.size(); ++i) {
      auto it = klass.find(samples_[i].tag);
      use[i] = it != klass.end() && it->second == c;
    }
    classes.push_back(FitSamples(use));
    weights.push_back(1.0 / g);
  }
  pooled.SetGainClasses(std::move(classes), std::move(weights));
  pooled.SetOutlierRate(outlier_rate);
  return pooled;
}

}  // namespace tagfleet::slam
