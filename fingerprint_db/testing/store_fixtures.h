#ifndef TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_
#define TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_

// Small deterministic inputs for the store tests.

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "fingerprint_db/fingerprint_store.h"
#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::db::testing {

// A canonical two-antenna fingerprint over tags [0, num_tags), determined by (robot, seq).
inline slam::Fingerprint FingerprintFor(const std::string& robot, uint64_t seq, uint32_t num_tags) {
  std::seed_seq seed{static_cast<uint32_t>(std::hash<std::string>()(robot)),
                     static_cast<uint32_t>(seq), static_cast<uint32_t>(seq >> 32)};
  std::mt19937 rng(seed);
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

// Interns tags 0..num_tags-1 with distinct EPCs.
inline void InternTags(FingerprintStore& store, uint32_t num_tags) {
  for (uint32_t t = 0; t < num_tags; ++t) {
    char hex[25];
    std::snprintf(hex, sizeof(hex), "300833B2DDD9%012X", t);
    StatusOr<slam::TagIndex> index = store.InternTag(*slam::Epc::Parse(hex));
    ASSERT_TRUE(index.ok()) << index.status().ToString();
    ASSERT_EQ(*index, t);
  }
}

// The combined fingerprint of the given inquiries (oldest first).
inline slam::CombinedFingerprint CombinedOf(const std::vector<slam::Fingerprint>& window,
                                            uint64_t oldest_seq, uint64_t newest_seq) {
  return slam::CombineWindow(slam::WindowOf(window), oldest_seq, newest_seq);
}

}  // namespace tagfleet::db::testing

#endif  // TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_
