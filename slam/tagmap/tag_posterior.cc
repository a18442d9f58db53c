#include "slam/tagmap/tag_posterior.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagfleet::slam {

namespace {

struct Grid {
  int nx = 0, ny = 0;
  double cell = 0.0;
  std::vector<Eigen::Vector2d> centers;
  std::vector<double> w;  // exp(log posterior - peak)
  double total = 0.0;
  size_t argmax = 0;
};

Grid Evaluate(std::span<const TagObservation> observations, const DetectionModel& model, double x0,
              double y0, double x1, double y1, double cell) {
  Grid g;
  g.cell = cell;
  g.nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell)));
  g.centers.resize(static_cast<size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      g.centers[j * g.nx + i] = {x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell};
  std::vector<double> logp(g.centers.size(), 0.0);
  const int na = model.num_antennas();
  for (const auto& o : observations) {
    const Pose2 inv = o.pose.Inverse();
    const double c = std::cos(inv.theta_rad), s = std::sin(inv.theta_rad);
    for (size_t k = 0; k < g.centers.size(); ++k) {
      const Eigen::Vector2d& p = g.centers[k];
      const Eigen::Vector2d local(inv.x_m + c * p.x() - s * p.y(), inv.y_m + s * p.x() + c * p.y());
      double ll = 0.0;
      for (int a = 0; a < na && a < static_cast<int>(o.counts.size()); ++a)
        ll += model.LogLikelihood(a, local, o.counts[a]);
      logp[k] += ll;
    }
  }
  const double peak = *std::max_element(logp.begin(), logp.end());
  g.w.resize(logp.size());
  for (size_t k = 0; k < g.w.size(); ++k) {
    g.w[k] = std::exp(logp[k] - peak);
    g.total += g.w[k];
    if (g.w[k] > g.w[g.argmax]) g.argmax = k;
  }
  return g;
}

}  // namespace

TagEstimate EstimateTagPosition(std::span<const TagObservation> observations,
                                const DetectionModel& model, const TagPosteriorOptions& options) {
  TagEstimate out;
  double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  for (const auto& o : observations) {
    bool detected = false;
    for (uint32_t c : o.counts) detected |= c > 0;
    if (!detected) continue;
    x0 = std::min(x0, o.pose.x_m);
    y0 = std::min(y0, o.pose.y_m);
    x1 = std::max(x1, o.pose.x_m);
    y1 = std::max(y1, o.pose.y_m);
  }
  if (!std::isfinite(x0)) return out;
  const double margin = options.margin_m > 0.0 ? options.margin_m : model.ReachM();

  // Coarse pass over everything the detections allow, then a fine pass over where the coarse
  // posterior holds any mass: the fine grid costs a fraction of the whole area.
  const double coarse_cell = 4.0 * options.cell_m;
  const Grid coarse = Evaluate(observations, model, x0 - margin, y0 - margin, x1 + margin,
                               y1 + margin, coarse_cell);
  double fx0 = std::numeric_limits<double>::infinity(), fy0 = fx0, fx1 = -fx0, fy1 = -fx0;
  for (size_t k = 0; k < coarse.w.size(); ++k) {
    if (coarse.w[k] < 1e-6) continue;
    fx0 = std::min(fx0, coarse.centers[k].x());
    fy0 = std::min(fy0, coarse.centers[k].y());
    fx1 = std::max(fx1, coarse.centers[k].x());
    fy1 = std::max(fy1, coarse.centers[k].y());
  }
  const Grid g = Evaluate(observations, model, fx0 - coarse_cell, fy0 - coarse_cell,
                          fx1 + coarse_cell, fy1 + coarse_cell, options.cell_m);
  const int nx = g.nx, ny = g.ny;
  const double cell = g.cell;
  const auto& w = g.w;
  const auto& centers = g.centers;
  const double total = g.total;
  const size_t argmax = g.argmax;

  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (size_t k = 0; k < w.size(); ++k) mean += (w[k] / total) * centers[k];
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (size_t k = 0; k < w.size(); ++k) {
    const Eigen::Vector2d d = centers[k] - mean;
    cov += (w[k] / total) * d * d.transpose();
  }
  // The grid's own resolution is a floor on the spread (uniform within a cell: cell²/12).
  cov += Eigen::Matrix2d::Identity() * (cell * cell / 12.0);
  // Modes: 4-connected components of cells above mode_floor of the peak.
  std::vector<int> label(w.size(), -1);
  std::vector<double> masses;
  std::vector<size_t> stack;
  for (size_t seed = 0; seed < w.size(); ++seed) {
    if (label[seed] >= 0 || w[seed] < options.mode_floor) continue;
    const int id = static_cast<int>(masses.size());
    masses.push_back(0.0);
    stack.assign(1, seed);
    label[seed] = id;
    while (!stack.empty()) {
      const size_t k = stack.back();
      stack.pop_back();
      masses[id] += w[k] / total;
      const int i = static_cast<int>(k % nx), j = static_cast<int>(k / nx);
      const int ni[4] = {i - 1, i + 1, i, i}, nj[4] = {j, j, j - 1, j + 1};
      for (int q = 0; q < 4; ++q) {
        if (ni[q] < 0 || nj[q] < 0 || ni[q] >= nx || nj[q] >= ny) continue;
        const size_t n = static_cast<size_t>(nj[q]) * nx + ni[q];
        if (label[n] >= 0 || w[n] < options.mode_floor) continue;
        label[n] = id;
        stack.push_back(n);
      }
    }
  }
  out.num_modes = 0;
  for (double m : masses) out.num_modes += m >= options.min_mode_mass;
  out.num_modes = std::max(out.num_modes, 1);
  out.peak_mass = label[argmax] >= 0 ? masses[label[argmax]] : 0.0;
  out.mean = mean;
  out.covariance = cov;
  out.map_point = centers[argmax];
  out.valid = true;
  return out;
}

}  // namespace tagfleet::slam
