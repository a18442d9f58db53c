#include "fingerprint_db/record_apply.h"

#include <cmath>
#include <optional>
#include <string>

#include "fingerprint_db/record_codec.h"
#include "slam/core/epc.h"

namespace tagfleet::db {
namespace {

std::string Str(uint64_t v) { return std::to_string(v); }

// Finite stamps and poses only: NaN would break every later comparison.
Status CheckFinite(double v, const char* what) {
  if (!std::isfinite(v)) return InvalidArgumentError(std::string(what) + " is not finite");
  return Status::Ok();
}

}  // namespace

Status ResolveWindow(const FingerprintTables& tables, uint32_t robot,
                     std::span<const uint64_t> seqs, std::vector<uint32_t>& ids) {
  ids.clear();
  ids.reserve(seqs.size());
  const std::span<const uint32_t> by_seq = tables.inquiries_of(robot);
  // Members are usually consecutive in the robot's seq order: step forward before searching.
  size_t pos = 0;
  for (size_t i = 0; i < seqs.size(); ++i) {
    if (i > 0 && seqs[i] <= seqs[i - 1]) {
      return InvalidArgumentError("window seqs not strictly increasing at " + Str(seqs[i]));
    }
    if (i > 0 && pos + 1 < by_seq.size() && tables.inquiry(by_seq[pos + 1]).seq == seqs[i]) {
      ++pos;
    } else {
      std::optional<uint32_t> id = tables.FindInquiry(robot, seqs[i]);
      if (!id) {
        return InvalidArgumentError("window member seq " + Str(seqs[i]) + " of robot " +
                                    tables.robot_id(robot) + " is not a stored inquiry");
      }
      auto it = std::lower_bound(by_seq.begin(), by_seq.end(), seqs[i],
                                 [&](uint32_t a, uint64_t s) { return tables.inquiry(a).seq < s; });
      pos = static_cast<size_t>(it - by_seq.begin());
    }
    ids.push_back(by_seq[pos]);
  }
  return Status::Ok();
}

Status WindowTagChecker::Check(const FingerprintTables& tables, std::span<const uint32_t> window,
                               const slam::CombinedFingerprint& c) {
  if (c.num_antennas() != tables.num_antennas()) {
    return InvalidArgumentError("window inquiries and combined fingerprint differ in antennas");
  }
  if (++stamp_ == 0) {  // Wrapped: old stamps could collide.
    for (auto& m : marks_) std::fill(m.begin(), m.end(), 0u);
    stamp_ = 1;
  }
  marks_.resize(c.num_antennas());
  for (size_t a = 0; a < c.num_antennas(); ++a) {
    std::vector<uint32_t>& marks = marks_[a];
    if (marks.size() < tables.tags().size()) marks.resize(tables.tags().size(), 0u);
    for (const slam::TagCount& t : c.antennas[a].sums) marks[t.tag] = stamp_;
  }
  for (uint32_t id : window) {
    slam::TagIndex tag = 0;
    size_t antenna = 0;
    const bool ok = tables.ForEachInquiryTag(id, [&](size_t a, slam::TagIndex t) {
      if (marks_[a][t] == stamp_) return true;
      tag = t;
      antenna = a;
      return false;
    });
    if (!ok) {
      return InvalidArgumentError("window inquiry seq " + Str(tables.inquiry(id).seq) +
                                  " saw tag " + Str(tag) + " on antenna " + Str(antenna) +
                                  ", which the combined sums lack");
    }
  }
  return Status::Ok();
}

Status RecordApplier::CheckRobot(uint32_t robot) const {
  if (robot >= tables_.num_robots()) {
    return InvalidArgumentError("record names robot index " + Str(robot) + " but only " +
                                Str(tables_.num_robots()) + " are registered");
  }
  return Status::Ok();
}

Status RecordApplier::ApplyRobot(const RobotRegistered& r) {
  if (r.robot_index() != tables_.num_robots()) {
    return InvalidArgumentError("robot registered with index " + Str(r.robot_index()) +
                                ", expected " + Str(tables_.num_robots()));
  }
  if (r.robot_id().empty() || tables_.FindRobot(r.robot_id())) {
    return InvalidArgumentError("robot id '" + r.robot_id() + "' empty or registered twice");
  }
  tables_.AddRobot(r.robot_id());
  return Status::Ok();
}

Status RecordApplier::ApplyTag(uint32_t index, std::string_view epc_bytes) {
  if (index != tables_.tags().size()) {
    return InvalidArgumentError("tag interned with index " + Str(index) + ", expected " +
                                Str(tables_.tags().size()));
  }
  if (epc_bytes.size() != 12)
    return InvalidArgumentError("EPC of " + Str(epc_bytes.size()) + " bytes");
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string hex;
  for (char ch : epc_bytes) {
    hex += kHex[(static_cast<uint8_t>(ch) >> 4) & 0xF];
    hex += kHex[static_cast<uint8_t>(ch) & 0xF];
  }
  const std::optional<slam::Epc> epc = slam::Epc::Parse(hex);
  if (!epc || tables_.tags().Find(*epc))
    return InvalidArgumentError("EPC " + hex + " interned twice");
  tables_.tags().Intern(*epc);
  return Status::Ok();
}

Status RecordApplier::ApplyInquiry(uint32_t robot, uint64_t seq, double stamp_s) {
  TAGFLEET_RETURN_IF_ERROR(CheckRobot(robot));
  TAGFLEET_RETURN_IF_ERROR(CheckFinite(stamp_s, "inquiry stamp"));
  if (seq == 0) return InvalidArgumentError("inquiry with seq 0");
  TAGFLEET_RETURN_IF_ERROR(
      ValidateFingerprint(fingerprint_, tables_.num_antennas(), tables_.tags().size()));
  if (tables_.HasMessage(robot, seq)) {
    ++duplicates_;
    return Status::Ok();
  }
  tables_.AddInquiry(robot, seq, stamp_s, fingerprint_);
  return Status::Ok();
}

Status RecordApplier::ApplyOdometry(const OdometryRecord& r) {
  TAGFLEET_RETURN_IF_ERROR(CheckRobot(r.robot_index()));
  if (r.seq() == 0) return InvalidArgumentError("odometry with seq 0");
  for (double v : {r.stamp_s(), r.x_m(), r.y_m(), r.theta_rad()}) {
    TAGFLEET_RETURN_IF_ERROR(CheckFinite(v, "odometry value"));
  }
  if (tables_.HasMessage(r.robot_index(), r.seq())) {
    ++duplicates_;
    return Status::Ok();
  }
  tables_.AddOdometry(r.robot_index(), r.seq(), r.stamp_s(),
                      slam::Pose2(r.x_m(), r.y_m(), r.theta_rad()));
  return Status::Ok();
}

Status RecordApplier::ApplyCombined(uint32_t robot) {
  TAGFLEET_RETURN_IF_ERROR(CheckRobot(robot));
  // The scalars are recomputed here, so checking them against the sums again would be circular.
  for (slam::CombinedAntenna& a : combined_.antennas) slam::UpdateSumScalars(a);
  TAGFLEET_RETURN_IF_ERROR(ValidateCombined(combined_, tables_.num_antennas(),
                                            tables_.tags().size(),
                                            /*check_scalars=*/false));
  if (window_seqs_.size() != combined_.n || window_seqs_.front() != combined_.oldest_seq ||
      window_seqs_.back() != combined_.newest_seq) {
    return InvalidArgumentError("combined window seqs disagree with n, oldest_seq or newest_seq");
  }
  if (tables_.FindCombined(robot, combined_.newest_seq)) {
    ++duplicates_;
    return Status::Ok();
  }
  TAGFLEET_RETURN_IF_ERROR(ResolveWindow(tables_, robot, window_seqs_, window_ids_));
  tables_.AddCombined(robot, combined_, window_ids_);
  return Status::Ok();
}

Status RecordApplier::ApplyWalRecord(const Record& record) {
  ++records_;
  switch (record.kind_case()) {
    case Record::kRobotRegistered:
      return ApplyRobot(record.robot_registered());
    case Record::kTagInterned:
      return ApplyTag(record.tag_interned().tag_index(), record.tag_interned().epc());
    case Record::kInquiry: {
      const InquiryRecord& r = record.inquiry();
      fingerprint_.antennas.resize(static_cast<size_t>(r.antennas_size()));
      for (int a = 0; a < r.antennas_size(); ++a) {
        TAGFLEET_RETURN_IF_ERROR(
            CountsFromProto(r.antennas(a), tables_.tags().size(), fingerprint_.antennas[a]));
      }
      return ApplyInquiry(r.robot_index(), r.seq(), r.stamp_s());
    }
    case Record::kOdometry:
      return ApplyOdometry(record.odometry());
    case Record::kCombined: {
      const CombinedRecord& r = record.combined();
      combined_.oldest_seq = r.oldest_seq();
      combined_.newest_seq = r.newest_seq();
      combined_.n = r.n();
      combined_.path_length_m = r.path_length_m();
      combined_.term_self_score = r.term_self_score();
      combined_.antennas.resize(static_cast<size_t>(r.sums_size()));
      for (int a = 0; a < r.sums_size(); ++a) {
        TAGFLEET_RETURN_IF_ERROR(
            CountsFromProto(r.sums(a), tables_.tags().size(), combined_.antennas[a].sums));
      }
      DeltasToWindowSeqs(r.oldest_seq(),
                         std::span<const uint64_t>(r.window_seq_deltas().data(),
                                                   static_cast<size_t>(r.window_seq_deltas_size())),
                         window_seqs_);
      if (window_seqs_.empty()) return InvalidArgumentError("combined record without window");
      return ApplyCombined(r.robot_index());
    }
    case Record::kSnapshotMarker:
      return Status::Ok();
    default:
      return InvalidArgumentError("record kind " + Str(record.kind_case()) +
                                  " does not belong in a write-ahead log segment");
  }
}

Status RecordApplier::ApplyInquiryChunk(const InquiryChunk& chunk) {
  const int n = chunk.seq_size();
  const size_t na = snapshot_antennas_;
  if (chunk.robot_index_size() != n || chunk.stamp_s_size() != n ||
      static_cast<size_t>(chunk.antenna_sizes_size()) != static_cast<size_t>(n) * na ||
      chunk.tags_size() != chunk.counts_size()) {
    return InvalidArgumentError("inquiry chunk with inconsistent column lengths");
  }
  int next = 0;
  fingerprint_.antennas.resize(na);
  for (int i = 0; i < n; ++i) {
    for (size_t a = 0; a < na; ++a) {
      const uint32_t size = chunk.antenna_sizes(static_cast<int>(i * na + a));
      if (size > static_cast<uint32_t>(chunk.tags_size() - next)) {
        return InvalidArgumentError("inquiry chunk sizes exceed its tags");
      }
      slam::SparseCounts& counts = fingerprint_.antennas[a];
      counts.resize(size);
      for (uint32_t k = 0; k < size; ++k, ++next)
        counts[k] = {chunk.tags(next), chunk.counts(next)};
    }
    ++records_;
    TAGFLEET_RETURN_IF_ERROR(ApplyInquiry(chunk.robot_index(i), chunk.seq(i), chunk.stamp_s(i)));
  }
  if (next != chunk.tags_size()) return InvalidArgumentError("inquiry chunk with unused tags");
  return Status::Ok();
}

Status RecordApplier::ApplyOdometryChunk(const OdometryChunk& chunk) {
  const int n = chunk.seq_size();
  if (chunk.robot_index_size() != n || chunk.stamp_s_size() != n || chunk.x_m_size() != n ||
      chunk.y_m_size() != n || chunk.theta_rad_size() != n) {
    return InvalidArgumentError("odometry chunk with inconsistent column lengths");
  }
  OdometryRecord r;
  for (int i = 0; i < n; ++i) {
    r.set_robot_index(chunk.robot_index(i));
    r.set_seq(chunk.seq(i));
    r.set_stamp_s(chunk.stamp_s(i));
    r.set_x_m(chunk.x_m(i));
    r.set_y_m(chunk.y_m(i));
    r.set_theta_rad(chunk.theta_rad(i));
    ++records_;
    TAGFLEET_RETURN_IF_ERROR(ApplyOdometry(r));
  }
  return Status::Ok();
}

Status RecordApplier::ApplyCombinedChunk(const CombinedChunk& chunk) {
  const int n = chunk.newest_seq_size();
  const size_t na = snapshot_antennas_;
  if (chunk.robot_index_size() != n || chunk.oldest_seq_size() != n || chunk.n_size() != n ||
      chunk.path_length_m_size() != n || chunk.term_self_score_size() != n ||
      static_cast<size_t>(chunk.antenna_sizes_size()) != static_cast<size_t>(n) * na ||
      chunk.tags_size() != chunk.counts_size()) {
    return InvalidArgumentError("combined chunk with inconsistent column lengths");
  }
  int next_tag = 0;
  int next_delta = 0;
  combined_.antennas.resize(na);
  for (int i = 0; i < n; ++i) {
    combined_.oldest_seq = chunk.oldest_seq(i);
    combined_.newest_seq = chunk.newest_seq(i);
    combined_.n = chunk.n(i);
    combined_.path_length_m = chunk.path_length_m(i);
    combined_.term_self_score = chunk.term_self_score(i);
    for (size_t a = 0; a < na; ++a) {
      const uint32_t size = chunk.antenna_sizes(static_cast<int>(i * na + a));
      if (size > static_cast<uint32_t>(chunk.tags_size() - next_tag)) {
        return InvalidArgumentError("combined chunk sizes exceed its tags");
      }
      slam::SparseCounts& sums = combined_.antennas[a].sums;
      sums.resize(size);
      for (uint32_t k = 0; k < size; ++k, ++next_tag) {
        sums[k] = {chunk.tags(next_tag), chunk.counts(next_tag)};
      }
      TAGFLEET_RETURN_IF_ERROR(ValidateCounts(sums, tables_.tags().size()));
    }
    if (combined_.n == 0 ||
        combined_.n > static_cast<uint32_t>(chunk.window_seq_deltas_size() - next_delta)) {
      return InvalidArgumentError("combined chunk window sizes exceed its deltas");
    }
    DeltasToWindowSeqs(
        combined_.oldest_seq,
        std::span<const uint64_t>(chunk.window_seq_deltas().data() + next_delta, combined_.n),
        window_seqs_);
    next_delta += static_cast<int>(combined_.n);
    ++records_;
    TAGFLEET_RETURN_IF_ERROR(ApplyCombined(chunk.robot_index(i)));
  }
  if (next_tag != chunk.tags_size() || next_delta != chunk.window_seq_deltas_size()) {
    return InvalidArgumentError("combined chunk with unused entries");
  }
  return Status::Ok();
}

Status RecordApplier::ApplyPostingChunk(const PostingChunk& chunk) {
  if (chunk.postings_size() != chunk.lists_size() || chunk.last_doc_size() != chunk.lists_size()) {
    return InvalidArgumentError("posting chunk with inconsistent column lengths");
  }
  if (chunk.lists_size() == 0) return InvalidArgumentError("posting chunk without lists");
  if (uint64_t{chunk.first_tag()} + static_cast<uint64_t>(chunk.lists_size()) >
      tables_.tags().size()) {
    return InvalidArgumentError("posting chunk lists run past the dictionary");
  }
  for (int i = 0; i < chunk.lists_size(); ++i) {
    TAGFLEET_RETURN_IF_ERROR(tables_.LoadPostings(
        chunk.index(), chunk.antenna(), chunk.first_tag() + static_cast<uint32_t>(i),
        chunk.lists(i), chunk.postings(i), chunk.last_doc(i),
        /*continued=*/i == 0 && chunk.first_list_continued()));
  }
  return Status::Ok();
}

Status RecordApplier::ApplySnapshotRecord(const Record& record) {
  if (snapshot_ended_) return InvalidArgumentError("record after the snapshot's end record");
  if (!snapshot_begun_ && record.kind_case() != Record::kSnapshotBegin) {
    return InvalidArgumentError("snapshot does not start with its begin record");
  }
  switch (record.kind_case()) {
    case Record::kSnapshotBegin:
      if (snapshot_begun_) return InvalidArgumentError("second snapshot begin record");
      snapshot_begun_ = true;
      snapshot_number_ = record.snapshot_begin().snapshot_number();
      snapshot_antennas_ = record.snapshot_begin().num_antennas();
      // Sizes every per-inquiry column below: validated before anything is allocated by it.
      if (snapshot_antennas_ > kMaxStoredAntennas) {
        return InvalidArgumentError("snapshot begin record declares " + Str(snapshot_antennas_) +
                                    " antennas, at most " + Str(kMaxStoredAntennas) +
                                    " are stored");
      }
      snapshot_postings_ = record.snapshot_begin().postings_included();
      if (snapshot_postings_) tables_.BeginSnapshotPostings();
      return Status::Ok();
    case Record::kRobotRegistered:
      ++records_;
      return ApplyRobot(record.robot_registered());
    case Record::kTagChunk: {
      const TagChunk& chunk = record.tag_chunk();
      if (chunk.epcs().size() % 12 != 0) return InvalidArgumentError("tag chunk of partial EPCs");
      for (size_t i = 0; i < chunk.epcs().size() / 12; ++i) {
        ++records_;
        TAGFLEET_RETURN_IF_ERROR(ApplyTag(chunk.first_tag_index() + static_cast<uint32_t>(i),
                                          std::string_view(chunk.epcs()).substr(i * 12, 12)));
      }
      return Status::Ok();
    }
    case Record::kInquiryChunk:
      return ApplyInquiryChunk(record.inquiry_chunk());
    case Record::kOdometryChunk:
      return ApplyOdometryChunk(record.odometry_chunk());
    case Record::kCombinedChunk:
      return ApplyCombinedChunk(record.combined_chunk());
    case Record::kPostingChunk:
      if (!snapshot_postings_) return InvalidArgumentError("posting chunk in a snapshot without");
      return ApplyPostingChunk(record.posting_chunk());
    case Record::kSnapshotEnd: {
      const SnapshotEnd& e = record.snapshot_end();
      if (e.num_robots() != tables_.num_robots() || e.num_tags() != tables_.tags().size() ||
          e.num_inquiries() != tables_.num_inquiries() ||
          e.num_odometry() != tables_.num_odometry() ||
          e.num_combined() != tables_.num_combined()) {
        return InvalidArgumentError("snapshot end record counts disagree with its contents");
      }
      snapshot_ended_ = true;
      if (snapshot_postings_) tables_.EndSnapshotPostings();
      return Status::Ok();
    }
    default:
      return InvalidArgumentError("record kind " + Str(record.kind_case()) +
                                  " does not belong in a snapshot");
  }
}

Status RecordApplier::FinishSnapshot() const {
  if (!snapshot_ended_) return InvalidArgumentError("snapshot ends before its end record");
  return Status::Ok();
}

}  // namespace tagfleet::db
