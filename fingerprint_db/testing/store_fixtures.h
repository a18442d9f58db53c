#ifndef TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_
#define TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_

// Small deterministic inputs for the store tests.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <random>
#include <span>
#include <string>
#include <vector>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/testing/deterministic_records.h"
#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::db::testing {

// Interns tags 0..num_tags-1 with distinct EPCs.
inline void InternTags(FingerprintStore& store, uint32_t num_tags) {
  for (uint32_t t = 0; t < num_tags; ++t) {
    StatusOr<slam::TagIndex> index = store.InternTag(EpcFor(t));
    ASSERT_TRUE(index.ok()) << index.status().ToString();
    ASSERT_EQ(*index, t);
  }
}

// Robot `robot` sends odometry on odd and inquiries on even seqs 1..n; every inquiry from the
// second on closes a two-inquiry window.
inline void WriteRobot(FingerprintStore& store, const std::string& robot, uint64_t n,
                       uint32_t num_tags) {
  for (uint64_t seq = 1; seq <= n; ++seq) {
    StatusOr<PutOutcome> put = seq % 2 == 1
                                   ? store.PutOdometry(seq, OdometryFor(robot, seq))
                                   : store.PutInquiry(seq, InquiryFor(robot, seq, num_tags));
    ASSERT_TRUE(put.ok()) << put.status().ToString();
    ASSERT_EQ(*put, PutOutcome::kInserted);
    if (seq % 2 == 0 && seq >= 4) {
      const slam::CombinedFingerprint c = CombinedOf(
          {FingerprintFor(robot, seq - 2, num_tags), FingerprintFor(robot, seq, num_tags)}, seq - 2,
          seq);
      StatusOr<PutOutcome> pc = store.PutCombined(robot, c);
      ASSERT_TRUE(pc.ok()) << pc.status().ToString();
      ASSERT_EQ(*pc, PutOutcome::kInserted);
    }
  }
}

// Everything WriteRobot stored, checked through the read API.
inline void ExpectRobot(const FingerprintStore& store, const std::string& robot, uint64_t n,
                        uint32_t num_tags) {
  std::vector<uint64_t> inquiry_seqs;
  store.VisitInquiries(robot, [&](uint64_t seq, const slam::Inquiry& q) {
    inquiry_seqs.push_back(seq);
    EXPECT_EQ(q, InquiryFor(robot, seq, num_tags));
  });
  std::vector<uint64_t> odometry_seqs;
  store.VisitOdometry(robot, [&](uint64_t seq, const slam::OdometrySample& o) {
    odometry_seqs.push_back(seq);
    const slam::OdometrySample want = OdometryFor(robot, seq);
    EXPECT_EQ(o.stamp_s, want.stamp_s);
    EXPECT_EQ(o.pose.x_m, want.pose.x_m);
    EXPECT_EQ(o.pose.y_m, want.pose.y_m);
    EXPECT_EQ(o.pose.theta_rad, want.pose.theta_rad);
  });
  size_t combined = 0;
  store.VisitCombined(robot,
                      [&](const slam::CombinedFingerprint& c, std::span<const uint64_t> window) {
                        ++combined;
                        const uint64_t seq = c.newest_seq;
                        EXPECT_EQ(c, CombinedOf({FingerprintFor(robot, seq - 2, num_tags),
                                                 FingerprintFor(robot, seq, num_tags)},
                                                seq - 2, seq));
                        EXPECT_EQ(std::vector<uint64_t>(window.begin(), window.end()),
                                  (std::vector<uint64_t>{seq - 2, seq}));
                      });
  std::vector<uint64_t> want_inquiries, want_odometry;
  for (uint64_t s = 1; s <= n; ++s) (s % 2 ? want_odometry : want_inquiries).push_back(s);
  EXPECT_EQ(inquiry_seqs, want_inquiries);
  EXPECT_EQ(odometry_seqs, want_odometry);
  EXPECT_EQ(combined, n >= 4 ? n / 2 - 1 : 0);
}

// Options for tests that sync and snapshot only when they say so.
inline StoreOptions ManualSyncOptions() {
  StoreOptions o;
  o.sync_interval_s = 0.0;
  o.auto_snapshot_wal_bytes = 0;
  return o;
}

// The numbers of the files of `type` in `dir`, ascending.
inline std::vector<uint64_t> FileNumbers(const std::string& dir, DbFileType type) {
  std::vector<uint64_t> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    const DbFileName f = ParseDbFileName(e.path().filename().string());
    if (f.type == type) out.push_back(f.number);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// XORs the byte at `fraction` of the file's length with `mask`.
inline void FlipByte(const std::string& path, double fraction, char mask = 0x10) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(0, std::ios::end);
  const auto at = static_cast<std::streamoff>(static_cast<double>(f.tellg()) * fraction);
  f.seekg(at);
  char c = 0;
  f.get(c);
  f.seekp(at);
  f.put(static_cast<char>(c ^ mask));
}

}  // namespace tagfleet::db::testing

#endif  // TAGFLEET_FINGERPRINT_DB_TESTING_STORE_FIXTURES_H_
