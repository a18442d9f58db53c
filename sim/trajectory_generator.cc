#include "sim/trajectory_generator.h"

#include <algorithm>
#include <cmath>

namespace tagfleet::sim {
namespace {

constexpr double kGridStepM = 0.02;

// Time-parametrised drive along one run: (t, s) pairs with s non-decreasing; a stop appears as
// two entries with the same s.
struct RunTimeline {
  const DriveRun* run = nullptr;
  LateralWander wander;
  std::vector<double> t_s;
  std::vector<double> s_m;

  double duration_s() const { return t_s.back(); }

  double SAt(double t) const {
    if (t <= t_s.front()) return s_m.front();
    if (t >= t_s.back()) return s_m.back();
    const size_t hi =
        static_cast<size_t>(std::upper_bound(t_s.begin(), t_s.end(), t) - t_s.begin());
    const size_t lo = hi - 1;
    const double span = t_s[hi] - t_s[lo];
    const double a = span > 0.0 ? (t - t_s[lo]) / span : 0.0;
    return s_m[lo] + a * (s_m[hi] - s_m[lo]);
  }

  slam::Pose2 PoseAt(double s) const {
    const SmoothPath::Sample c = run->path.At(s);
    const double w = wander.OffsetM(s), dw = wander.Slope(s);
    const Eigen::Vector2d normal(-std::sin(c.heading_rad), std::cos(c.heading_rad));
    const Eigen::Vector2d p = c.position_m + w * normal;
    // Heading of the offset curve c(s) + w(s) n(s): tangent (1 - k w) t + w' n.
    const double heading = c.heading_rad + std::atan2(dw, 1.0 - c.curvature_per_m * w);
    return slam::Pose2(p.x(), p.y(), slam::WrapAngle(heading));
  }
};

RunTimeline TimeRun(const DriveRun& run, const MotionSpec& spec, Rng& rng) {
  RunTimeline tl;
  tl.run = &run;
  tl.wander = LateralWander::Random(spec.wander, run.length_m, rng);
  const double length = run.length_m;
  const int n = std::max(2, static_cast<int>(std::ceil(length / kGridStepM)) + 1);
  const double ds = length / (n - 1);
  std::vector<double> vmax(static_cast<size_t>(n));
  double cruise = Uniform(rng, spec.min_speed_mps, spec.max_speed_mps);
  double next_change = Uniform(rng, spec.speed_change_min_m, spec.speed_change_max_m);
  for (int i = 0; i < n; ++i) {
    const double s = i * ds;
    while (s >= next_change) {
      cruise = Uniform(rng, spec.min_speed_mps, spec.max_speed_mps);
      next_change += Uniform(rng, spec.speed_change_min_m, spec.speed_change_max_m);
    }
    const double k = std::abs(run.path.At(s).curvature_per_m);
    const double curve_limit = k > 1e-9 ? std::sqrt(spec.max_lateral_accel_mps2 / k) : cruise;
    vmax[static_cast<size_t>(i)] = std::min(cruise, curve_limit);
  }
  std::vector<int> stop_index;
  for (const Stop& stop : run.stops) {
    const int i = std::clamp(static_cast<int>(std::lround(stop.s_m / ds)), 0, n - 1);
    stop_index.push_back(i);
    vmax[static_cast<size_t>(i)] = 0.0;
  }
  vmax.front() = 0.0;
  vmax.back() = 0.0;
  std::vector<double> v = vmax;
  for (int i = 1; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    v[k] = std::min(v[k], std::sqrt(v[k - 1] * v[k - 1] + 2.0 * spec.accel_mps2 * ds));
  }
  for (int i = n - 2; i >= 0; --i) {
    const size_t k = static_cast<size_t>(i);
    v[k] = std::min(v[k], std::sqrt(v[k + 1] * v[k + 1] + 2.0 * spec.decel_mps2 * ds));
  }
  double t = 0.0;
  size_t next_stop = 0;
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    if (i > 0) t += 2.0 * ds / std::max(v[k - 1] + v[k], 0.04);
    tl.t_s.push_back(t);
    tl.s_m.push_back(i * ds);
    while (next_stop < stop_index.size() && stop_index[next_stop] == i) {
      t += run.stops[next_stop].duration_s;
      tl.t_s.push_back(t);
      tl.s_m.push_back(i * ds);
      ++next_stop;
    }
  }
  return tl;
}

// On-the-spot turn by delta_rad with a trapezoidal (or triangular) angular speed profile.
struct Rotation {
  slam::Pose2 start;
  double delta_rad = 0.0;
  double omega = 0.0, alpha = 0.0;
  double ramp_s = 0.0, cruise_s = 0.0;

  double duration_s() const { return 2.0 * ramp_s + cruise_s; }

  static Rotation Make(const slam::Pose2& start, double delta, const MotionSpec& spec) {
    Rotation r;
    r.start = start;
    r.delta_rad = delta;
    r.alpha = spec.rotate_accel_radps2;
    const double a = std::abs(delta);
    r.omega = std::min(spec.rotate_speed_radps, std::sqrt(a * r.alpha));
    r.ramp_s = r.omega / r.alpha;
    r.cruise_s = r.omega > 0.0 ? std::max(0.0, (a - r.omega * r.ramp_s) / r.omega) : 0.0;
    return r;
  }

  slam::Pose2 At(double t) const {
    t = std::clamp(t, 0.0, duration_s());
    double angle;
    if (t < ramp_s) {
      angle = 0.5 * alpha * t * t;
    } else if (t < ramp_s + cruise_s) {
      angle = 0.5 * omega * ramp_s + omega * (t - ramp_s);
    } else {
      const double tr = duration_s() - t;
      angle = std::abs(delta_rad) - 0.5 * alpha * tr * tr;
    }
    const double signed_angle = delta_rad >= 0.0 ? angle : -angle;
    return slam::Pose2(start.x_m, start.y_m, slam::WrapAngle(start.theta_rad + signed_angle));
  }
};

}  // namespace

TimedTrajectory GenerateTrajectory(const Route& route, const MotionSpec& spec, Rng& rng) {
  // Phases in time order: standing, run, rotation, run, ..., standing.
  struct Phase {
    double t0_s = 0.0;
    double duration_s = 0.0;
    int run = -1;       // index into timelines, or -1
    int rotation = -1;  // index into rotations, or -1
    slam::Pose2 still;  // pose while standing
  };
  std::vector<RunTimeline> timelines;
  timelines.reserve(route.runs.size());
  for (const DriveRun& run : route.runs) timelines.push_back(TimeRun(run, spec, rng));
  std::vector<Rotation> rotations;
  std::vector<Phase> phases;
  double t = 0.0;
  const slam::Pose2 first = timelines.front().PoseAt(0.0);
  phases.push_back({t, spec.start_wait_s, -1, -1, first});
  t += spec.start_wait_s;
  for (size_t r = 0; r < timelines.size(); ++r) {
    if (r > 0) {
      const slam::Pose2 from = timelines[r - 1].PoseAt(timelines[r - 1].s_m.back());
      const slam::Pose2 to = timelines[r].PoseAt(0.0);
      double delta = slam::WrapAngle(to.theta_rad - from.theta_rad);
      // Turning back: either way round is as good, a human or planner picks one.
      if (std::abs(delta) > M_PI - 0.05 && Bernoulli(rng, 0.5)) {
        delta -= (delta > 0 ? 2.0 : -2.0) * M_PI;
      }
      rotations.push_back(Rotation::Make(slam::Pose2(to.x_m, to.y_m, from.theta_rad), delta, spec));
      phases.push_back(
          {t, rotations.back().duration_s(), -1, static_cast<int>(rotations.size()) - 1, {}});
      t += rotations.back().duration_s();
    }
    phases.push_back({t, timelines[r].duration_s(), static_cast<int>(r), -1, {}});
    t += timelines[r].duration_s();
  }
  const slam::Pose2 last = timelines.back().PoseAt(timelines.back().s_m.back());
  phases.push_back({t, spec.end_wait_s, -1, -1, last});
  t += spec.end_wait_s;

  TimedTrajectory out;
  out.duration_s = t;
  const long samples = static_cast<long>(std::floor(t / spec.sample_period_s + 1e-9)) + 1;
  size_t phase = 0;
  for (long k = 0; k < samples; ++k) {
    const double stamp = static_cast<double>(k) * spec.sample_period_s;
    while (phase + 1 < phases.size() && stamp >= phases[phase + 1].t0_s) ++phase;
    const Phase& ph = phases[phase];
    const double local = stamp - ph.t0_s;
    slam::Pose2 pose = ph.still;
    if (ph.run >= 0) {
      const RunTimeline& tl = timelines[static_cast<size_t>(ph.run)];
      pose = tl.PoseAt(tl.SAt(local));
    } else if (ph.rotation >= 0) {
      pose = rotations[static_cast<size_t>(ph.rotation)].At(local);
    }
    if (!out.poses.empty()) {
      const double step = (pose.translation() - out.poses.back().translation()).norm();
      out.length_m += step;
      if (step > 0.01 * spec.sample_period_s) out.moving_time_s += spec.sample_period_s;
    }
    out.stamps_s.push_back(stamp);
    out.poses.push_back(pose);
  }
  return out;
}

}  // namespace tagfleet::sim
