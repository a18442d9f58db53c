#ifndef TAGFLEET_FINGERPRINT_DB_SNAPSHOT_H_
#define TAGFLEET_FINGERPRINT_DB_SNAPSHOT_H_

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/fingerprint_tables.h"
#include "proto/fingerprint_db.pb.h"

// A snapshot file holds a prefix of each append-only table: SnapshotBegin, one RobotRegistered per
// robot, TagChunks, InquiryChunks, OdometryChunks, CombinedChunks, SnapshotEnd (all framed like WAL
// records, in a file of kind kSnapshot). Because every table only grows, the prefixes captured at
// one instant are exactly the state after the segments the snapshot covers, so the encoder may
// run chunk by chunk while writers append behind it.
namespace tagfleet::db {

// Table sizes at the instant the snapshot was cut.
struct SnapshotExtent {
  uint64_t robots = 0;
  uint64_t tags = 0;
  uint64_t inquiries = 0;
  uint64_t odometry = 0;
  uint64_t combined = 0;
};

inline constexpr uint32_t kSnapshotChunkEntries = 4096;
inline constexpr uint32_t kSnapshotChunkLists = 256;

// The posting lists' lengths at the cut, per index (0: raw inquiries, 1: combined fingerprints),
// antenna and tag.
struct PostingCut {
  std::vector<std::vector<InvertedIndex::ListCut>> lists[2];
};
PostingCut PostingCutOf(const FingerprintTables& tables);

SnapshotExtent ExtentOf(const FingerprintTables& tables);

// Each writes one serialized Record into *payload.
void EncodeSnapshotBegin(uint64_t snapshot_number, uint32_t num_antennas, bool postings_included,
                         std::string* payload);
void EncodeRobot(const FingerprintTables& tables, uint32_t robot, std::string* payload);
void EncodeTagChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                    std::string* payload);
void EncodeInquiryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                        std::string* payload);
void EncodeOdometryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                         std::string* payload);
void EncodeCombinedChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                         std::string* payload);
// The lists of tags [begin, end) of one index and antenna, each cut at its length in `cut`.
void EncodePostingChunk(const FingerprintTables& tables, uint32_t index, size_t antenna,
                        slam::TagIndex begin, slam::TagIndex end,
                        const std::vector<InvertedIndex::ListCut>& cut, std::string* payload);
void EncodeSnapshotEnd(const SnapshotExtent& extent, std::string* payload);

struct SnapshotLoad {
  uint64_t snapshot_number = 0;
  uint64_t entries = 0;
  uint64_t file_bytes = 0;
};

// Loads the snapshot at `path` into empty `tables`. Any damage, including a missing end record, is
// DataLoss naming the file and offset: a snapshot is renamed into place only once complete and
// synced, so it can never legitimately be torn.
[[nodiscard]] StatusOr<SnapshotLoad> LoadSnapshot(const std::string& path,
                                                  FingerprintTables& tables);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_SNAPSHOT_H_
