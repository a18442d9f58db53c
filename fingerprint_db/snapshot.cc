#include "fingerprint_db/snapshot.h"

#include "fingerprint_db/record_apply.h"
#include "fingerprint_db/record_file_reader.h"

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

void EncodePostingChunk(const FingerprintTables& tables, uint32_t index, size_t antenna,
                        slam::TagIndex begin, slam::TagIndex end,
                        const std::vector<InvertedIndex::ListCut>& cut, std::string* payload) {
  Record r;
  PostingChunk* chunk = r.mutable_posting_chunk();
  chunk->set_index(index);
  chunk->set_antenna(static_cast<uint32_t>(antenna));
  chunk->set_first_tag(begin);
  const InvertedIndex& ix = index == 0 ? tables.inquiry_index() : tables.combined_index();
  for (slam::TagIndex t = begin; t < end; ++t) {
    const InvertedIndex::ListCut& c = cut[t];
    chunk->add_lists(std::string(ix.ListBytes(antenna, t, c.bytes)));
    chunk->add_postings(c.postings);
    chunk->add_last_doc(c.last_doc);
  }
  Serialize(r, payload);
}

void EncodeRobot(const FingerprintTables& tables, uint32_t robot, std::string* payload) {
  Record r;
  r.mutable_robot_registered()->set_robot_index(robot);
  r.mutable_robot_registered()->set_robot_id(tables.robot_id(robot));
  Serialize(r, payload);
}

void EncodeTagChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                    std::string* payload) {
  Record r;
  TagChunk* chunk = r.mutable_tag_chunk();
  chunk->set_first_tag_index(static_cast<uint32_t>(begin));
  std::string* epcs = chunk->mutable_epcs();
  for (uint64_t i = begin; i < end; ++i) {
    const auto& bytes = tables.tags().epc(static_cast<slam::TagIndex>(i)).bytes();
    epcs->append(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  }
  Serialize(r, payload);
}

void EncodeInquiryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                        std::string* payload) {
  Record r;
  InquiryChunk* chunk = r.mutable_inquiry_chunk();
  slam::Fingerprint fp;
  for (uint64_t i = begin; i < end; ++i) {
    const auto id = static_cast<uint32_t>(i);
    const InquiryEntry& e = tables.inquiry(id);
    chunk->add_robot_index(e.robot);
    chunk->add_seq(e.seq);
    chunk->add_stamp_s(e.stamp_s);
    tables.DecodeInquiry(id, fp);
    for (const slam::SparseCounts& counts : fp.antennas) {
      chunk->add_antenna_sizes(static_cast<uint32_t>(counts.size()));
      for (const slam::TagCount& c : counts) {
        chunk->add_tags(c.tag);
        chunk->add_counts(c.count);
      }
    }
  }
  Serialize(r, payload);
}

void EncodeOdometryChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                         std::string* payload) {
  Record r;
  OdometryChunk* chunk = r.mutable_odometry_chunk();
  for (uint64_t i = begin; i < end; ++i) {
    const OdometryEntry& e = tables.odometry(static_cast<uint32_t>(i));
    chunk->add_robot_index(e.robot);
    chunk->add_seq(e.seq);
    chunk->add_stamp_s(e.stamp_s);
    chunk->add_x_m(e.x_m);
    chunk->add_y_m(e.y_m);
    chunk->add_theta_rad(e.theta_rad);
  }
  Serialize(r, payload);
}

void EncodeCombinedChunk(const FingerprintTables& tables, uint64_t begin, uint64_t end,
                         std::string* payload) {
  Record r;
  CombinedChunk* chunk = r.mutable_combined_chunk();
  slam::CombinedFingerprint c;
  std::vector<uint32_t> window;
  for (uint64_t i = begin; i < end; ++i) {
    const auto id = static_cast<uint32_t>(i);
    const CombinedEntry& e = tables.combined(id);
    tables.DecodeCombined(id, c);
    tables.DecodeWindow(id, window);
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

StatusOr<SnapshotLoad> LoadSnapshot(const std::string& path, FingerprintTables& tables) {
  RecordApplier applier(tables);
  Record record;
  StatusOr<RecordFileScan> scan = ScanRecordFile(
      path, FileKind::kSnapshot, /*may_have_torn_tail=*/false,
      [&](std::string_view payload, uint64_t) -> Status {
        if (!record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
          return DataLossError("record does not parse as tagfleet.db.Record");
        }
        Status s = applier.ApplySnapshotRecord(record);
        if (!s.ok()) return DataLossError(s.message());
        return Status::Ok();
      });
  if (!scan.ok()) return scan.status();
  Status finished = applier.FinishSnapshot();
  if (!finished.ok()) {
    return DataLossError(path + ": at offset " + std::to_string(scan->valid_end) + ": " +
                         finished.message());
  }
  if (applier.snapshot_number() != scan->header.file_number) {
    return DataLossError(path + ": begin record names snapshot " +
                         std::to_string(applier.snapshot_number()) + ", header " +
                         std::to_string(scan->header.file_number));
  }
  return SnapshotLoad{applier.snapshot_number(), applier.records(), scan->file_bytes};
}

}  // namespace tagfleet::db
