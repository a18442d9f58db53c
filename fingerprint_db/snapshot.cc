#include "fingerprint_db/snapshot.h"

#include "fingerprint_db/record_apply.h"
#include "fingerprint_db/record_file_reader.h"
#include "fingerprint_db/varint.h"

namespace tagfleet::db {
namespace {

void Serialize(const Record& record, std::string* payload) {
  payload->clear();
  record.SerializeToString(payload);
}

}  // namespace

SnapshotExtent ExtentOf(const FingerprintTables& tables) {
  return SnapshotExtent{tables.num_robots(), tables.tags().size(), tables.num_inquiries(),
                        tables.num_odometry(), tables.num_combined()};
}

PostingCut PostingCutOf(const FingerprintTables& tables) {
  PostingCut cut;
  cut.lists[0] = tables.inquiry_index().Cut();
  cut.lists[1] = tables.combined_index().Cut();
  return cut;
}

void EncodeSnapshotBegin(uint64_t snapshot_number, uint32_t num_antennas, bool postings_included,
                         std::string* payload) {
  Record r;
  r.mutable_snapshot_begin()->set_snapshot_number(snapshot_number);
  r.mutable_snapshot_begin()->set_num_antennas(num_antennas);
  r.mutable_snapshot_begin()->set_postings_included(postings_included);
  Serialize(r, payload);
}

namespace {

// Upper bounds on what one value adds to a packed repeated field: varints take at most 5 (32-bit)
// or 10 (64-bit) bytes, doubles 8. Each field of a chunk adds at most kFieldBytes of key and
// length once.
constexpr uint64_t kVarint32Bytes = 5;
constexpr uint64_t kVarint64Bytes = 10;
constexpr uint64_t kDoubleBytes = 8;
constexpr uint64_t kFieldBytes = 16;
constexpr uint64_t kChunkOverheadBytes = 16 * kFieldBytes;

// True if an entry of `entry_bytes` still fits a chunk that holds `count` entries of `used` bytes.
bool Fits(uint64_t count, uint64_t used, uint64_t entry_bytes, uint64_t max_bytes) {
  return count == 0 || (count < kSnapshotChunkEntries && used + entry_bytes <= max_bytes);
}

}  // namespace

void EncodePostingChunk(const FingerprintTables& tables, uint32_t index, size_t antenna,
                        slam::TagIndex end, const std::vector<InvertedIndex::ListCut>& cut,
                        uint64_t max_bytes, PostingCursor* cursor, std::string* payload) {
  Record r;
  PostingChunk* chunk = r.mutable_posting_chunk();
  chunk->set_index(index);
  chunk->set_antenna(static_cast<uint32_t>(antenna));
  chunk->set_first_tag(cursor->tag);
  chunk->set_first_list_continued(cursor->byte > 0);
  const InvertedIndex& ix = index == 0 ? tables.inquiry_index() : tables.combined_index();
  // Per list piece: its bytes with a length prefix, and a postings count and last doc.
  constexpr uint64_t kPieceBytes = kFieldBytes + 2 * kVarint32Bytes;
  uint64_t used = kChunkOverheadBytes;
  while (cursor->tag < end) {
    const InvertedIndex::ListCut& c = cut[cursor->tag];
    const std::string_view list = ix.ListBytes(antenna, cursor->tag, c.bytes);
    const uint64_t rest = list.size() - cursor->byte;
    if (chunk->lists_size() > 0 && used + kPieceBytes + std::min<uint64_t>(rest, 2) > max_bytes) {
      break;
    }
    uint32_t piece_end = c.bytes;
    uint32_t piece_postings = c.postings - cursor->postings;
    uint32_t piece_last_doc = c.last_doc;
    if (used + kPieceBytes + rest > max_bytes) {
      // Split at the last posting boundary within the budget (at least one posting).
      const uint64_t budget = max_bytes > used + kPieceBytes ? max_bytes - used - kPieceBytes : 0;
      const auto* data = reinterpret_cast<const uint8_t*>(list.data());
      const uint8_t* p = data + cursor->byte;
      uint32_t doc = cursor->doc;
      piece_postings = 0;
      while (p < data + list.size()) {
        const uint8_t* next = p;
        const auto gap = static_cast<uint32_t>(ReadVarint(next));
        ReadVarint(next);
        if (piece_postings > 0 && static_cast<uint64_t>(next - data - cursor->byte) > budget) break;
        doc += gap;  // A list's first gap is its first document itself.
        p = next;
        ++piece_postings;
      }
      piece_end = static_cast<uint32_t>(p - data);
      piece_last_doc = doc;
    }
    chunk->add_lists(std::string(list.substr(cursor->byte, piece_end - cursor->byte)));
    chunk->add_postings(piece_postings);
    chunk->add_last_doc(piece_last_doc);
    used += kPieceBytes + (piece_end - cursor->byte);
    if (piece_end == c.bytes) {
      *cursor = PostingCursor{cursor->tag + 1, 0, 0, 0};
    } else {
      cursor->postings += piece_postings;
      cursor->byte = piece_end;
      cursor->doc = piece_last_doc;
      break;  // The rest of this list starts the next chunk.
    }
  }
  Serialize(r, payload);
}

void EncodeRobot(const FingerprintTables& tables, uint32_t robot, std::string* payload) {
  Record r;
  r.mutable_robot_registered()->set_robot_index(robot);
  r.mutable_robot_registered()->set_robot_id(tables.robot_id(robot));
  Serialize(r, payload);
}

uint64_t EncodeTagChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                        uint64_t max_bytes, std::string* payload) {
  Record r;
  TagChunk* chunk = r.mutable_tag_chunk();
  chunk->set_first_tag_index(static_cast<uint32_t>(begin));
  std::string* epcs = chunk->mutable_epcs();
  uint64_t i = begin;
  for (uint64_t used = kChunkOverheadBytes; i < end; ++i) {
    const auto& bytes = tables.tags().epc(static_cast<slam::TagIndex>(i)).bytes();
    if (!Fits(i - begin, used, bytes.size(), max_bytes)) break;
    epcs->append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
    used += bytes.size();
  }
  Serialize(r, payload);
  return i;
}

uint64_t EncodeInquiryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                            uint64_t max_bytes, std::string* payload) {
  Record r;
  InquiryChunk* chunk = r.mutable_inquiry_chunk();
  slam::Fingerprint fp;
  uint64_t i = begin;
  for (uint64_t used = kChunkOverheadBytes; i < end; ++i) {
    const auto id = static_cast<uint32_t>(i);
    const InquiryEntry& e = tables.inquiry(id);
    tables.DecodeInquiry(id, fp);
    uint64_t bytes = kVarint32Bytes + kVarint64Bytes + kDoubleBytes;
    for (const slam::SparseCounts& counts : fp.antennas) {
      bytes += kVarint32Bytes + counts.size() * 2 * kVarint32Bytes;
    }
    if (!Fits(i - begin, used, bytes, max_bytes)) break;
    used += bytes;
    chunk->add_robot_index(e.robot);
    chunk->add_seq(e.seq);
    chunk->add_stamp_s(e.stamp_s);
    for (const slam::SparseCounts& counts : fp.antennas) {
      chunk->add_antenna_sizes(static_cast<uint32_t>(counts.size()));
      for (const slam::TagCount& c : counts) {
        chunk->add_tags(c.tag);
        chunk->add_counts(c.count);
      }
    }
  }
  Serialize(r, payload);
  return i;
}

uint64_t EncodeOdometryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                             uint64_t max_bytes, std::string* payload) {
  Record r;
  OdometryChunk* chunk = r.mutable_odometry_chunk();
  constexpr uint64_t kEntryBytes = kVarint32Bytes + kVarint64Bytes + 4 * kDoubleBytes;
  uint64_t i = begin;
  for (uint64_t used = kChunkOverheadBytes; i < end; ++i) {
    if (!Fits(i - begin, used, kEntryBytes, max_bytes)) break;
    used += kEntryBytes;
    const OdometryEntry& e = tables.odometry(static_cast<uint32_t>(i));
    chunk->add_robot_index(e.robot);
    chunk->add_seq(e.seq);
    chunk->add_stamp_s(e.stamp_s);
    chunk->add_x_m(e.x_m);
    chunk->add_y_m(e.y_m);
    chunk->add_theta_rad(e.theta_rad);
  }
  Serialize(r, payload);
  return i;
}

uint64_t EncodeCombinedChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                             uint64_t max_bytes, std::string* payload) {
  Record r;
  CombinedChunk* chunk = r.mutable_combined_chunk();
  slam::CombinedFingerprint c;
  std::vector<uint32_t> window;
  uint64_t i = begin;
  for (uint64_t used = kChunkOverheadBytes; i < end; ++i) {
    const auto id = static_cast<uint32_t>(i);
    const CombinedEntry& e = tables.combined(id);
    tables.DecodeCombined(id, c);
    tables.DecodeWindow(id, window);
    uint64_t bytes =
        2 * kVarint32Bytes + 2 * kVarint64Bytes + 2 * kDoubleBytes + window.size() * kVarint64Bytes;
    for (const slam::CombinedAntenna& a : c.antennas) {
      bytes += kVarint32Bytes + a.sums.size() * 2 * kVarint32Bytes;
    }
    if (!Fits(i - begin, used, bytes, max_bytes)) break;
    used += bytes;
    chunk->add_robot_index(e.robot);
    chunk->add_oldest_seq(c.oldest_seq);
    chunk->add_newest_seq(c.newest_seq);
    chunk->add_n(c.n);
    chunk->add_path_length_m(c.path_length_m);
    chunk->add_term_self_score(c.term_self_score);
    for (const slam::CombinedAntenna& a : c.antennas) {
      chunk->add_antenna_sizes(static_cast<uint32_t>(a.sums.size()));
      for (const slam::TagCount& t : a.sums) {
        chunk->add_tags(t.tag);
        chunk->add_counts(t.count);
      }
    }
    uint64_t prev = c.oldest_seq;
    for (uint32_t inquiry : window) {
      const uint64_t seq = tables.inquiry(inquiry).seq;
      chunk->add_window_seq_deltas(seq - prev);
      prev = seq;
    }
  }
  Serialize(r, payload);
  return i;
}

void EncodeSnapshotEnd(const SnapshotExtent& extent, std::string* payload) {
  Record r;
  SnapshotEnd* e = r.mutable_snapshot_end();
  e->set_num_robots(extent.robots);
  e->set_num_tags(extent.tags);
  e->set_num_inquiries(extent.inquiries);
  e->set_num_odometry(extent.odometry);
  e->set_num_combined(extent.combined);
  Serialize(r, payload);
}

StatusOr<SnapshotLoad> LoadSnapshot(const std::string& path, FingerprintTables& tables,
                                    FileSystem* fs) {
  RecordApplier applier(tables);
  Record record;
  auto apply = [&](std::string_view payload, uint64_t) -> Status {
    if (!record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
      return DataLossError("record does not parse as tagfleet.db.Record");
    }
    Status s = applier.ApplySnapshotRecord(record);
    if (!s.ok()) return DataLossError(s.message());
    return Status::Ok();
  };
  TAGFLEET_ASSIGN_OR_RETURN(
      RecordFileScan scan,
      ScanRecordFile(path, FileKind::kSnapshot, /*may_have_torn_tail=*/false, apply, fs));
  Status finished = applier.FinishSnapshot();
  if (!finished.ok()) {
    return DataLossError(path + ": at offset " + std::to_string(scan.valid_end) + ": " +
                         finished.message());
  }
  if (applier.snapshot_number() != scan.header.file_number) {
    return DataLossError(path + ": begin record names snapshot " +
                         std::to_string(applier.snapshot_number()) + ", header " +
                         std::to_string(scan.header.file_number));
  }
  return SnapshotLoad{applier.snapshot_number(), applier.records(), scan.file_bytes};
}

}  // namespace tagfleet::db

namespace tagfleet::db {

Status VerifySnapshot(const std::string& path, uint64_t snapshot_number,
                      const std::optional<SnapshotExtent>& expected, FileSystem* fs,
                      uint64_t* records) {
  Record record;
  SnapshotExtent seen;
  bool begun = false;
  bool ended = false;
  auto check = [&](std::string_view payload, uint64_t) -> Status {
    if (!record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
      return DataLossError("record does not parse as tagfleet.db.Record");
    }
    if (ended) return DataLossError("record after the snapshot's end record");
    if (!begun && record.kind_case() != Record::kSnapshotBegin) {
      return DataLossError("snapshot does not start with its begin record");
    }
    switch (record.kind_case()) {
      case Record::kSnapshotBegin:
        if (begun) return DataLossError("second snapshot begin record");
        if (record.snapshot_begin().snapshot_number() != snapshot_number) {
          return DataLossError("begin record names snapshot " +
                               std::to_string(record.snapshot_begin().snapshot_number()));
        }
        begun = true;
        return Status::Ok();
      case Record::kRobotRegistered:
        ++seen.robots;
        return Status::Ok();
      case Record::kTagChunk:
        seen.tags += record.tag_chunk().epcs().size() / 12;
        return Status::Ok();
      case Record::kInquiryChunk:
        seen.inquiries += static_cast<uint64_t>(record.inquiry_chunk().seq_size());
        return Status::Ok();
      case Record::kOdometryChunk:
        seen.odometry += static_cast<uint64_t>(record.odometry_chunk().seq_size());
        return Status::Ok();
      case Record::kCombinedChunk:
        seen.combined += static_cast<uint64_t>(record.combined_chunk().newest_seq_size());
        return Status::Ok();
      case Record::kPostingChunk:
        return Status::Ok();
      case Record::kSnapshotEnd: {
        const SnapshotEnd& e = record.snapshot_end();
        const SnapshotExtent said{e.num_robots(), e.num_tags(), e.num_inquiries(), e.num_odometry(),
                                  e.num_combined()};
        auto same = [](const SnapshotExtent& a, const SnapshotExtent& b) {
          return a.robots == b.robots && a.tags == b.tags && a.inquiries == b.inquiries &&
                 a.odometry == b.odometry && a.combined == b.combined;
        };
        const SnapshotExtent& extent = expected ? *expected : said;
        if (!same(said, extent) || !same(seen, extent)) {
          return DataLossError("snapshot holds " + std::to_string(seen.inquiries) + " inquiries, " +
                               std::to_string(seen.odometry) + " odometry samples and " +
                               std::to_string(seen.combined) + " combined fingerprints, expected " +
                               std::to_string(extent.inquiries) + ", " +
                               std::to_string(extent.odometry) + " and " +
                               std::to_string(extent.combined));
        }
        ended = true;
        return Status::Ok();
      }
      default:
        return DataLossError("record kind " + std::to_string(record.kind_case()) +
                             " does not belong in a snapshot");
    }
  };
  TAGFLEET_ASSIGN_OR_RETURN(
      RecordFileScan scan,
      ScanRecordFile(path, FileKind::kSnapshot, /*may_have_torn_tail=*/false, check, fs));
  if (records) *records = scan.records;
  if (scan.header.file_number != snapshot_number) {
    return DataLossError(path + ": header names snapshot " +
                         std::to_string(scan.header.file_number));
  }
  if (!ended) return DataLossError(path + ": snapshot ends before its end record");
  return Status::Ok();
}

}  // namespace tagfleet::db
