#ifndef TAGFLEET_FINGERPRINT_DB_RECORD_APPLY_H_
#define TAGFLEET_FINGERPRINT_DB_RECORD_APPLY_H_

#include <cstdint>
#include <span>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/fingerprint_tables.h"
#include "proto/fingerprint_db.pb.h"
#include "slam/core/fingerprint.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::db {

// Ids of the stored inquiries with the given seqs (strictly increasing) of one robot.
// InvalidArgument if a seq is not a stored inquiry or the seqs do not increase.
[[nodiscard]] Status ResolveWindow(const FingerprintTables& tables, uint32_t robot,
                                   std::span<const uint64_t> seqs, std::vector<uint32_t>& ids);

// Checks that every tag a window inquiry saw on antenna a is in the combined sums of antenna a.
// The index relies on it: a candidate whose sums miss the query's tags cannot score above 0 under
// S_term only if its window's inquiries miss them too. Keeps per-antenna tag marks between calls,
// so a check costs O(sums + window detections).
class WindowTagChecker {
 public:
  [[nodiscard]] Status Check(const FingerprintTables& tables, std::span<const uint32_t> window,
                             const slam::CombinedFingerprint& c);

 private:
  std::vector<std::vector<uint32_t>> marks_;  // [antenna][tag] = stamp of the last check using it
  uint32_t stamp_ = 0;
};

// Applies decoded records to tables: WAL records during replay and snapshot chunks while loading.
// Every structural check failure is InvalidArgument; the caller reports it as DataLoss with the
// file and offset.
class RecordApplier {
 public:
  explicit RecordApplier(FingerprintTables& tables) : tables_(tables) {}

  [[nodiscard]] Status ApplyWalRecord(const Record& record);
  [[nodiscard]] Status ApplySnapshotRecord(const Record& record);
  // After the last snapshot record: InvalidArgument unless SnapshotEnd was seen.
  [[nodiscard]] Status FinishSnapshot() const;

  uint64_t records() const { return records_; }
  // Robot messages or combined fingerprints already present when their record came again. The
  // store never logs a duplicate, so after a clean history this is 0.
  uint64_t duplicates() const { return duplicates_; }
  uint64_t snapshot_number() const { return snapshot_number_; }

 private:
  Status ApplyRobot(const RobotRegistered& r);
  Status ApplyTag(uint32_t index, std::string_view epc_bytes);
  Status ApplyInquiry(uint32_t robot, uint64_t seq, double stamp_s);  // from fingerprint_
  Status ApplyOdometry(const OdometryRecord& r);
  Status ApplyCombined(uint32_t robot);  // from combined_ and window_seqs_
  Status CheckRobot(uint32_t robot) const;
  Status ApplyInquiryChunk(const InquiryChunk& chunk);
  Status ApplyOdometryChunk(const OdometryChunk& chunk);
  Status ApplyCombinedChunk(const CombinedChunk& chunk);
  Status ApplyPostingChunk(const PostingChunk& chunk);

  FingerprintTables& tables_;
  uint64_t records_ = 0;
  uint64_t duplicates_ = 0;
  // Snapshot state.
  bool snapshot_begun_ = false;
  bool snapshot_ended_ = false;
  uint64_t snapshot_number_ = 0;
  uint32_t snapshot_antennas_ = 0;
  bool snapshot_postings_ = false;
  // Reused between records.
  slam::Fingerprint fingerprint_;
  slam::CombinedFingerprint combined_;
  std::vector<uint64_t> window_seqs_;
  std::vector<uint32_t> window_ids_;
  slam::Fingerprint member_;
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_RECORD_APPLY_H_
