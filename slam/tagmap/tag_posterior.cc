#include "slam/tagmap/tag_posterior.h"

#include <Eigen/Eigenvalues>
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

// Adds every observation's weighted, tempered log-likelihood under each of `models` (the gain
// classes, which share one grid, or the pooled model alone) to `logp[class]`.
void AddLogLikelihood(std::span<const TagObservation> observations,
                      std::span<const DetectionModel* const> models, double x0, double y0,
                      double cell, double temperature, const Grid& g,
                      std::vector<std::vector<double>>& logp) {
  const DetectionModel& grid_model = *models[0];
  const int na = grid_model.num_antennas();
  const size_t nc = models.size();
  // Beyond the model's grid an observation's likelihood is the same everywhere, so only cells
  // within its grid (a square of half-diagonal reach around the pose) differ from that constant,
  // which is added to every cell at the end (it differs between gain classes).
  const double half = grid_model.half_extent_m();
  const double reach = half * std::sqrt(2.0);
  std::vector<double> far_total(nc, 0.0), far(nc), ll(nc);
  std::vector<uint32_t> counts(na);
  // Most observations of a tag are non-detections on every antenna: their log-likelihood per
  // model cell, all classes side by side, is one small table.
  const int model_cells = grid_model.cells_per_side() * grid_model.cells_per_side();
  std::vector<float> none(static_cast<size_t>(model_cells) * nc);
  for (int cell = 0; cell < model_cells; ++cell) {
    for (size_t m = 0; m < nc; ++m) {
      float v = 0.0f;
      for (int a = 0; a < na; ++a) v += models[m]->LogLikelihoodAt(a, cell, 0);
      none[static_cast<size_t>(cell) * nc + m] = v;
    }
  }
  for (const auto& o : observations) {
    const double scale = o.weight / temperature;
    if (!(scale > 0.0)) continue;
    bool detected = false;
    for (int a = 0; a < na; ++a) {
      counts[a] = a < static_cast<int>(o.counts.size()) ? o.counts[a] : 0;
      detected |= counts[a] > 0;
    }
    for (size_t m = 0; m < nc; ++m) {
      far[m] = 0.0;
      for (int a = 0; a < na; ++a) far[m] += models[m]->FarLogLikelihood(counts[a]);
      far_total[m] += scale * far[m];
    }
    const int j0 = std::max(0, static_cast<int>(std::floor((o.pose.y_m - reach - y0) / cell)));
    const int j1 =
        std::min(g.ny - 1, static_cast<int>(std::floor((o.pose.y_m + reach - y0) / cell)));
    const Pose2 inv = o.pose.Inverse();
    const double c = std::cos(inv.theta_rad), s = std::sin(inv.theta_rad);
    for (int j = j0; j <= j1; ++j) {
      // Along a row the offset in the robot frame is linear in x: local = (c x + bx, s x + by).
      // Only the x where both lie within the model's square [-h, h] need a visit.
      const double py = y0 + (j + 0.5) * cell;
      const double bx = inv.x_m - s * py, by = inv.y_m + c * py;
      double lo = o.pose.x_m - reach, hi = o.pose.x_m + reach;
      auto clip = [&](double slope, double offset) {
        if (std::abs(slope) < 1e-12) {
          if (offset < -half || offset >= half) hi = lo - 1.0;
          return;
        }
        double a = (-half - offset) / slope, b = (half - offset) / slope;
        if (a > b) std::swap(a, b);
        lo = std::max(lo, a);
        hi = std::min(hi, b);
      };
      clip(c, bx);
      clip(s, by);
      if (hi < lo) continue;
      // Cell centres x0 + (i + 0.5) cell within [lo, hi], one cell of slack for rounding
      // (CellIndex decides).
      const int i0 = std::max(0, static_cast<int>(std::floor((lo - x0) / cell - 0.5)));
      const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((hi - x0) / cell - 0.5)));
      for (int i = i0; i <= i1; ++i) {
        const size_t k = static_cast<size_t>(j) * g.nx + i;
        const Eigen::Vector2d& p = g.centers[k];
        const Eigen::Vector2d local(inv.x_m + c * p.x() - s * p.y(),
                                    inv.y_m + s * p.x() + c * p.y());
        // Outside the grid the likelihood is the far one, already counted in far_total.
        const int cell_index = grid_model.CellIndex(local);
        if (cell_index < 0) continue;
        if (!detected) {
          const float* v = &none[static_cast<size_t>(cell_index) * nc];
          for (size_t m = 0; m < nc; ++m) logp[m][k] += scale * (v[m] - far[m]);
          continue;
        }
        for (size_t m = 0; m < nc; ++m) {
          double v = -far[m];
          for (int a = 0; a < na; ++a) v += models[m]->LogLikelihoodAt(a, cell_index, counts[a]);
          logp[m][k] += scale * v;
        }
      }
    }
  }
  for (size_t m = 0; m < nc; ++m)
    for (double& v : logp[m]) v += far_total[m];
}

// Adds the path prior (TagPosteriorOptions::path_prior_m) to every cell of `logp`.
void AddPathPrior(std::span<const TagObservation> observations, double x0, double y0, double cell,
                  double flat_m, double sigma_m, double floor, const Grid& g,
                  std::vector<double>& logp) {
  const double log_floor = floor > 0.0 ? std::log(floor) : -std::numeric_limits<double>::infinity();
  // Cells farther than this from every pose get the fall-off at its cap: where it meets the
  // floor, or 4 sigma (e^-8) without one.
  const double cap = floor > std::exp(-8.0) ? std::sqrt(-2.0 * std::log(floor)) : 4.0;
  const double reach = flat_m + cap * sigma_m;
  std::vector<double> d2(logp.size(), reach * reach);
  for (const auto& o : observations) {
    const int i0 = std::max(0, static_cast<int>(std::floor((o.pose.x_m - reach - x0) / cell)));
    const int i1 =
        std::min(g.nx - 1, static_cast<int>(std::floor((o.pose.x_m + reach - x0) / cell)));
    const int j0 = std::max(0, static_cast<int>(std::floor((o.pose.y_m - reach - y0) / cell)));
    const int j1 =
        std::min(g.ny - 1, static_cast<int>(std::floor((o.pose.y_m + reach - y0) / cell)));
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const size_t k = static_cast<size_t>(j) * g.nx + i;
        const double dx = g.centers[k].x() - o.pose.x_m, dy = g.centers[k].y() - o.pose.y_m;
        d2[k] = std::min(d2[k], dx * dx + dy * dy);
      }
    }
  }
  for (size_t k = 0; k < logp.size(); ++k) {
    const double beyond = std::max(0.0, std::sqrt(d2[k]) - flat_m);
    logp[k] += std::max(-beyond * beyond / (2.0 * sigma_m * sigma_m), log_floor);
  }
}

// Adds the site plan prior (TagPosteriorOptions::site_plan) to every cell of `logp`.
void AddSitePlanPrior(const TagPosteriorOptions& options, const Grid& g,
                      std::vector<double>& logp) {
  const SitePlan& plan = *options.site_plan;
  const double sigma = std::max(1e-3, options.site_plan_sigma_m);
  const double log_floor = options.site_plan_floor > 0.0 ? std::log(options.site_plan_floor)
                                                         : -std::numeric_limits<double>::infinity();
  const double flat = std::max(0.0, options.site_plan_margin_m) + 0.5 * g.cell;
  // Beyond where the fall-off meets the floor (or 4 sigma without one) every cell is alike.
  const double cap = options.site_plan_floor > std::exp(-8.0)
                         ? std::sqrt(-2.0 * std::log(options.site_plan_floor))
                         : 4.0;
  const double reach = flat + cap * sigma;
  for (size_t k = 0; k < logp.size(); ++k) {
    const double beyond = std::max(0.0, plan.DistanceM(g.centers[k], reach) - flat);
    logp[k] += std::max(-beyond * beyond / (2.0 * sigma * sigma), log_floor);
  }
}

Grid Evaluate(std::span<const TagObservation> observations, const DetectionModel& model, double x0,
              double y0, double x1, double y1, double cell, double temperature,
              const TagPosteriorOptions& options) {
  Grid g;
  g.cell = cell;
  g.nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell)));
  g.ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell)));
  g.centers.resize(static_cast<size_t>(g.nx) * g.ny);
  for (int j = 0; j < g.ny; ++j)
    for (int i = 0; i < g.nx; ++i)
      g.centers[j * g.nx + i] = {x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell};
  // Per gain class (or the pooled model), the log-likelihood per cell; the posterior mixes them.
  std::vector<const DetectionModel*> models;
  std::vector<double> log_weights;
  for (int cls = 0; cls < model.num_gain_classes(); ++cls) {
    models.push_back(&model.gain_class(cls));
    log_weights.push_back(std::log(model.gain_class_weight(cls)));
  }
  if (models.empty()) {
    models.push_back(&model);
    log_weights.push_back(0.0);
  }
  std::vector<std::vector<double>> logp_class(models.size(),
                                              std::vector<double>(g.centers.size(), 0.0));
  bool same_grid = true;
  for (const DetectionModel* m : models) same_grid &= m->SameGrid(*models[0]);
  if (same_grid) {
    AddLogLikelihood(observations, models, x0, y0, cell, temperature, g, logp_class);
  } else {
    for (size_t m = 0; m < models.size(); ++m) {
      std::vector<std::vector<double>> one(1, std::vector<double>(g.centers.size(), 0.0));
      AddLogLikelihood(observations, std::span<const DetectionModel* const>(&models[m], 1), x0, y0,
                       cell, temperature, g, one);
      logp_class[m] = std::move(one[0]);
    }
  }
  std::vector<double> logp(g.centers.size(), -std::numeric_limits<double>::infinity());
  for (size_t m = 0; m < models.size(); ++m) {
    for (size_t k = 0; k < logp.size(); ++k) {
      const double v = logp_class[m][k] + log_weights[m];
      const double hi = std::max(logp[k], v);
      logp[k] = hi + std::log(std::exp(logp[k] - hi) + std::exp(v - hi));
    }
  }
  const double path_prior_m =
      options.path_prior_m < 0.0 ? model.path_prior_m() : options.path_prior_m;
  if (path_prior_m > 0.0)
    AddPathPrior(observations, x0, y0, cell, path_prior_m,
                 std::max(1e-3, options.path_prior_sigma_m), PathPriorFloor(options), g, logp);
  if (HasSitePlan(options)) AddSitePlanPrior(options, g, logp);
  const double peak = *std::max_element(logp.begin(), logp.end());
  g.w.resize(logp.size());
  for (size_t k = 0; k < g.w.size(); ++k) {
    g.w[k] = std::exp(logp[k] - peak);
    g.total += g.w[k];
    if (g.w[k] > g.w[g.argmax]) g.argmax = k;
  }
  return g;
}

// Cells 4-connected to `seed` with weight at least `floor` (the peak has weight 1), labelled `id`.
double FloodFill(const Grid& g, size_t seed, double floor, int id, std::vector<int>& label) {
  double mass = 0.0;
  std::vector<size_t> stack(1, seed);
  label[seed] = id;
  while (!stack.empty()) {
    const size_t k = stack.back();
    stack.pop_back();
    mass += g.w[k] / g.total;
    const int i = static_cast<int>(k % g.nx), j = static_cast<int>(k / g.nx);
    const int ni[4] = {i - 1, i + 1, i, i}, nj[4] = {j, j, j - 1, j + 1};
    for (int q = 0; q < 4; ++q) {
      if (ni[q] < 0 || nj[q] < 0 || ni[q] >= g.nx || nj[q] >= g.ny) continue;
      const size_t n = static_cast<size_t>(nj[q]) * g.nx + ni[q];
      if (label[n] >= 0 || g.w[n] < floor) continue;
      label[n] = id;
      stack.push_back(n);
    }
  }
  return mass;
}

// Weiszfeld's iteration for the point minimising sum_k w_k |c_k - m|, from `start`.
Eigen::Vector2d SpatialMedian(const Grid& g, Eigen::Vector2d start) {
  Eigen::Vector2d m = start;
  const double floor = 1e-9 * g.total;
  for (int iter = 0; iter < 100; ++iter) {
    Eigen::Vector2d num = Eigen::Vector2d::Zero();
    double den = 0.0;
    for (size_t k = 0; k < g.w.size(); ++k) {
      if (g.w[k] < floor) continue;
      // A cell centre on the iterate would divide by zero; a quarter cell stands in for the
      // distance to the cell's own mass.
      const double d = std::max((g.centers[k] - m).norm(), 0.25 * g.cell);
      num += (g.w[k] / d) * g.centers[k];
      den += g.w[k] / d;
    }
    const Eigen::Vector2d next = num / den;
    const double step = (next - m).norm();
    m = next;
    if (step < 1e-3 * g.cell) break;
  }
  return m;
}

}  // namespace

double Radius95(const Eigen::Matrix2d& covariance) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(covariance);
  return std::sqrt(5.991 * std::max(0.0, eig.eigenvalues().maxCoeff()));
}

bool HasSitePlan(const TagPosteriorOptions& options) {
  return options.site_plan && !options.site_plan->empty();
}

double PathPriorFloor(const TagPosteriorOptions& options) {
  if (options.path_prior_floor >= 0.0) return options.path_prior_floor;
  return HasSitePlan(options) ? 0.5 : 0.2;
}

double CovarianceScale(const TagPosteriorOptions& options, const DetectionModel& model) {
  if (options.covariance_scale >= 0.0) return options.covariance_scale;
  return model.covariance_scale() > 0.0 ? model.covariance_scale() : kDefaultCovarianceScale;
}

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
  const double temperature = std::max(1e-6, options.temperature);
  const Grid coarse = Evaluate(observations, model, x0 - margin, y0 - margin, x1 + margin,
                               y1 + margin, coarse_cell, temperature, options);
  double fx0 = std::numeric_limits<double>::infinity(), fy0 = fx0, fx1 = -fx0, fy1 = -fx0;
  for (size_t k = 0; k < coarse.w.size(); ++k) {
    if (coarse.w[k] < 1e-6) continue;
    fx0 = std::min(fx0, coarse.centers[k].x());
    fy0 = std::min(fy0, coarse.centers[k].y());
    fx1 = std::max(fx1, coarse.centers[k].x());
    fy1 = std::max(fy1, coarse.centers[k].y());
  }
  const Grid g =
      Evaluate(observations, model, fx0 - coarse_cell, fy0 - coarse_cell, fx1 + coarse_cell,
               fy1 + coarse_cell, options.cell_m, temperature, options);
  const double cell = g.cell;
  const auto& w = g.w;
  const auto& centers = g.centers;
  const size_t argmax = g.argmax;

  // Modes: 4-connected components of cells above mode_floor of the peak.
  std::vector<int> label(w.size(), -1);
  std::vector<double> masses;
  for (size_t seed = 0; seed < w.size(); ++seed) {
    if (label[seed] >= 0 || w[seed] < options.mode_floor) continue;
    const int id = static_cast<int>(masses.size());
    masses.push_back(FloodFill(g, seed, options.mode_floor, id, label));
  }
  // The cells the summary is taken over: all, or the main mode's region.
  std::vector<char> member(w.size(), 1);
  double mass = 1.0;
  if (options.summary == TagSummary::kMainMode || options.summary == TagSummary::kPeak) {
    std::vector<int> region(w.size(), -1);
    mass = FloodFill(g, argmax, options.cluster_floor, 0, region);
    for (size_t k = 0; k < w.size(); ++k) member[k] = region[k] == 0;
  }
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double sum = 0.0;
  for (size_t k = 0; k < w.size(); ++k) {
    if (!member[k]) continue;
    mean += w[k] * centers[k];
    sum += w[k];
  }
  mean /= sum;
  if (options.summary == TagSummary::kPeak) mean = centers[argmax];
  if (options.summary == TagSummary::kMedian) mean = SpatialMedian(g, mean);
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (size_t k = 0; k < w.size(); ++k) {
    if (!member[k]) continue;
    const Eigen::Vector2d d = centers[k] - mean;
    cov += (w[k] / sum) * d * d.transpose();
  }
  out.num_modes = 0;
  for (double m : masses) out.num_modes += m >= options.min_mode_mass;
  out.num_modes = std::max(out.num_modes, 1);
  // The scale corrects the width of one mode; the distance between modes is ambiguity the reads
  // leave, kept whole.
  if (out.num_modes == 1) {
    out.unscaled_spread = cov;
    cov *= CovarianceScale(options, model);
  }
  // The grid's own resolution is a floor on the spread (uniform within a cell: cell²/12).
  cov += Eigen::Matrix2d::Identity() * (cell * cell / 12.0);
  // The trajectory's uncertainty: each detecting pose's error moves its evidence, and so the tag,
  // by about as much (first order; the mean over the poses, since their errors are correlated
  // along the path rather than independent).
  Eigen::Matrix2d trajectory = Eigen::Matrix2d::Zero();
  double detecting_weight = 0.0;
  for (const auto& o : observations) {
    bool detected = false;
    for (uint32_t c : o.counts) detected |= c > 0;
    if (!detected) continue;
    const double w = std::max(0.0, o.weight);
    const double d2 = (mean - o.pose.translation()).squaredNorm();
    trajectory += w * (o.position_var_m2 + o.heading_var_rad2 * d2) * Eigen::Matrix2d::Identity();
    detecting_weight += w;
  }
  if (detecting_weight > 0.0) trajectory /= detecting_weight;
  cov += trajectory;
  out.trajectory_covariance = trajectory;
  out.places = detecting_weight;
  const double radius_bound =
      options.unplaced_radius_m < 0.0 ? model.ReachM() : options.unplaced_radius_m;
  out.unplaced = detecting_weight < options.unplaced_min_places ||
                 (radius_bound > 0.0 && Radius95(cov) > radius_bound);
  out.summary_mass = mass;
  out.peak_mass = label[argmax] >= 0 ? masses[label[argmax]] : 0.0;
  out.mean = mean;
  out.covariance = cov;
  out.map_point = centers[argmax];
  out.valid = true;
  return out;
}

}  // namespace tagfleet::slam
