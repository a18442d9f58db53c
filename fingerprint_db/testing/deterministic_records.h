#ifndef TAGFLEET_FINGERPRINT_DB_TESTING_DETERMINISTIC_RECORDS_H_
#define TAGFLEET_FINGERPRINT_DB_TESTING_DETERMINISTIC_RECORDS_H_

// Record contents that are a pure function of (robot, seq), so that a test can check what a
// killed process stored without having seen it written.

#include <cstdint>
#include <cstdio>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "slam/core/epc.h"
#include "slam/core/fingerprint.h"
#include "slam/core/odometry.h"
#include "slam/core/pose2.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::db::testing {

// A distinct EPC per tag index.
inline slam::Epc EpcFor(uint32_t tag) {
  char hex[25];
  std::snprintf(hex, sizeof(hex), "300833B2DDD9%012X", tag);
  return *slam::Epc::Parse(hex);
}

// SplitMix64: a tiny, fast generator, so regenerating expected contents costs little.
class SplitMix64 {
 public:
  explicit SplitMix64(uint64_t seed) : state_(seed) {}
  uint64_t operator()() {
    uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }

 private:
  uint64_t state_;
};

// A canonical two-antenna fingerprint over tags [0, num_tags), determined by (robot, seq).
inline slam::Fingerprint FingerprintFor(const std::string& robot, uint64_t seq, uint32_t num_tags) {
  SplitMix64 rng(std::hash<std::string>()(robot) * 0x100000001B3ull ^ seq);
  slam::Fingerprint f;
  f.antennas.resize(2);
  for (slam::SparseCounts& counts : f.antennas) {
    const auto k = static_cast<uint32_t>(1 + rng() % 8);
    for (uint32_t i = 0; i < k; ++i) {
      counts.push_back(
          {static_cast<slam::TagIndex>(rng() % num_tags), static_cast<uint32_t>(1 + rng() % 5)});
    }
    slam::Canonicalize(counts);
  }
  return f;
}

inline slam::Inquiry InquiryFor(const std::string& robot, uint64_t seq, uint32_t num_tags) {
  return slam::Inquiry{robot, 0.25 * static_cast<double>(seq),
                       FingerprintFor(robot, seq, num_tags)};
}

inline slam::OdometrySample OdometryFor(const std::string& robot, uint64_t seq) {
  const double s = static_cast<double>(seq);
  return slam::OdometrySample{robot, 0.25 * s, slam::Pose2(0.1 * s, -0.05 * s, 0.01 * s)};
}

// The combined fingerprint of the given inquiries (oldest first).
inline slam::CombinedFingerprint CombinedOf(const std::vector<slam::Fingerprint>& window,
                                            uint64_t oldest_seq, uint64_t newest_seq) {
  return slam::CombineWindow(slam::WindowOf(window), oldest_seq, newest_seq);
}

// The crash workload's message plan per robot: odometry on odd seqs, inquiries on even ones, and
// from seq 4 on every inquiry closes the two-inquiry window {seq - 2, seq}.
inline bool IsInquirySeq(uint64_t seq) { return seq % 2 == 0; }
inline bool ClosesWindow(uint64_t seq) { return seq % 2 == 0 && seq >= 4; }
inline slam::CombinedFingerprint CombinedFor(const std::string& robot, uint64_t seq,
                                             uint32_t num_tags) {
  return CombinedOf(
      {FingerprintFor(robot, seq - 2, num_tags), FingerprintFor(robot, seq, num_tags)}, seq - 2,
      seq);
}

}  // namespace tagfleet::db::testing

#endif  // TAGFLEET_FINGERPRINT_DB_TESTING_DETERMINISTIC_RECORDS_H_
