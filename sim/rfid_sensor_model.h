#ifndef TAGFLEET_SIM_RFID_SENSOR_MODEL_H_
#define TAGFLEET_SIM_RFID_SENSOR_MODEL_H_

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "sim/inventory_timeline.h"
#include "sim/layout.h"
#include "sim/random_streams.h"
#include "sim/tag_grid.h"
#include "sim/tag_placement.h"
#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"

namespace tagfleet::sim {

// One reader antenna on the robot. Robot frame: x forward, y left, z up from the floor.
struct AntennaMount {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double yaw_rad = 0.0;    // boresight azimuth relative to the robot heading
  double pitch_rad = 0.0;  // boresight elevation
  int pair = 0;            // the antenna pair (fingerprint antenna) it belongs to
};

// Passive UHF RFID link model; docs/simulator.md gives the source of every value.
struct RfidSensorParams {
  double eirp_dbm = 33.0;                             // 2 W EIRP (the paper's ALR-8780 setting)
  double frequency_hz = 866.5e6;                      // ETSI 865-868 MHz band
  double reader_beamwidth_rad = 70.0 * M_PI / 180.0;  // half-power beamwidth of the patch
  double reader_front_to_back_db = 20.0;       // the pattern floor behind and beside the patch
  double polarization_loss_db = 3.0;           // circular reader antenna, linear tag dipole
  double tag_gain_dbi = 2.0;                   // dipole-like inlay at broadside
  double tag_sensitivity_dbm = -14.0;          // tag IC power-up threshold
  double back_side_loss_db = 10.0;             // wave must cross the product the tag is stuck on
  double round_fading_stddev_db = 2.0;         // per inventory round: hop channel, tag jitter
  double miss_probability = 0.1;               // energised but not singulated in a round
  double reflection_probability_at_1m = 0.01;  // per round; falls as 1/range^2
  double max_read_range_m = 10.0;              // no read, direct or reflected, beyond this
  int rounds_per_antenna = 4;                  // inventory rounds of each antenna per inquiry
  int num_pairs = 2;
  // Antennas in the order the reader cycles through them during one inquiry.
  std::vector<AntennaMount> antennas;

  // Two pairs of antennas looking about 45 degrees to either side (paper Fig. 1), each pair two
  // patches stacked vertically at the front corners of a B21-sized body. Pair 0 is left.
  static RfidSensorParams TwoPairsAt45Degrees();
};

// Geometry of one antenna-tag link.
struct LinkGeometry {
  double range_m = 1.0;
  double off_boresight_rad = 0.0;  // angle between boresight and the direction to the tag
  double dipole_angle_rad =
      M_PI / 2;             // angle between tag dipole axis and the direction to the antenna
  double facing_cos = 1.0;  // cosine between tag facing and the direction to the antenna
  double penetration_loss_db = 0.0;  // obstacles on the straight path
  double mounting_loss_db = 0.0;
  double multipath_db = 0.0;
};

// Friis free-space loss 20 log10(4 pi d / lambda), with d clamped to 0.1 m (near field).
double FreeSpacePathLossDb(double range_m, double frequency_hz);
// Reader patch gain relative to boresight: -12 (psi / HPBW)^2 dB, floored at -front_to_back.
double ReaderAntennaGainDb(double off_boresight_rad, const RfidSensorParams& p);
// Half-wave dipole power pattern relative to broadside, floored at -30 dB.
double DipolePatternDb(double angle_to_axis_rad);
// Loss of a wave that reaches the tag through the product: 0 in front, back_side_loss_db behind,
// linear across +-0.2 in cosine so that grazing incidence is not a step.
double BackSideLossDb(double facing_cos, const RfidSensorParams& p);
// Power at the tag minus its sensitivity, in dB: positive means the tag powers up on average.
double LinkMarginDb(const LinkGeometry& g, const RfidSensorParams& p);
// Probability that one inventory round detects the tag through the direct path, reflections and
// the miss probability together.
double RoundDetectionProbability(const LinkGeometry& g, const RfidSensorParams& p);
// Probability of a read over a reflected path in one round (before misses).
double ReflectionProbability(double range_m, const RfidSensorParams& p);

struct AntennaPose {
  Eigen::Vector3d position_m;
  Eigen::Vector3d boresight;  // unit
};
AntennaPose AntennaInMap(const slam::Pose2& robot, const AntennaMount& mount);

// Counters of what the reader saw, for the summary and docs.
struct ReadStats {
  static constexpr int kRangeBins = 11;  // 1 m bins, the last is [10, inf)
  uint64_t reads = 0;                    // detections (one tag, one antenna, one round)
  // Expected number of the detections that only a reflected path made (the direct path would
  // have missed them).
  double reflection_only_reads = 0.0;
  std::array<uint64_t, kRangeBins> reads_by_range{};
  double max_range_m = 0.0;
  void Add(const ReadStats& other);
};

class RfidSensorModel {
 public:
  // A static inventory: tag i (index i) everywhere in time. Keeps a reference to layout, which
  // must outlive the model.
  RfidSensorModel(RfidSensorParams params, const Layout& layout, const std::vector<SimTag>& tags);
  // An inventory that changes: each version is read only at stamps where it is valid.
  RfidSensorModel(RfidSensorParams params, const Layout& layout, std::vector<TagVersion> versions);

  const RfidSensorParams& params() const { return params_; }

  // Link geometry from a placed antenna to a tag, including obstacles and multipath.
  LinkGeometry Geometry(const AntennaPose& antenna, const SimTag& tag) const;

  // One inquiry stamped stamp_s: antenna j runs its rounds while the robot is at
  // pose_per_antenna[j], and reads the tag versions valid at stamp_s. Returns one count list per
  // antenna pair: how often the pair's antennas detected each tag (TagVersion::index). Rounds
  // are independent given the link, so the count of one antenna is
  // binomial(rounds_per_antenna, RoundDetectionProbability).
  slam::Fingerprint InquireAt(double stamp_s, const std::vector<slam::Pose2>& pose_per_antenna,
                              Rng& rng, ReadStats* stats) const;
  // The same for a static inventory (every version valid at every time).
  slam::Fingerprint Inquire(const std::vector<slam::Pose2>& pose_per_antenna, Rng& rng,
                            ReadStats* stats) const {
    return InquireAt(0.0, pose_per_antenna, rng, stats);
  }

 private:
  RfidSensorParams params_;
  const Layout& layout_;
  std::vector<TagVersion> versions_;
  TagGrid grid_;
  double multipath_stddev_db_ = 0.0;  // largest over the tags
};

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_RFID_SENSOR_MODEL_H_
