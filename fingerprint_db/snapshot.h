#ifndef TAGFLEET_FINGERPRINT_DB_SNAPSHOT_H_
#define TAGFLEET_FINGERPRINT_DB_SNAPSHOT_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/fingerprint_tables.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_format.h"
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

// A snapshot record holds at most this many entries, and at most SnapshotChunkLimits::max_bytes
// bytes: posting lists grow for as long as a site's tags are read, so a chunk is closed by its
// size, and a single list longer than a chunk is split over several (format version 2).
inline constexpr uint32_t kSnapshotChunkEntries = 4096;
inline constexpr uint64_t kDefaultSnapshotChunkBytes = uint64_t{4} << 20;
// Below this a chunk would carry more framing than content; above the record limit it could not
// be framed at all (the encoders' size bounds leave room for the field overhead).
inline constexpr uint64_t kMinSnapshotChunkBytes = 256;
inline constexpr uint64_t kMaxSnapshotChunkBytes = kMaxPayloadBytes / 2;

// The posting lists' lengths at the cut, per index (0: raw inquiries, 1: combined fingerprints),
// antenna and tag.
struct PostingCut {
  std::vector<std::vector<InvertedIndex::ListCut>> lists[2];
};
PostingCut PostingCutOf(const FingerprintTables& tables);

SnapshotExtent ExtentOf(const FingerprintTables& tables);

// Each Encode*Chunk writes one serialized Record into *payload holding the entries from `begin`
// on, up to `end`, kSnapshotChunkEntries and (by an upper bound on each entry's encoding)
// `max_bytes`; at least one entry, so a chunk always makes progress. Returns the end actually
// encoded.
void EncodeSnapshotBegin(uint64_t snapshot_number, uint32_t num_antennas, bool postings_included,
                         std::string* payload);
void EncodeRobot(const FingerprintTables& tables, uint32_t robot, std::string* payload);
uint64_t EncodeTagChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                        uint64_t max_bytes, std::string* payload);
uint64_t EncodeInquiryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                            uint64_t max_bytes, std::string* payload);
uint64_t EncodeOdometryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                             uint64_t max_bytes, std::string* payload);
uint64_t EncodeCombinedChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                             uint64_t max_bytes, std::string* payload);

// Where the next PostingChunk of one index and antenna starts: a tag, and a posting boundary
// inside that tag's list (byte 0 unless the list was split).
struct PostingCursor {
  slam::TagIndex tag = 0;
  uint32_t byte = 0;
  uint32_t postings = 0;  // Postings of the list before `byte`.
  uint32_t doc = 0;       // Document of the posting just before `byte`.
};
// Encodes the lists of one index and antenna from `*cursor` on, each cut at its length in `cut`,
// up to tag `end` and about `max_bytes`; a list that does not fit is split at a posting boundary
// and continued by the next chunk. Advances `*cursor`; the lists are done when cursor->tag == end.
void EncodePostingChunk(const FingerprintTables& tables, uint32_t index, size_t antenna,
                        slam::TagIndex end, const std::vector<InvertedIndex::ListCut>& cut,
                        uint64_t max_bytes, PostingCursor* cursor, std::string* payload);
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
                                                  FingerprintTables& tables,
                                                  FileSystem* fs = FileSystem::Posix());

// Reads the snapshot file at `path` back and checks it without loading it: header, every frame's
// checksums, that every record parses and belongs where it stands, and that the entries it holds
// add up to what its end record says and, if given, to `extent`. The writer runs it before the
// snapshot may replace anything. DataLoss naming the file and offset otherwise.
// `records`, if given, receives the number of records read.
[[nodiscard]] Status VerifySnapshot(const std::string& path, uint64_t snapshot_number,
                                    const std::optional<SnapshotExtent>& extent,
                                    FileSystem* fs = FileSystem::Posix(),
                                    uint64_t* records = nullptr);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_SNAPSHOT_H_
