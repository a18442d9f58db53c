#include "sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <utility>

#include "sim/inventory_timeline.h"
#include "sim/odometry_noise.h"
#include "sim/path_planner.h"
#include "sim/random_streams.h"
#include "sim/tag_placement.h"
#include "sim/trajectory_generator.h"
#include "slam/core/odometry.h"

namespace tagfleet::sim {
namespace {

constexpr int kMaxRobots = 100;
constexpr double kMaxLengthM = 100000.0;
constexpr int kMaxChangeHorizonH = 1000;

std::string RobotId(int index) { return "r" + std::to_string(index + 1); }

// Robot poses at which each antenna runs its rounds: the reader cycles through the antennas in
// equal slots of the inquiry, which is stamped at its middle.
std::vector<slam::Pose2> AntennaSlotPoses(const slam::Trajectory& truth, double stamp_s,
                                          double period_s, size_t antennas) {
  std::vector<slam::Pose2> poses;
  poses.reserve(antennas);
  const double slot = period_s / static_cast<double>(antennas);
  for (size_t j = 0; j < antennas; ++j) {
    poses.push_back(truth.At(stamp_s - 0.5 * period_s + (static_cast<double>(j) + 0.5) * slot));
  }
  return poses;
}

}  // namespace

Status ValidateOptions(const SimulationOptions& o) {
  if (o.robots.has_value() && (*o.robots < 1 || *o.robots > kMaxRobots)) {
    return InvalidArgumentError("--robots must be between 1 and " + std::to_string(kMaxRobots) +
                                ", got " + std::to_string(*o.robots));
  }
  if (o.length_m.has_value() &&
      (!std::isfinite(*o.length_m) || *o.length_m < 1.0 || *o.length_m > kMaxLengthM)) {
    return InvalidArgumentError("--length must be between 1 and " +
                                std::to_string(static_cast<int>(kMaxLengthM)) + " m");
  }
  if (o.same_direction_probability.has_value() &&
      !(*o.same_direction_probability >= 0.0 && *o.same_direction_probability <= 1.0)) {
    return InvalidArgumentError("--same-direction-probability must lie in [0, 1], got " +
                                std::to_string(*o.same_direction_probability));
  }
  const InventoryChangeOptions& c = o.inventory_changes;
  for (const auto& [flag, value] :
       {std::pair<const char*, double>{"--moves-per-hour", c.moves_per_hour},
        {"--removals-per-hour", c.removals_per_hour},
        {"--additions-per-hour", c.additions_per_hour}}) {
    if (!(std::isfinite(value) && value >= 0.0 && value <= 1.0)) {
      return InvalidArgumentError(std::string(flag) + " must lie in [0, 1], got " +
                                  std::to_string(value));
    }
  }
  if (c.horizon_h < 1 || c.horizon_h > kMaxChangeHorizonH) {
    return InvalidArgumentError("--change-horizon-h must be between 1 and " +
                                std::to_string(kMaxChangeHorizonH) + ", got " +
                                std::to_string(c.horizon_h));
  }
  return Status::Ok();
}

StatusOr<SimulationResult> Simulate(const SimulationOptions& options) {
  TAGFLEET_ASSIGN_OR_RETURN(ScenarioConfig config, ScenarioByName(options.scenario));
  return SimulateScenario(config, options);
}

StatusOr<SimulationResult> SimulateScenario(const ScenarioConfig& config,
                                            const SimulationOptions& options) {
  TAGFLEET_RETURN_IF_ERROR(ValidateOptions(options));
  const uint64_t seed = options.seed;
  const int robots = options.robots.value_or(config.default_robots);
  const Layout& layout = config.layout;

  Rng tag_rng = MakeStream(seed, "tags");
  const std::vector<SimTag> tags = PlaceTags(layout, config.tags, config.epc_code, tag_rng);
  Rng inventory_rng = MakeStream(seed, "inventory");
  InventoryTimeline timeline = BuildInventoryTimeline(layout, config.tags, config.epc_code, tags,
                                                      options.inventory_changes, inventory_rng);

  SimulationResult result;
  io::Dataset& ds = result.dataset;
  SimulationSummary& summary = result.summary;
  ds.antenna_names = {"left", "right"};
  // Each fingerprint antenna is a pair of patches: its mount is their mean; the reader is
  // symmetric about the robot's axis, so left and right mirror each other.
  for (int pair = 0; pair < 2; ++pair) {
    io::AntennaMount m;
    m.antenna = ds.antenna_names[pair];
    m.mirror = ds.antenna_names[1 - pair];
    int n = 0;
    for (const AntennaMount& a : config.rfid.antennas) {
      if (a.pair != pair) continue;
      m.x_m += a.x_m;
      m.y_m += a.y_m;
      m.yaw_rad += a.yaw_rad;
      ++n;
    }
    if (n > 0) {
      m.x_m /= n;
      m.y_m /= n;
      m.yaw_rad /= n;
    }
    ds.antenna_mounts.push_back(m);
  }
  for (const SimTag& t : tags) {
    ds.tags.Intern(t.epc);
    ds.tag_truth.push_back({t.epc, t.position_m.x(), t.position_m.y()});
  }
  // Added tags after the initial ones, in the order they appear: the order ReadDataset interns
  // them in, and the indices BuildInventoryTimeline gave them.
  for (const io::TagChangeTruth& c : timeline.changes) {
    if (c.kind == slam::TagChangeKind::kAppeared) ds.tags.Intern(c.epc);
  }
  ds.tag_changes = std::move(timeline.changes);
  summary.changes_enabled = options.inventory_changes.any();
  summary.change_horizon_h = options.inventory_changes.horizon_h;
  summary.tags_moved = timeline.moves;
  summary.tags_removed = timeline.removals;
  summary.tags_added = timeline.additions;
  const RfidSensorModel model(config.rfid, layout, std::move(timeline.versions));
  for (const Obstacle& o : layout.obstacles) {
    ds.layout.push_back({o.kind, o.rect.x0_m, o.rect.y0_m, o.rect.x1_m, o.rect.y1_m});
  }
  summary.scenario = config.name;
  summary.seed = seed;
  summary.tags = tags.size();
  summary.floor_area_m2 = layout.FloorAreaM2();

  const OdometryNoiseParams odometry_params = [&] {
    if (!options.noise_free_odometry) return config.odometry;
    OdometryNoiseParams p = OdometryNoiseParams::NoiseFree();
    p.wheelbase_m = config.odometry.wheelbase_m;
    return p;
  }();

  std::vector<double> tag_sums(static_cast<size_t>(config.rfid.num_pairs), 0.0);
  uint64_t detection_entries = 0, detection_counts = 0;
  std::set<slam::TagIndex> seen;
  // A pair's count is at most rounds x antennas of the pair; antennas.size() bounds the latter.
  summary.count_histogram.assign(
      static_cast<size_t>(config.rfid.rounds_per_antenna) * config.rfid.antennas.size() + 1, 0);
  for (int r = 0; r < robots; ++r) {
    const uint64_t index = static_cast<uint64_t>(r);
    const std::string robot = RobotId(r);
    Rng length_rng = MakeStream(seed, "length", index);
    Rng route_rng = MakeStream(seed, "route", index);
    Rng motion_rng = MakeStream(seed, "motion", index);
    Rng odometry_rng = MakeStream(seed, "odometry", index);
    Rng timing_rng = MakeStream(seed, "inquiry-timing", index);
    Rng rfid_rng = MakeStream(seed, "rfid", index);

    const double length = options.length_m.value_or(
        Uniform(length_rng, config.default_length_min_m, config.default_length_max_m));
    Route route;
    if (config.route_kind == RouteKind::kCorridor) {
      CorridorRouteSpec spec = config.corridor;
      spec.length_m = length;
      route = PlanCorridorRoute(spec, route_rng);
    } else {
      const int start = config.start_at_docks && !layout.dock_nodes.empty()
                            ? layout.dock_nodes[index % layout.dock_nodes.size()]
                            : static_cast<int>(UniformIndex(route_rng, layout.graph.size()));
      LoopRouteSpec spec = config.loops;
      spec.length_m = length;
      if (options.same_direction_probability)
        spec.same_direction_probability = *options.same_direction_probability;
      route = PlanLoopRoute(layout.graph, start, spec, route_rng);
    }
    if (route.runs.empty()) return InternalError("no route for robot " + robot);
    const TimedTrajectory truth = GenerateTrajectory(route, config.motion, motion_rng);

    const OdometryBias bias = DrawOdometryBias(odometry_params, odometry_rng);
    const std::vector<slam::Pose2> odom =
        IntegrateOdometry(truth.poses, odometry_params, bias, odometry_rng);
    for (size_t k = 0; k < truth.poses.size(); ++k) {
      ds.ground_truth.push_back({robot, truth.stamps_s[k], truth.poses[k]});
      ds.odometry.push_back({robot, truth.stamps_s[k], odom[k]});
    }

    slam::Trajectory truth_track;
    truth_track.stamps_s = truth.stamps_s;
    truth_track.poses = truth.poses;
    const double period = config.inquiry_period_s;
    double stamp = Uniform(timing_rng, 0.5 * period, 1.5 * period);
    size_t inquiries = 0;
    ReadStats stats;
    while (stamp + 0.5 * period <= truth.duration_s) {
      const std::vector<slam::Pose2> poses =
          AntennaSlotPoses(truth_track, stamp, period, config.rfid.antennas.size());
      slam::Inquiry inquiry{robot, stamp, model.InquireAt(stamp, poses, rfid_rng, &stats)};
      for (size_t a = 0; a < inquiry.fingerprint.antennas.size(); ++a) {
        const auto& counts = inquiry.fingerprint.antennas[a];
        tag_sums[a] += static_cast<double>(counts.size());
        detection_entries += counts.size();
        for (const auto& tc : counts) {
          detection_counts += tc.count;
          ++summary.count_histogram[std::min<size_t>(tc.count, summary.count_histogram.size() - 1)];
          seen.insert(tc.tag);
        }
      }
      ds.inquiries.push_back(std::move(inquiry));
      ++inquiries;
      stamp += period + Uniform(timing_rng, -config.inquiry_jitter_s, config.inquiry_jitter_s);
    }
    summary.reads.Add(stats);
    summary.inquiries += inquiries;
    summary.robots.push_back({robot, truth.poses.front(), truth.length_m, truth.duration_s,
                              truth.moving_time_s, inquiries});
  }
  summary.mean_tags_per_inquiry.resize(tag_sums.size(), 0.0);
  for (size_t a = 0; a < tag_sums.size(); ++a) {
    summary.mean_tags_per_inquiry[a] =
        summary.inquiries > 0 ? tag_sums[a] / static_cast<double>(summary.inquiries) : 0.0;
  }
  summary.mean_count_per_detection =
      detection_entries > 0
          ? static_cast<double>(detection_counts) / static_cast<double>(detection_entries)
          : 0.0;
  summary.tags_ever_detected = seen.size();
  return result;
}

std::string FormatSummary(const SimulationSummary& s) {
  std::string out;
  char line[256];
  double length = 0.0, duration = 0.0;
  for (const auto& r : s.robots) {
    length += r.length_m;
    duration += r.duration_s;
  }
  std::snprintf(line, sizeof(line),
                "scenario %s, seed %llu: %zu robot(s), %.1f m driven in %.1f min, %zu inquiries "
                "(%.2f per s)\n",
                s.scenario.c_str(), static_cast<unsigned long long>(s.seed), s.robots.size(),
                length, duration / 60.0, s.inquiries,
                duration > 0.0 ? static_cast<double>(s.inquiries) / duration : 0.0);
  out += line;
  for (const auto& r : s.robots) {
    std::snprintf(line, sizeof(line),
                  "  %s: start (%.2f, %.2f, %.2f rad), %.1f m, %.1f s, mean speed while moving "
                  "%.2f m/s, %zu inquiries\n",
                  r.robot.c_str(), r.start_pose.x_m, r.start_pose.y_m, r.start_pose.theta_rad,
                  r.length_m, r.duration_s,
                  r.moving_time_s > 0.0 ? r.length_m / r.moving_time_s : 0.0, r.inquiries);
    out += line;
  }
  std::snprintf(line, sizeof(line), "tags: %zu on %.1f m^2, %zu detected at least once\n", s.tags,
                s.floor_area_m2, s.tags_ever_detected);
  out += line;
  static const char* kNames[] = {"left", "right"};
  out += "mean tags detected per inquiry:";
  for (size_t a = 0; a < s.mean_tags_per_inquiry.size(); ++a) {
    std::snprintf(line, sizeof(line), " %s %.2f", a < 2 ? kNames[a] : "?",
                  s.mean_tags_per_inquiry[a]);
    out += line;
  }
  std::snprintf(line, sizeof(line), " (mean count per detected tag %.2f)\n",
                s.mean_count_per_detection);
  out += line;
  uint64_t entries = 0;
  for (const uint64_t n : s.count_histogram) entries += n;
  out += "counts of detected tags:";
  for (size_t c = 1; c < s.count_histogram.size(); ++c) {
    if (s.count_histogram[c] == 0) continue;
    std::snprintf(line, sizeof(line), " %zu:%.1f%%", c,
                  100.0 * static_cast<double>(s.count_histogram[c]) /
                      static_cast<double>(std::max<uint64_t>(entries, 1)));
    out += line;
  }
  out += "\n";
  const uint64_t reads = s.reads.reads;
  const auto frac = [&](double n) {
    return reads > 0 ? 100.0 * n / static_cast<double>(reads) : 0.0;
  };
  double beyond5 = 0.0, beyond8 = 0.0;
  for (int b = 5; b < ReadStats::kRangeBins; ++b) {
    const double n = static_cast<double>(s.reads.reads_by_range[static_cast<size_t>(b)]);
    beyond5 += n;
    if (b >= 8) beyond8 += n;
  }
  std::snprintf(line, sizeof(line),
                "reads: %llu, %.1f%% by reflection only, %.1f%% beyond 5 m, %.1f%% beyond 8 m, "
                "longest %.1f m\n",
                static_cast<unsigned long long>(reads), frac(s.reads.reflection_only_reads),
                frac(beyond5), frac(beyond8), s.reads.max_range_m);
  out += line;
  if (s.changes_enabled) {
    std::snprintf(line, sizeof(line),
                  "inventory changes over the first %d h: %zu moved, %zu missing, %zu appeared\n",
                  s.change_horizon_h, s.tags_moved, s.tags_removed, s.tags_added);
    out += line;
  }
  return out;
}

}  // namespace tagfleet::sim
