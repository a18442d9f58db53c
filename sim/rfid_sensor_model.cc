#include "sim/rfid_sensor_model.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace tagfleet::sim {
namespace {

constexpr double kSpeedOfLightMPerS = 299792458.0;

double NormalCdf(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// Binomial(n, p) by inverting its distribution function at u in [0, 1).
uint32_t SampleBinomial(int n, double p, double u) {
  if (p <= 0.0) return 0;
  if (p >= 1.0) return static_cast<uint32_t>(n);
  const double q = 1.0 - p;
  double pk = 1.0;
  for (int i = 0; i < n; ++i) pk *= q;
  double cdf = pk;
  int k = 0;
  while (u >= cdf && k < n) {
    pk *= static_cast<double>(n - k) / static_cast<double>(k + 1) * p / q;
    ++k;
    cdf += pk;
  }
  return static_cast<uint32_t>(k);
}

}  // namespace

RfidSensorParams RfidSensorParams::TwoPairsAt45Degrees() {
  RfidSensorParams p;
  const double yaw = M_PI / 4.0;
  // Front corners of a 0.52 m round body; lower and upper patch of each pair.
  p.antennas = {
      {0.15, 0.17, 0.55, yaw, 0.0, 0},
      {0.15, 0.17, 0.95, yaw, 0.0, 0},
      {0.15, -0.17, 0.55, -yaw, 0.0, 1},
      {0.15, -0.17, 0.95, -yaw, 0.0, 1},
  };
  return p;
}

double FreeSpacePathLossDb(double range_m, double frequency_hz) {
  const double lambda = kSpeedOfLightMPerS / frequency_hz;
  const double d = std::max(range_m, 0.1);
  return 20.0 * std::log10(4.0 * M_PI * d / lambda);
}

double ReaderAntennaGainDb(double off_boresight_rad, const RfidSensorParams& p) {
  const double x = off_boresight_rad / p.reader_beamwidth_rad;
  return -std::min(12.0 * x * x, p.reader_front_to_back_db);
}

namespace {

// The dipole pattern from c = |cos(angle to the axis)|, which avoids an acos per link.
double DipolePatternDbFromCos(double c) {
  const double s2 = 1.0 - c * c;
  if (s2 < 1e-12) return -30.0;
  const double f = std::cos(0.5 * M_PI * c);
  return std::max(-30.0, 10.0 * std::log10(std::max(f * f / s2, 1e-30)));
}

}  // namespace

double DipolePatternDb(double angle_to_axis_rad) {
  return DipolePatternDbFromCos(std::abs(std::cos(angle_to_axis_rad)));
}

double BackSideLossDb(double facing_cos, const RfidSensorParams& p) {
  const double t = std::clamp((0.2 - facing_cos) / 0.4, 0.0, 1.0);
  return t * p.back_side_loss_db;
}

double LinkMarginDb(const LinkGeometry& g, const RfidSensorParams& p) {
  return p.eirp_dbm + ReaderAntennaGainDb(g.off_boresight_rad, p) + p.tag_gain_dbi +
         DipolePatternDb(g.dipole_angle_rad) - FreeSpacePathLossDb(g.range_m, p.frequency_hz) -
         p.polarization_loss_db - g.mounting_loss_db - BackSideLossDb(g.facing_cos, p) -
         g.penetration_loss_db + g.multipath_db - p.tag_sensitivity_dbm;
}

double ReflectionProbability(double range_m, const RfidSensorParams& p) {
  if (range_m > p.max_read_range_m) return 0.0;
  const double d = std::max(range_m, 1.0);
  return p.reflection_probability_at_1m / (d * d);
}

double RoundDetectionProbability(const LinkGeometry& g, const RfidSensorParams& p) {
  if (g.range_m > p.max_read_range_m) return 0.0;
  const double direct = NormalCdf(LinkMarginDb(g, p) / p.round_fading_stddev_db);
  const double reflected = ReflectionProbability(g.range_m, p);
  return (1.0 - p.miss_probability) * (1.0 - (1.0 - direct) * (1.0 - reflected));
}

AntennaPose AntennaInMap(const slam::Pose2& robot, const AntennaMount& mount) {
  const Eigen::Vector2d xy = robot.TransformPoint({mount.x_m, mount.y_m});
  const double yaw = robot.theta_rad + mount.yaw_rad;
  return {{xy.x(), xy.y(), mount.z_m},
          {std::cos(mount.pitch_rad) * std::cos(yaw), std::cos(mount.pitch_rad) * std::sin(yaw),
           std::sin(mount.pitch_rad)}};
}

void ReadStats::Add(const ReadStats& o) {
  reads += o.reads;
  reflection_only_reads += o.reflection_only_reads;
  for (int i = 0; i < kRangeBins; ++i) {
    reads_by_range[static_cast<size_t>(i)] += o.reads_by_range[static_cast<size_t>(i)];
  }
  max_range_m = std::max(max_range_m, o.max_range_m);
}

namespace {

std::vector<TagVersion> StaticVersions(const std::vector<SimTag>& tags) {
  std::vector<TagVersion> versions;
  versions.reserve(tags.size());
  for (size_t i = 0; i < tags.size(); ++i) {
    versions.push_back({tags[i], static_cast<slam::TagIndex>(i)});
  }
  return versions;
}

std::vector<Eigen::Vector2d> HorizontalPositions(const std::vector<TagVersion>& versions) {
  std::vector<Eigen::Vector2d> xy;
  xy.reserve(versions.size());
  for (const TagVersion& v : versions) xy.emplace_back(v.tag.position_m.x(), v.tag.position_m.y());
  return xy;
}

}  // namespace

RfidSensorModel::RfidSensorModel(RfidSensorParams params, const Layout& layout,
                                 const std::vector<SimTag>& tags)
    : RfidSensorModel(std::move(params), layout, StaticVersions(tags)) {}

RfidSensorModel::RfidSensorModel(RfidSensorParams params, const Layout& layout,
                                 std::vector<TagVersion> versions)
    : params_(std::move(params)),
      layout_(layout),
      versions_(std::move(versions)),
      grid_(HorizontalPositions(versions_), 2.0) {
  for (const TagVersion& v : versions_) {
    multipath_stddev_db_ = std::max(multipath_stddev_db_, v.tag.multipath.stddev_db());
  }
}

LinkGeometry RfidSensorModel::Geometry(const AntennaPose& antenna, const SimTag& tag) const {
  LinkGeometry g;
  const Eigen::Vector3d d = tag.position_m - antenna.position_m;
  g.range_m = d.norm();
  const Eigen::Vector3d u = g.range_m > 1e-9 ? Eigen::Vector3d(d / g.range_m) : antenna.boresight;
  g.off_boresight_rad = std::acos(std::clamp(u.dot(antenna.boresight), -1.0, 1.0));
  g.dipole_angle_rad = std::acos(std::clamp(std::abs(u.dot(tag.dipole_axis)), 0.0, 1.0));
  g.facing_cos = -u.dot(tag.facing);
  g.mounting_loss_db = tag.mounting_loss_db;
  g.multipath_db = tag.multipath.GainDb(antenna.position_m);
  g.penetration_loss_db =
      layout_.PenetrationLossDb(antenna.position_m.head<2>(), tag.position_m.head<2>());
  return g;
}

slam::Fingerprint RfidSensorModel::InquireAt(double stamp_s,
                                             const std::vector<slam::Pose2>& pose_per_antenna,
                                             Rng& rng, ReadStats* stats) const {
  const RfidSensorParams& p = params_;
  slam::Fingerprint fp;
  fp.antennas.resize(static_cast<size_t>(p.num_pairs));
  std::vector<uint32_t> candidates;
  // Below this margin a direct read has probability < 1e-9 per round.
  const double hopeless_margin_db = -6.0 * p.round_fading_stddev_db;
  // Links this far below it before multipath are skipped (multipath and obstacles are the costly
  // terms). The field never exceeds sqrt(2 K) = 3.46 standard deviations, so a skipped link had
  // a direct read probability below 2e-7 per round.
  const double skip_margin_db = hopeless_margin_db - 3.0 * multipath_stddev_db_;
  // Terms that do not depend on the link.
  const double base_margin_db =
      p.eirp_dbm + p.tag_gain_dbi - p.polarization_loss_db - p.tag_sensitivity_dbm;
  // Beyond this angle off boresight the patch gain is at its floor.
  const double floor_angle_rad =
      p.reader_beamwidth_rad * std::sqrt(p.reader_front_to_back_db / 12.0);
  const double cos_gain_floor = floor_angle_rad >= M_PI ? -2.0 : std::cos(floor_angle_rad);
  const double max_range2 = p.max_read_range_m * p.max_read_range_m;
  for (size_t j = 0; j < p.antennas.size() && j < pose_per_antenna.size(); ++j) {
    const AntennaMount& mount = p.antennas[j];
    const AntennaPose antenna = AntennaInMap(pose_per_antenna[j], mount);
    grid_.Query(antenna.position_m.head<2>(), p.max_read_range_m, &candidates);
    slam::SparseCounts& counts = fp.antennas[static_cast<size_t>(mount.pair)];
    for (const uint32_t i : candidates) {
      // A version not valid now is no link: it draws nothing, so a static inventory's stream is
      // what it was before tags could change.
      if (!versions_[i].ValidAt(stamp_s)) continue;
      const SimTag& tag = versions_[i].tag;
      const Eigen::Vector3d d = tag.position_m - antenna.position_m;
      const double range2 = d.squaredNorm();
      if (range2 > max_range2) continue;
      const double range = std::sqrt(range2);
      const Eigen::Vector3d u = range > 1e-9 ? Eigen::Vector3d(d / range) : antenna.boresight;
      // LinkMarginDb term by term, cheapest first, so that hopeless links stop early. Behind
      // the patch the gain sits on its floor and needs no acos.
      const double c_boresight = u.dot(antenna.boresight);
      double margin = base_margin_db - FreeSpacePathLossDb(range, p.frequency_hz) -
                      tag.mounting_loss_db - BackSideLossDb(-u.dot(tag.facing), p);
      margin += c_boresight < cos_gain_floor
                    ? -p.reader_front_to_back_db
                    : ReaderAntennaGainDb(std::acos(std::min(c_boresight, 1.0)), p);
      double p_direct = 0.0;
      if (margin > skip_margin_db) {
        margin += DipolePatternDbFromCos(std::min(std::abs(u.dot(tag.dipole_axis)), 1.0));
        if (margin > skip_margin_db) margin += tag.multipath.GainDb(antenna.position_m);
        if (margin > hopeless_margin_db) {
          margin -=
              layout_.PenetrationLossDb(antenna.position_m.head<2>(), tag.position_m.head<2>());
          p_direct = NormalCdf(margin / p.round_fading_stddev_db);
        }
      }
      const double p_reflected = ReflectionProbability(range, p);
      const double p_any = 1.0 - (1.0 - p_direct) * (1.0 - p_reflected);
      const double p_round = (1.0 - p.miss_probability) * p_any;
      // One uniform per link and inquiry, whatever the probability: the stream stays aligned.
      const uint32_t count = SampleBinomial(p.rounds_per_antenna, p_round, Uniform01(rng));
      if (count == 0) continue;
      counts.push_back({versions_[i].index, count});
      if (stats != nullptr) {
        stats->reads += count;
        stats->reflection_only_reads += count * (1.0 - p_direct) * p_reflected / p_any;
        const int bin = std::min(ReadStats::kRangeBins - 1, static_cast<int>(range));
        stats->reads_by_range[static_cast<size_t>(bin)] += count;
        stats->max_range_m = std::max(stats->max_range_m, range);
      }
    }
  }
  for (auto& c : fp.antennas) slam::Canonicalize(c);
  return fp;
}

}  // namespace tagfleet::sim
