#include "services/mapper/testing/synthetic_fleet.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace tagfleet::mapper::testing {
namespace {

struct Tag {
  slam::TagIndex index;
  double x, y;
};

// Position on the rectangle's perimeter (counter-clockwise from its lower left corner).
slam::Pose2 OnLoop(double s, double x0, double y0, double w, double h) {
  const double p = 2 * (w + h);
  s = std::fmod(s, p);
  if (s < 0) s += p;
  if (s < w) return slam::Pose2(x0 + s, y0, 0.0);
  s -= w;
  if (s < h) return slam::Pose2(x0 + w, y0 + s, M_PI / 2);
  s -= h;
  if (s < w) return slam::Pose2(x0 + w - s, y0 + h, M_PI);
  s -= w;
  return slam::Pose2(x0, y0 + h - s, -M_PI / 2);
}

}  // namespace

size_t SyntheticFleet::inquiries() const {
  size_t n = 0;
  for (const auto& r : robots) n += r.inquiries;
  return n;
}

io::Dataset SyntheticFleet::ToDataset() const {
  io::Dataset d;
  d.antenna_names = antennas;
  d.tags = tags;
  d.tag_truth = tag_truth;
  for (const SyntheticRobot& r : robots) {
    for (const RobotMessage& m : r.messages) {
      if (m.is_inquiry()) {
        d.inquiries.push_back(std::get<slam::Inquiry>(m.body));
      } else {
        d.odometry.push_back(std::get<slam::OdometrySample>(m.body));
      }
    }
    for (const auto& t : r.truth) d.ground_truth.push_back(t);
  }
  return d;
}

SyntheticFleet MakeSyntheticFleet(const SyntheticFleetOptions& o) {
  SyntheticFleet fleet;
  std::mt19937_64 rng(o.seed);
  const double spacing = o.loop_height_m + 3 * o.shelf_offset_m + 5.0;
  std::vector<std::vector<Tag>> loop_tags(o.loops);
  uint64_t serial = 0;
  for (int l = 0; l < o.loops; ++l) {
    const double x0 = 0.0, y0 = l * spacing;
    const double perimeter = 2 * (o.loop_width_m + o.loop_height_m);
    for (double s = 0; s < perimeter; s += o.tag_spacing_m) {
      const slam::Pose2 p = OnLoop(s, x0, y0, o.loop_width_m, o.loop_height_m);
      for (double side : {1.0, -1.0}) {
        const double x = p.x_m - std::sin(p.theta_rad) * side * o.shelf_offset_m;
        const double y = p.y_m + std::cos(p.theta_rad) * side * o.shelf_offset_m;
        const std::string hex = fmt::format("30340000{:016X}", ++serial);
        const slam::TagIndex index = fleet.tags.Intern(*slam::Epc::Parse(hex));
        loop_tags[l].push_back({index, x, y});
        fleet.tag_truth.push_back({fleet.tags.epc(index), x, y});
      }
    }
  }
  const double dt = 1.0 / o.inquiry_hz;
  const int steps = static_cast<int>(o.duration_s * o.inquiry_hz);
  std::normal_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < o.robots; ++i) {
    SyntheticRobot robot;
    robot.name = fmt::format("r{}", i + 1);
    const int loop = i % o.loops;
    const double x0 = 0.0, y0 = loop * spacing;
    const double perimeter = 2 * (o.loop_width_m + o.loop_height_m);
    const int on_loop = (o.robots - loop + o.loops - 1) / o.loops;
    const double phase = perimeter * static_cast<double>(i / o.loops) / std::max(1, on_loop);
    // Distinct start times keep the global stamp order free of ties between robots.
    const double t0 = 0.0137 * i;
    slam::Pose2 odom;  // Odometry starts at the origin of the robot's own frame.
    slam::Pose2 prev_truth = OnLoop(phase, x0, y0, o.loop_width_m, o.loop_height_m);
    robot.start_pose = prev_truth;
    uint64_t seq = 0;
    for (int k = 0; k < steps; ++k) {
      const double t = t0 + k * dt;
      const double s = phase + o.speed_mps * k * dt;
      const slam::Pose2 truth = OnLoop(s, x0, y0, o.loop_width_m, o.loop_height_m);
      if (k > 0) {
        const slam::Pose2 inc = prev_truth.Between(truth);
        const double dist = std::hypot(inc.x_m, inc.y_m);
        const double scale = 1.0 + o.odometry_scale_noise * unit(rng);
        const double drift = o.odometry_heading_drift_rad_per_m * dist * (1.0 + 0.5 * unit(rng));
        odom = odom * slam::Pose2(inc.x_m * scale, inc.y_m * scale, inc.theta_rad + drift);
      }
      prev_truth = truth;
      robot.truth.push_back({robot.name, t, truth});
      robot.messages.push_back({++seq, slam::OdometrySample{robot.name, t, odom}});

      slam::Inquiry inquiry;
      inquiry.robot = robot.name;
      inquiry.stamp_s = t;
      inquiry.fingerprint.antennas.resize(2);
      const double c = std::cos(truth.theta_rad), sn = std::sin(truth.theta_rad);
      for (const Tag& tag : loop_tags[loop]) {
        const double dx = tag.x - truth.x_m, dy = tag.y - truth.y_m;
        const double d2 = dx * dx + dy * dy;
        if (d2 > 2.5 * 2.5) continue;
        const double lateral = -sn * dx + c * dy;  // > 0: left of the robot.
        const double lambda = 6.0 * std::exp(-d2 / (1.4 * 1.4));
        std::poisson_distribution<int> count(lambda);
        const int n = count(rng);
        if (n <= 0) continue;
        inquiry.fingerprint.antennas[lateral > 0 ? 0 : 1].push_back(
            {tag.index, static_cast<uint32_t>(std::min(n, 1000))});
      }
      for (auto& a : inquiry.fingerprint.antennas) slam::Canonicalize(a);
      robot.messages.push_back({++seq, std::move(inquiry)});
      ++robot.inquiries;
    }
    fleet.robots.push_back(std::move(robot));
  }
  return fleet;
}

std::vector<const RobotMessage*> SyntheticFleet::GlobalOrder() const {
  std::vector<const RobotMessage*> all;
  for (const auto& r : robots)
    for (const auto& m : r.messages) all.push_back(&m);
  std::stable_sort(all.begin(), all.end(), [](const RobotMessage* a, const RobotMessage* b) {
    if (a->stamp_s() != b->stamp_s()) return a->stamp_s() < b->stamp_s();
    return !a->is_inquiry() && b->is_inquiry();
  });
  return all;
}

io::CalibrationSet SyntheticCalibration() {
  std::vector<slam::CalibrationBin> bins;
  for (int b = 0; b < 10; ++b) {
    slam::CalibrationBin bin;
    bin.lo = b * 0.1;
    bin.hi = (b + 1) * 0.1;
    bin.count = bin.pooled_count = 1000;
    bin.pooled_lo = bin.lo;
    bin.pooled_hi = bin.hi;
    bin.usable = b >= 5;
    // Unrelated places below the usable bins: headings at random; the automatic threshold is then
    // the lowest usable edge.
    bin.heading_agrees = bin.usable ? bin.count : bin.count / 2;
    const double sigma_m = 0.2 + 0.8 * (1.0 - bin.hi);  // 0.2 m at 1.0, 0.6 m at 0.5
    // The loops' corners are sharp: matched places a metre apart may differ by 90 degrees.
    const double sigma_rad = 1.0;
    bin.second_moment =
        Eigen::Vector3d(sigma_m * sigma_m, sigma_m * sigma_m, sigma_rad * sigma_rad).asDiagonal();
    bins.push_back(bin);
  }
  io::CalibrationSet set;
  set.training_dataset = "synthetic";
  set.min_inquiries_per_m = 3.0;
  for (slam::SimilarityMeasure m : slam::kAllSimilarityMeasures) {
    io::CalibrationModel model;
    model.measure = m;
    model.theta_d_m = 1.0;
    model.exclusion_m = 10.0;
    model.num_pairs = 10000;
    model.calibration = slam::SimilarityCalibration(bins, 0.01, 0.005);
    set.models.push_back(model);
  }
  return set;
}

}  // namespace tagfleet::mapper::testing
