#ifndef TAGFLEET_FINGERPRINT_DB_TESTING_SYNTHETIC_WAREHOUSE_H_
#define TAGFLEET_FINGERPRINT_DB_TESTING_SYNTHETIC_WAREHOUSE_H_

// Realistic fingerprints without the simulator, for the fingerprint database's tests and
// benchmarks: parallel aisles lined with tagged shelves, robots driving aisle after aisle (so every
// place is revisited many times), two antennas looking 45 degrees left and right, detection
// counts from a few read attempts whose success falls off with range and off-axis angle.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "slam/core/epc.h"
#include "slam/core/fingerprint.h"
#include "slam/core/pose2.h"
#include "slam/similarity/combined_fingerprint.h"
#include "slam/similarity/combined_fingerprint_builder.h"

namespace tagfleet::db::testing {

struct WarehouseOptions {
  int aisles = 10;
  double aisle_length_m = 40.0;
  double aisle_spacing_m = 3.0;  // Between aisle centre lines; shelves at ±1 m.
  double tag_spacing_m = 0.4;    // Along each shelf face, two tag heights.
  double step_m = 0.1;           // Distance between inquiries.
  double read_range_m = 2.0;     // Detection probability 1/e at this range on the axis.
  int read_attempts = 4;         // Count = successes out of this many per inquiry.
  // With these values an antenna sees about 23 tags per inquiry, with a mean count of 1.7.
  double odometry_noise = 0.01;  // Relative noise on each step (odometry drifts).
};

struct WarehouseStep {
  uint64_t odometry_seq = 0;
  uint64_t inquiry_seq = 0;
  double stamp_s = 0.0;
  slam::Pose2 odom_pose;
  slam::Fingerprint fingerprint;
};

class SyntheticWarehouse {
 public:
  SyntheticWarehouse(const WarehouseOptions& options, uint32_t seed)
      : options_(options), rng_(seed) {
    for (int a = 0; a < options_.aisles; ++a) {
      const double centre = a * options_.aisle_spacing_m;
      for (double side : {-1.0, 1.0}) {
        for (double x = 0.0; x <= options_.aisle_length_m; x += options_.tag_spacing_m) {
          for (int h = 0; h < 2; ++h) tags_.push_back({x, centre + side * 1.0});
        }
      }
    }
    cell_m_ = options_.read_range_m * 1.5;
    cols_ = static_cast<int>(options_.aisle_length_m / cell_m_) + 3;
    rows_ = static_cast<int>(options_.aisles * options_.aisle_spacing_m / cell_m_) + 3;
    grid_.resize(static_cast<size_t>(cols_ * rows_));
    for (uint32_t t = 0; t < tags_.size(); ++t) grid_[Cell(tags_[t].x, tags_[t].y)].push_back(t);
  }

  size_t num_tags() const { return tags_.size(); }

  // A deterministic EPC per tag index.
  static slam::Epc EpcOf(uint32_t tag) {
    char hex[25];
    std::snprintf(hex, sizeof(hex), "E2801160%016X", tag);
    return *slam::Epc::Parse(hex);
  }

  // One robot driving aisle after aisle: each Next() moves step_m and takes one odometry sample
  // and one inquiry. Drivers share the warehouse's random stream.
  class Driver {
   public:
    explicit Driver(SyntheticWarehouse& w) : w_(w) {
      aisle_ = PickAisle();
      forward_ = (w_.rng_() & 1) != 0;
      x_ = forward_ ? 0.0 : w_.options_.aisle_length_m;
    }

    WarehouseStep Next() {
      if (x_ < 0.0 || x_ > w_.options_.aisle_length_m) {
        aisle_ = PickAisle();
        forward_ = !forward_;
        x_ = forward_ ? 0.0 : w_.options_.aisle_length_m;
        odom_ = odom_ * slam::Pose2(0.0, 0.0, std::numbers::pi);  // The turn into the next aisle.
      }
      const double y = aisle_ * w_.options_.aisle_spacing_m;
      const double heading = forward_ ? 0.0 : std::numbers::pi;
      WarehouseStep s;
      s.odometry_seq = seq_++;
      s.inquiry_seq = seq_++;
      stamp_s_ += w_.options_.step_m;  // 1 m/s.
      s.stamp_s = stamp_s_;
      const double noise = w_.options_.odometry_noise;
      const double d = w_.options_.step_m * (1.0 + noise * w_.normal_(w_.rng_));
      odom_ = odom_ * slam::Pose2(d, 0.0, noise * 0.1 * w_.normal_(w_.rng_));
      s.odom_pose = odom_;
      s.fingerprint = w_.Read(x_, y, heading);
      x_ += forward_ ? w_.options_.step_m : -w_.options_.step_m;
      return s;
    }

   private:
    int PickAisle() {
      return std::uniform_int_distribution<int>(0, w_.options_.aisles - 1)(w_.rng_);
    }

    SyntheticWarehouse& w_;
    int aisle_ = 0;
    bool forward_ = true;
    double x_ = 0.0;
    slam::Pose2 odom_;
    double stamp_s_ = 0.0;
    uint64_t seq_ = 1;
  };

  // One robot's drive: `steps` inquiries, with one odometry sample before each.
  std::vector<WarehouseStep> Drive(int steps) {
    Driver driver(*this);
    std::vector<WarehouseStep> out;
    out.reserve(static_cast<size_t>(steps));
    for (int i = 0; i < steps; ++i) out.push_back(driver.Next());
    return out;
  }

  // Detection counts of both antennas at (x, y) with `heading_rad`.
  slam::Fingerprint Read(double x, double y, double heading_rad) {
    slam::Fingerprint f;
    f.antennas.resize(2);
    const int cx = static_cast<int>(x / cell_m_) + 1;
    const int cy = static_cast<int>((y + options_.aisle_spacing_m) / cell_m_);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int gy = cy - 1; gy <= cy + 1; ++gy) {
      for (int gx = cx - 1; gx <= cx + 1; ++gx) {
        if (gx < 0 || gy < 0 || gx >= cols_ || gy >= rows_) continue;
        for (uint32_t t : grid_[static_cast<size_t>(gy * cols_ + gx)]) {
          const double dx = tags_[t].x - x;
          const double dy = tags_[t].y - y;
          const double d2 = dx * dx + dy * dy;
          if (d2 > 4.0 * options_.read_range_m * options_.read_range_m) continue;
          const double bearing = std::atan2(dy, dx) - heading_rad;
          for (int a = 0; a < 2; ++a) {
            // Antenna axes at +45 (left) and -45 (right) degrees.
            const double axis = a == 0 ? std::numbers::pi / 4 : -std::numbers::pi / 4;
            const double off = std::cos(slam::WrapAngle(bearing - axis));
            if (off <= 0.0) continue;
            const double p =
                off * off * std::exp(-d2 / (options_.read_range_m * options_.read_range_m));
            if (p < 0.01) continue;  // Rarely read; skipping it saves most random draws.
            uint32_t count = 0;
            for (int k = 0; k < options_.read_attempts; ++k) count += u(rng_) < p ? 1 : 0;
            if (count > 0) f.antennas[a].push_back({t, count});
          }
        }
      }
    }
    for (slam::SparseCounts& c : f.antennas) slam::Canonicalize(c);
    return f;
  }

 private:
  struct Point {
    double x, y;
  };
  size_t Cell(double x, double y) const {
    const int gx = static_cast<int>(x / cell_m_) + 1;
    const int gy = static_cast<int>((y + options_.aisle_spacing_m) / cell_m_);
    return static_cast<size_t>(std::clamp(gy, 0, rows_ - 1) * cols_ + std::clamp(gx, 0, cols_ - 1));
  }

  WarehouseOptions options_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::vector<Point> tags_;
  double cell_m_ = 1.0;
  int cols_ = 0;
  int rows_ = 0;
  std::vector<std::vector<uint32_t>> grid_;
};

}  // namespace tagfleet::db::testing

#endif  // TAGFLEET_FINGERPRINT_DB_TESTING_SYNTHETIC_WAREHOUSE_H_
