#include "fingerprint_db/fingerprint_store.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/record_apply.h"
#include "fingerprint_db/record_codec.h"
#include "fingerprint_db/record_file_reader.h"
#include "fingerprint_db/record_file_writer.h"
#include "fingerprint_db/record_format.h"

namespace tagfleet::db {
namespace {

std::string Str(uint64_t v) { return std::to_string(v); }

Status CheckFinite(double v, const char* what) {
  if (!std::isfinite(v)) return InvalidArgumentError(std::string(what) + " is not finite");
  return Status::Ok();
}

}  // namespace

Status StoreOptions::Validate() const {
  if (!(sync_interval_s >= 0.0) || !std::isfinite(sync_interval_s))
    return InvalidArgumentError("sync_interval_s must be >= 0 seconds");
  if (segment_bytes == 0) return InvalidArgumentError("segment_bytes must be > 0");
  if (max_pending_bytes == 0) return InvalidArgumentError("max_pending_bytes must be > 0");
  if (!(retry_interval_s > 0.0) || !std::isfinite(retry_interval_s))
    return InvalidArgumentError("retry_interval_s must be > 0 seconds");
  if (snapshot_chunk_bytes < kMinSnapshotChunkBytes ||
      snapshot_chunk_bytes > kMaxSnapshotChunkBytes) {
    return InvalidArgumentError("snapshot_chunk_bytes must be in " + Str(kMinSnapshotChunkBytes) +
                                ".." + Str(kMaxSnapshotChunkBytes));
  }
  return Status::Ok();
}

FingerprintStore::FingerprintStore(std::string dir, StoreOptions options)
    : dir_(std::move(dir)), options_(std::move(options)) {}

StatusOr<std::unique_ptr<FingerprintStore>> FingerprintStore::Open(const std::string& dir,
                                                                   StoreOptions options) {
  TAGFLEET_RETURN_IF_ERROR(options.Validate());
  if (options.file_system == nullptr) options.file_system = FileSystem::Posix();
  std::unique_ptr<FingerprintStore> store(new FingerprintStore(dir, std::move(options)));
  if (store->options_.read_only) {
    if (!std::filesystem::is_directory(dir)) return NotFoundError(dir + ": no such directory");
  } else {
    const bool existed = std::filesystem::is_directory(dir);
    TAGFLEET_RETURN_IF_ERROR(CreateDirectories(dir));
    // A new store's directory entry must be as durable as the first acknowledged record in it.
    if (!existed) {
      std::filesystem::path path = std::filesystem::absolute(dir).lexically_normal();
      if (!path.has_filename()) path = path.parent_path();  // "a/b/" names "a/b".
      TAGFLEET_RETURN_IF_ERROR(
          SyncDirectory(path.parent_path().string(), store->options_.file_system));
    }
    TAGFLEET_ASSIGN_OR_RETURN(store->lock_, DirectoryLock::Acquire(dir));
  }
  const auto start = std::chrono::steady_clock::now();
  TAGFLEET_RETURN_IF_ERROR(store->Recover());
  store->report_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (store->options_.read_only) return store;
  if (store->options_.sync_interval_s > 0.0) {
    store->sync_thread_ = std::thread([s = store.get()] { s->SyncLoop(); });
  }
  if (store->options_.auto_snapshot_wal_bytes > 0) {
    store->snapshot_thread_ = std::thread([s = store.get()] { s->SnapshotLoop(); });
  }
  return store;
}

FingerprintStore::~FingerprintStore() {
  const Status s = Close();
  if (!s.ok()) spdlog::error("fingerprint store {}: closing: {}", dir_, s.ToString());
}

Status FingerprintStore::Close() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (closed_) return Status::Ok();
    stop_ = true;
  }
  wake_.notify_all();
  snapshot_wake_.notify_all();
  if (snapshot_thread_.joinable()) snapshot_thread_.join();
  if (sync_thread_.joinable()) sync_thread_.join();
  Status s = SyncAndNotify();
  std::lock_guard<std::mutex> sync_lock(sync_mu_);
  std::lock_guard<std::mutex> lock(mu_);
  closed_ = true;
  if (wal_.is_open()) {
    const Status c = wal_.Close();
    if (s.ok()) s = c;
  }
  lock_ = DirectoryLock();  // Another store may open the directory from now on.
  return s;
}

// --------------------------------------------------------------------------------------------
// Recovery

Status FingerprintStore::Recover() {
  TAGFLEET_ASSIGN_OR_RETURN(std::vector<std::string> names, ListFiles(dir_));
  auto warn = [this](std::string message) {
    if (!options_.read_only) spdlog::warn("fingerprint store {}: {}", dir_, message);
    report_.warnings.push_back(std::move(message));
  };
  // Every change recovery makes to the directory goes through here: a read-only open only
  // reports what it would do.
  const bool write = !options_.read_only;
  auto change = [&](const std::string& what, const std::function<Status()>& fn) -> Status {
    if (write) TAGFLEET_RETURN_IF_ERROR(fn());
    warn(write ? what : "on open: " + what);
    return Status::Ok();
  };

  std::vector<uint64_t> segments;
  std::vector<uint64_t> snapshots;
  for (const std::string& name : names) {
    const DbFileName f = ParseDbFileName(name);
    switch (f.type) {
      case DbFileType::kWalSegment:
        segments.push_back(f.number);
        break;
      case DbFileType::kSnapshot:
        snapshots.push_back(f.number);
        break;
      case DbFileType::kTemporary:
        // An unfinished snapshot: the previous one (or the log) still holds everything.
        TAGFLEET_RETURN_IF_ERROR(change("removed unfinished snapshot " + name, [&] {
          return RemoveFile(dir_ + "/" + name, options_.file_system);
        }));
        break;
      case DbFileType::kUnreadable:
      case DbFileType::kLock:
      case DbFileType::kOther:
        break;
    }
  }
  std::sort(segments.begin(), segments.end());
  std::sort(snapshots.begin(), snapshots.end());

  // The newest snapshot whose own file loads and whose later segments are all present; an older
  // one (or the log from segment 1) stands in for a snapshot that does not load, which is why the
  // store keeps one previous snapshot and the segments after it (ApplyRetention).
  auto segments_from = [&](uint64_t first) {
    std::vector<uint64_t> out;
    for (uint64_t s : segments) {
      if (s >= first) out.push_back(s);
    }
    return out;
  };
  auto contiguous_from = [&](uint64_t first) {
    const std::vector<uint64_t> from = segments_from(first);
    for (size_t i = 0; i < from.size(); ++i) {
      if (from[i] != first + i) return false;
    }
    return true;
  };
  tables_.BeginBulkLoad();
  uint64_t first_live = 1;
  std::vector<uint64_t> unreadable;
  std::string failures;
  bool loaded = snapshots.empty();
  for (auto it = snapshots.rbegin(); it != snapshots.rend() && !loaded; ++it) {
    const uint64_t number = *it;
    if (!contiguous_from(number)) continue;  // The gap is reported below if nothing else loads.
    StatusOr<SnapshotLoad> load =
        LoadSnapshot(dir_ + "/" + SnapshotFileName(number), tables_, options_.file_system);
    if (load.ok()) {
      report_.snapshot_number = number;
      report_.snapshot_entries = load->entries;
      first_live = number;
      loaded = true;
      break;
    }
    // A newer format is not damage: no older snapshot may stand in for it. Anything else (damage,
    // an I/O error reading it) leaves the previous snapshot and the log to stand in.
    if (load.status().code() == StatusCode::kFailedPrecondition) return load.status();
    failures += (failures.empty() ? "" : "; ") + load.status().message();
    unreadable.push_back(number);
    tables_ = FingerprintTables();
    tables_.BeginBulkLoad();
  }
  if (!loaded) {
    if (!segments.empty() && segments.front() == 1 && contiguous_from(1)) {
      loaded = true;  // The whole log is still there.
    } else if (!unreadable.empty()) {
      return DataLossError(failures + "; no older snapshot or complete log to recover from");
    }
  }
  if (!unreadable.empty()) {
    // Renamed aside rather than deleted: `tagfleet db check` lists them for inspection, and the
    // next snapshot's retention no longer counts them as the previous good one.
    for (uint64_t number : unreadable) {
      const std::string name = SnapshotFileName(number);
      TAGFLEET_RETURN_IF_ERROR(
          change("snapshot " + name + " does not load; recovered from " +
                     (first_live > 1 ? SnapshotFileName(first_live) : std::string("the log")) +
                     " and the log after it, and renamed it " + UnreadableFileName(name),
                 [&] {
                   return RenameFile(dir_ + "/" + name, dir_ + "/" + UnreadableFileName(name),
                                     options_.file_system);
                 }));
    }
    report_.unreadable_snapshots = unreadable;
    if (write) TAGFLEET_RETURN_IF_ERROR(SyncDirectory(dir_, options_.file_system));
    report_.snapshot_fallback = true;
  }

  // The live segments must be first_live, first_live + 1, ... without a gap.
  std::vector<uint64_t> live = segments_from(first_live);
  for (size_t i = 0; i < live.size(); ++i) {
    const uint64_t expected = first_live + i;
    if (live[i] != expected) {
      return DataLossError(dir_ + "/" + WalSegmentFileName(expected) +
                           ": missing write-ahead log segment (found " +
                           WalSegmentFileName(live[i]) + " instead)");
    }
  }
  // What a crash kept the last snapshot's retention from deleting.
  if (write) TAGFLEET_RETURN_IF_ERROR(ApplyRetention(first_live));

  // A newest segment shorter than its header is a crash inside segment creation: nothing was
  // ever logged to it, so it is removed.
  if (!live.empty()) {
    const std::string path = dir_ + "/" + WalSegmentFileName(live.back());
    TAGFLEET_ASSIGN_OR_RETURN(ReadableFile file, ReadableFile::Open(path, options_.file_system));
    if (file.size() < kFileHeaderBytes) {
      std::string bytes;
      TAGFLEET_RETURN_IF_ERROR(file.ReadAt(0, file.size(), &bytes));
      if (!IsPlausibleHeaderPrefix(bytes)) {
        return DataLossError(path + ": truncated header (" + Str(bytes.size()) +
                             " bytes) that is not the start of a tagfleet header");
      }
      TAGFLEET_RETURN_IF_ERROR(
          change("removed " + WalSegmentFileName(live.back()) + ": " + Str(file.size()) +
                     "-byte header left by a crash during segment creation",
                 [&]() -> Status {
                   TAGFLEET_RETURN_IF_ERROR(RemoveFile(path, options_.file_system));
                   return SyncDirectory(dir_, options_.file_system);
                 }));
      live.pop_back();
    }
  }

  RecordApplier applier(tables_);
  Record record;
  for (size_t i = 0; i < live.size(); ++i) {
    const bool newest = i + 1 == live.size();
    const std::string path = dir_ + "/" + WalSegmentFileName(live[i]);
    auto apply = [&](std::string_view payload, uint64_t) -> Status {
      if (!record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
        return DataLossError("record does not parse as tagfleet.db.Record");
      }
      Status s = applier.ApplyWalRecord(record);
      if (!s.ok()) return DataLossError(s.message());
      return Status::Ok();
    };
    TAGFLEET_ASSIGN_OR_RETURN(
        RecordFileScan scan,
        ScanRecordFile(path, FileKind::kWalSegment, newest, apply, options_.file_system));
    if (scan.header.file_number != live[i]) {
      return DataLossError(path + ": header names segment " + Str(scan.header.file_number));
    }
    if (scan.torn_tail && scan.tail_written && !options_.drop_damaged_tail) {
      return DataLossError(
          path + ": the last record (" + scan.torn_reason +
          ") was written completely and damaged afterwards, so it may have been synced and "
          "acknowledged; `tagfleet db repair --drop-damaged-tail` cuts it (" +
          Str(scan.file_bytes - scan.valid_end) + " bytes)");
    }
    if (scan.torn_tail) {
      TAGFLEET_RETURN_IF_ERROR(change(
          "torn tail of " + path + " cut at offset " + Str(scan.valid_end) + " (" +
              scan.torn_reason + ", " + Str(scan.file_bytes - scan.valid_end) + " bytes dropped)",
          [&] { return TruncateFile(path, scan.valid_end, options_.file_system); }));
      report_.torn_tail_cut = true;
      report_.torn_tail_file = path;
      report_.torn_tail_offset = scan.valid_end;
    } else if (newest && write) {
      // What a killed process wrote may still sit in the page cache only; everything recovered
      // counts as durable, so make it so.
      TAGFLEET_ASSIGN_OR_RETURN(FileHandle f,
                                FileHandle::OpenForAppend(path, options_.file_system));
      TAGFLEET_RETURN_IF_ERROR(f.Sync());
    }
    ++report_.segments_replayed;
  }
  report_.records_replayed = applier.records();
  report_.duplicate_records = applier.duplicates();
  const auto index_start = std::chrono::steady_clock::now();
  if (Status s = tables_.FinishBulkLoad(); !s.ok()) {
    return DataLossError(dir_ + ": " + s.message());
  }
  report_.index_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - index_start).count();

  durable_.resize(tables_.num_robots());
  for (uint32_t r = 0; r < tables_.num_robots(); ++r) durable_[r] = tables_.messages(r).prefix();
  if (!write) {
    closed_ = true;  // Nothing may be written, and Close has nothing to sync.
    return Status::Ok();
  }
  // Each open writes a fresh segment, so a segment only ever grows within one process lifetime.
  const uint64_t next = live.empty() ? first_live : live.back() + 1;
  TAGFLEET_ASSIGN_OR_RETURN(
      wal_, WalWriter::Create(dir_, next, options_.segment_bytes, options_.file_system));
  current_segment_ = wal_.segment_number();
  tables_.ShrinkToFit();  // Growth slack of the entry vectors; posting lists are exact already.
  return Status::Ok();
}

// --------------------------------------------------------------------------------------------
// Writes

Status FingerprintStore::CheckWritable() const {
  if (options_.read_only) {
    return FailedPreconditionError("fingerprint store " + dir_ + " is open read-only");
  }
  if (closed_) return FailedPreconditionError("fingerprint store " + dir_ + " is closed");
  if (degraded_ && pending_.size() >= options_.max_pending_bytes) {
    // Bounded memory while the disk is failing: refuse until the log can be written again. The
    // robots keep what is unacknowledged and resend it.
    return UnavailableError("fingerprint store " + dir_ + " is waiting for its disk (" +
                            Str(pending_.size()) +
                            " bytes not yet written): " + last_write_error_.message());
  }
  return Status::Ok();
}

uint32_t FingerprintStore::RobotIndexLocked(std::string_view robot) {
  if (std::optional<uint32_t> r = tables_.FindRobot(robot)) return *r;
  const uint32_t index = tables_.AddRobot(robot);
  durable_.push_back(0);
  RobotRegistered* r = robot_record_.mutable_robot_registered();
  r->set_robot_index(index);
  r->set_robot_id(std::string(robot));
  // A registration is a few bytes plus an id the callers bound (a wire or dataset identifier).
  const Status appended = AppendRecordLocked(robot_record_);
  assert(appended.ok());
  (void)appended;
  return index;
}

Status FingerprintStore::AppendRecordLocked(const Record& record) {
  payload_.clear();
  record.SerializeToString(&payload_);
  return AppendFrame(payload_, pending_);
}

StatusOr<PutOutcome> FingerprintStore::FinishPut(std::unique_lock<std::mutex>& lock) {
  const bool backlog = pending_.size() >= options_.max_pending_bytes && !degraded_;
  lock.unlock();
  // The put is stored either way; if the sync fails it stays pending (and unacknowledged) and the
  // sync thread retries.
  if (backlog) (void)SyncAndNotify();
  return PutOutcome::kInserted;
}

StatusOr<slam::TagIndex> FingerprintStore::InternTag(const slam::Epc& epc) {
  std::unique_lock<std::mutex> lock(mu_);
  TAGFLEET_RETURN_IF_ERROR(CheckWritable());
  if (std::optional<slam::TagIndex> t = tables_.tags().Find(epc)) return *t;
  const slam::TagIndex index = tables_.tags().Intern(epc);
  TagInterned* t = tag_record_.mutable_tag_interned();
  t->set_tag_index(index);
  t->set_epc(std::string(reinterpret_cast<const char*>(epc.bytes().data()), epc.bytes().size()));
  const Status appended = AppendRecordLocked(tag_record_);
  assert(appended.ok());  // 12 bytes of EPC and an index.
  (void)appended;
  TAGFLEET_RETURN_IF_ERROR(FinishPut(lock).status());
  return index;
}

StatusOr<PutOutcome> FingerprintStore::PutInquiry(uint64_t seq, const slam::Inquiry& inquiry) {
  if (inquiry.robot.empty()) return InvalidArgumentError("inquiry without robot id");
  if (seq == 0) return InvalidArgumentError("seq 0: robot message seqs start at 1");
  TAGFLEET_RETURN_IF_ERROR(CheckFinite(inquiry.stamp_s, "inquiry stamp"));
  std::unique_lock<std::mutex> lock(mu_);
  TAGFLEET_RETURN_IF_ERROR(CheckWritable());
  if (std::optional<uint32_t> r = tables_.FindRobot(inquiry.robot);
      r && tables_.HasMessage(*r, seq)) {
    return PutOutcome::kDuplicate;
  }
  TAGFLEET_RETURN_IF_ERROR(
      ValidateFingerprint(inquiry.fingerprint, tables_.num_antennas(), tables_.tags().size()));
  const uint32_t robot = RobotIndexLocked(inquiry.robot);
  InquiryRecord* r = inquiry_record_.mutable_inquiry();
  r->Clear();
  r->set_robot_index(robot);
  r->set_seq(seq);
  r->set_stamp_s(inquiry.stamp_s);
  for (const slam::SparseCounts& counts : inquiry.fingerprint.antennas) {
    CountsToProto(counts, r->add_antennas());
  }
  TAGFLEET_RETURN_IF_ERROR(AppendRecordLocked(inquiry_record_)
                               .WithContext("inquiry " + Str(seq) + " of robot " + inquiry.robot));
  tables_.AddInquiry(robot, seq, inquiry.stamp_s, inquiry.fingerprint);
  return FinishPut(lock);
}

StatusOr<PutOutcome> FingerprintStore::PutOdometry(uint64_t seq,
                                                   const slam::OdometrySample& sample) {
  if (sample.robot.empty()) return InvalidArgumentError("odometry without robot id");
  if (seq == 0) return InvalidArgumentError("seq 0: robot message seqs start at 1");
  for (double v : {sample.stamp_s, sample.pose.x_m, sample.pose.y_m, sample.pose.theta_rad}) {
    TAGFLEET_RETURN_IF_ERROR(CheckFinite(v, "odometry value"));
  }
  std::unique_lock<std::mutex> lock(mu_);
  TAGFLEET_RETURN_IF_ERROR(CheckWritable());
  if (std::optional<uint32_t> r = tables_.FindRobot(sample.robot);
      r && tables_.HasMessage(*r, seq)) {
    return PutOutcome::kDuplicate;
  }
  const uint32_t robot = RobotIndexLocked(sample.robot);
  OdometryRecord* r = odometry_record_.mutable_odometry();
  r->set_robot_index(robot);
  r->set_seq(seq);
  r->set_stamp_s(sample.stamp_s);
  r->set_x_m(sample.pose.x_m);
  r->set_y_m(sample.pose.y_m);
  r->set_theta_rad(sample.pose.theta_rad);
  TAGFLEET_RETURN_IF_ERROR(AppendRecordLocked(odometry_record_));
  tables_.AddOdometry(robot, seq, sample.stamp_s, sample.pose);
  return FinishPut(lock);
}

StatusOr<PutOutcome> FingerprintStore::PutCombined(std::string_view robot_id,
                                                   const slam::CombinedFingerprint& combined,
                                                   std::span<const uint64_t> window_seqs) {
  std::unique_lock<std::mutex> lock(mu_);
  TAGFLEET_RETURN_IF_ERROR(CheckWritable());
  const std::optional<uint32_t> robot = tables_.FindRobot(robot_id);
  if (!robot) {
    return InvalidArgumentError("combined fingerprint of robot '" + std::string(robot_id) +
                                "', which has no stored inquiries");
  }
  if (tables_.FindCombined(*robot, combined.newest_seq)) return PutOutcome::kDuplicate;
  TAGFLEET_RETURN_IF_ERROR(
      ValidateCombined(combined, tables_.num_antennas(), tables_.tags().size()));
  if (window_seqs.empty()) {
    // Every stored inquiry of the robot in [oldest_seq, newest_seq].
    window_seqs_.clear();
    const std::span<const uint32_t> by_seq = tables_.inquiries_of(*robot);
    auto it = std::lower_bound(by_seq.begin(), by_seq.end(), combined.oldest_seq,
                               [&](uint32_t a, uint64_t s) { return tables_.inquiry(a).seq < s; });
    for (; it != by_seq.end() && tables_.inquiry(*it).seq <= combined.newest_seq; ++it) {
      window_seqs_.push_back(tables_.inquiry(*it).seq);
    }
    window_seqs = window_seqs_;
  }
  if (window_seqs.size() != combined.n || window_seqs.front() != combined.oldest_seq ||
      window_seqs.back() != combined.newest_seq) {
    return InvalidArgumentError("combined fingerprint window of " + Str(window_seqs.size()) +
                                " stored inquiries from " + Str(window_seqs.front()) + " to " +
                                Str(window_seqs.back()) + " disagrees with n = " + Str(combined.n) +
                                ", oldest_seq = " + Str(combined.oldest_seq) +
                                ", newest_seq = " + Str(combined.newest_seq));
  }
  TAGFLEET_RETURN_IF_ERROR(ResolveWindow(tables_, *robot, window_seqs, window_ids_));
  TAGFLEET_RETURN_IF_ERROR(window_checker_.Check(tables_, window_ids_, combined));
  CombinedRecord* r = combined_record_.mutable_combined();
  r->Clear();
  r->set_robot_index(*robot);
  r->set_oldest_seq(combined.oldest_seq);
  r->set_newest_seq(combined.newest_seq);
  r->set_n(combined.n);
  r->set_path_length_m(combined.path_length_m);
  r->set_term_self_score(combined.term_self_score);
  for (const slam::CombinedAntenna& a : combined.antennas) CountsToProto(a.sums, r->add_sums());
  WindowSeqsToDeltas(combined.oldest_seq, window_seqs, r->mutable_window_seq_deltas());
  TAGFLEET_RETURN_IF_ERROR(AppendRecordLocked(combined_record_)
                               .WithContext("combined fingerprint " + Str(combined.newest_seq) +
                                            " of robot " + std::string(robot_id)));
  tables_.AddCombined(*robot, combined, window_ids_);
  return FinishPut(lock);
}

// --------------------------------------------------------------------------------------------
// Group commit

Status FingerprintStore::FlushLocked(bool rotate_after, uint64_t* new_segment,
                                     std::vector<RobotWatermark>* advanced, SnapshotCut* cut) {
  std::vector<uint64_t> prefixes;
  bool rewind = false;
  {
    std::lock_guard<std::mutex> lock(mu_);
    if (pending_.empty() && !rotate_after && !needs_rewind_) return Status::Ok();
    rewind = needs_rewind_;
    writing_.swap(pending_);
    // Everything accepted so far is in writing_, so these prefixes are durable once it is.
    prefixes.resize(tables_.num_robots());
    for (uint32_t r = 0; r < prefixes.size(); ++r) prefixes[r] = tables_.messages(r).prefix();
    // Taken under the same lock as the swap: the tables now hold exactly what the segments up to
    // and including the current one will hold once writing_ is in it.
    if (cut) {
      cut->extent = ExtentOf(tables_);
      cut->num_antennas = static_cast<uint32_t>(tables_.num_antennas());
      cut->postings = PostingCutOf(tables_);
    }
  }
  // After a failed write or fdatasync the segment is first cut back to its synced length: the
  // group is then written again in full, never merely synced again (the kernel may have dropped
  // the pages whose write-back failed).
  Status s = rewind ? wal_.Rewind() : Status::Ok();
  if (s.ok() && !writing_.empty()) {
    s = wal_.Write(writing_);
    if (s.ok()) s = wal_.Sync();
  }
  const uint64_t written = writing_.size();
  Status rotated = Status::Ok();
  if (s.ok() && (rotate_after || wal_.full())) {
    rotated = wal_.Rotate();
    if (rotated.ok() && new_segment) *new_segment = wal_.segment_number();
  }
  std::lock_guard<std::mutex> lock(mu_);
  if (!s.ok()) {
    // Nothing of this group is acknowledged. It goes back in front of what arrived meanwhile and
    // is rewritten on the next attempt; puts continue into memory up to max_pending_bytes.
    writing_.append(pending_);
    pending_.swap(writing_);
    writing_.clear();
    needs_rewind_ = true;
    if (!degraded_) {
      spdlog::error(
          "fingerprint store {}: write-ahead log write failed; retrying every {:g} ms "
          "until it succeeds, nothing written since the last sync is acknowledged: {}",
          dir_, 1e3 * options_.retry_interval_s, s.ToString());
    }
    degraded_ = true;
    ++write_failures_;
    last_write_error_ = s;
    return Status(s.code(), "write-ahead log write failed (the store retries): " + s.message());
  }
  writing_.clear();
  needs_rewind_ = false;
  if (degraded_) {
    spdlog::info("fingerprint store {}: write-ahead log writes succeed again after {} failure(s)",
                 dir_, write_failures_);
    degraded_ = false;
  }
  ++syncs_;
  wal_bytes_written_ += written;
  current_segment_ = wal_.segment_number();
  // A snapshot's cut starts the count again: what was written before it is covered.
  wal_bytes_since_snapshot_ = cut && rotated.ok() ? 0 : wal_bytes_since_snapshot_ + written;
  if (options_.auto_snapshot_wal_bytes > 0 && !snapshot_requested_ &&
      wal_bytes_since_snapshot_ >= options_.auto_snapshot_wal_bytes) {
    snapshot_requested_ = true;
    snapshot_wake_.notify_one();
  }
  for (uint32_t r = 0; r < prefixes.size(); ++r) {
    if (prefixes[r] > durable_[r]) {
      durable_[r] = prefixes[r];
      if (advanced) advanced->push_back({tables_.robot_id(r), prefixes[r]});
    }
  }
  if (!rotated.ok()) {
    // The current segment stays in use (it only grows past segment_bytes); the next flush tries
    // again. A snapshot needs the new segment, so it fails.
    ++rotation_failures_;
    return Status(rotated.code(), "starting the next WAL segment failed: " + rotated.message());
  }
  return Status::Ok();
}

Status FingerprintStore::SyncAndNotify() {
  std::lock_guard<std::mutex> sync_lock(sync_mu_);
  std::vector<RobotWatermark> advanced;
  const Status s = FlushLocked(/*rotate_after=*/false, nullptr, &advanced, nullptr);
  if (!advanced.empty() && options_.on_durable) options_.on_durable(advanced);
  return s;
}

Status FingerprintStore::Sync() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    TAGFLEET_RETURN_IF_ERROR(CheckWritable());
  }
  return SyncAndNotify();
}

void FingerprintStore::SyncLoop() {
  using Duration = std::chrono::steady_clock::duration;
  const auto interval =
      std::chrono::duration_cast<Duration>(std::chrono::duration<double>(options_.sync_interval_s));
  const auto retry = std::chrono::duration_cast<Duration>(
      std::chrono::duration<double>(options_.retry_interval_s));
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      const Duration wait = degraded_ ? retry : interval;
      if (wake_.wait_for(lock, wait, [this] { return stop_; })) return;
      if (pending_.empty() && !needs_rewind_) continue;
    }
    // Failures are logged (once per episode) and counted by FlushLocked; the loop retries.
    (void)SyncAndNotify();
  }
}

void FingerprintStore::SnapshotLoop() {
  while (true) {
    {
      std::unique_lock<std::mutex> lock(mu_);
      snapshot_wake_.wait(lock, [this] { return stop_ || snapshot_requested_; });
      if (stop_) return;
    }
    // Its own thread: writing a snapshot takes seconds at fleet scale, and group commits (and
    // so acknowledgements) must not wait for it.
    const Status s = Snapshot();
    if (!s.ok()) spdlog::error("fingerprint store {}: automatic snapshot: {}", dir_, s.ToString());
    std::lock_guard<std::mutex> lock(mu_);
    snapshot_requested_ = false;
  }
}

uint64_t FingerprintStore::DurableWatermark(std::string_view robot) const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<uint32_t> r = tables_.FindRobot(robot);
  return r ? durable_[*r] : 0;
}

std::vector<RobotWatermark> FingerprintStore::DurableWatermarks() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<RobotWatermark> out;
  for (uint32_t r = 0; r < durable_.size(); ++r) out.push_back({tables_.robot_id(r), durable_[r]});
  return out;
}

// --------------------------------------------------------------------------------------------
// Snapshots

Status FingerprintStore::Snapshot() {
  std::lock_guard<std::mutex> snapshot_lock(snapshot_mu_);
  {
    std::lock_guard<std::mutex> lock(mu_);
    TAGFLEET_RETURN_IF_ERROR(CheckWritable());
  }
  uint64_t number = 0;
  SnapshotCut cut;
  {
    std::lock_guard<std::mutex> sync_lock(sync_mu_);
    std::vector<RobotWatermark> advanced;
    const Status s = FlushLocked(/*rotate_after=*/true, &number, &advanced, &cut);
    if (!advanced.empty() && options_.on_durable) options_.on_durable(advanced);
    TAGFLEET_RETURN_IF_ERROR(s);
    record_marker_.Clear();
    record_marker_.mutable_snapshot_marker()->set_snapshot_number(number);
    std::string frame;
    Status m = AppendFrame(record_marker_.SerializeAsString(), frame);
    if (m.ok()) m = wal_.Write(frame);
    if (!m.ok()) {
      // Informational only: cut it off again before the next group goes in.
      std::lock_guard<std::mutex> lock(mu_);
      needs_rewind_ = true;
    }
  }
  const std::string final_path = dir_ + "/" + SnapshotFileName(number);
  const std::string temp_path = dir_ + "/" + TemporaryFileName(SnapshotFileName(number));
  Status s = WriteSnapshotFile(temp_path, number, cut);
  // Read back before it may replace anything: a snapshot that does not load would take the log
  // it covers with it.
  if (s.ok()) s = VerifySnapshot(temp_path, number, cut.extent, options_.file_system);
  if (s.ok()) s = RenameFile(temp_path, final_path, options_.file_system);
  if (s.ok()) s = SyncDirectory(dir_, options_.file_system);
  if (!s.ok()) {
    // The log still holds everything; the store stays usable without this snapshot.
    const Status removed = RemoveFile(temp_path, options_.file_system);
    (void)removed;
    return s.WithContext("writing snapshot " + final_path);
  }
  TAGFLEET_RETURN_IF_ERROR(ApplyRetention(number));
  std::lock_guard<std::mutex> lock(mu_);
  ++snapshots_;
  return Status::Ok();
}

Status FingerprintStore::WriteSnapshotFile(const std::string& path, uint64_t number,
                                           const SnapshotCut& cut) {
  TAGFLEET_ASSIGN_OR_RETURN(
      RecordFileWriter w,
      RecordFileWriter::Create(path, FileHeader{kFormatVersion, FileKind::kSnapshot, number},
                               /*sync_now=*/false, options_.file_system));
  std::string payload;
  EncodeSnapshotBegin(number, cut.num_antennas, /*postings_included=*/true, &payload);
  TAGFLEET_RETURN_IF_ERROR(w.AppendRecord(payload));
  // The tables only grow, so the first `cut` entries of each stay as they were at the cut while
  // writers append behind them; encoding takes the lock per chunk so puts wait at most one chunk.
  const uint64_t max_bytes = options_.snapshot_chunk_bytes;
  auto chunks = [&](uint64_t count, auto encode) -> Status {
    for (uint64_t begin = 0; begin < count;) {
      {
        std::lock_guard<std::mutex> lock(mu_);
        begin = encode(tables_, begin, count, max_bytes, &payload);
      }
      TAGFLEET_RETURN_IF_ERROR(w.AppendRecord(payload));
    }
    return Status::Ok();
  };
  for (uint64_t r = 0; r < cut.extent.robots; ++r) {
    {
      std::lock_guard<std::mutex> lock(mu_);
      EncodeRobot(tables_, static_cast<uint32_t>(r), &payload);
    }
    TAGFLEET_RETURN_IF_ERROR(w.AppendRecord(payload));
  }
  TAGFLEET_RETURN_IF_ERROR(chunks(cut.extent.tags, EncodeTagChunk));
  TAGFLEET_RETURN_IF_ERROR(chunks(cut.extent.inquiries, EncodeInquiryChunk));
  TAGFLEET_RETURN_IF_ERROR(chunks(cut.extent.odometry, EncodeOdometryChunk));
  TAGFLEET_RETURN_IF_ERROR(chunks(cut.extent.combined, EncodeCombinedChunk));
  for (uint32_t index = 0; index < 2; ++index) {
    const auto& per_antenna = cut.postings.lists[index];
    for (size_t a = 0; a < per_antenna.size(); ++a) {
      // The list tables may run past the dictionary (they grow ahead); those lists are empty.
      const auto tags =
          static_cast<slam::TagIndex>(std::min<uint64_t>(per_antenna[a].size(), cut.extent.tags));
      PostingCursor cursor;
      while (cursor.tag < tags) {
        {
          std::lock_guard<std::mutex> lock(mu_);
          EncodePostingChunk(tables_, index, a, tags, per_antenna[a], max_bytes, &cursor, &payload);
        }
        TAGFLEET_RETURN_IF_ERROR(w.AppendRecord(payload));
      }
    }
  }
  EncodeSnapshotEnd(cut.extent, &payload);
  TAGFLEET_RETURN_IF_ERROR(w.AppendRecord(payload));
  TAGFLEET_RETURN_IF_ERROR(w.Sync());
  return w.Close();
}

Status FingerprintStore::ApplyRetention(uint64_t newest_snapshot) {
  TAGFLEET_ASSIGN_OR_RETURN(std::vector<std::string> names, ListFiles(dir_));
  // The snapshot before the newest, with the segments after it, is what recovery falls back to
  // if the newest does not load; everything older is covered twice and goes.
  uint64_t previous = 0;
  for (const std::string& name : names) {
    const DbFileName f = ParseDbFileName(name);
    if (f.type == DbFileType::kSnapshot && f.number < newest_snapshot) {
      previous = std::max(previous, f.number);
    }
  }
  bool removed = false;
  for (const std::string& name : names) {
    const DbFileName f = ParseDbFileName(name);
    if ((f.type == DbFileType::kWalSegment || f.type == DbFileType::kSnapshot) &&
        f.number < previous) {
      TAGFLEET_RETURN_IF_ERROR(RemoveFile(dir_ + "/" + name, options_.file_system));
      removed = true;
    }
  }
  if (removed) TAGFLEET_RETURN_IF_ERROR(SyncDirectory(dir_, options_.file_system));
  return Status::Ok();
}

// --------------------------------------------------------------------------------------------
// Queries and reads

StatusOr<std::vector<QueryMatch>> FingerprintStore::Query(const QueryRequest& request) {
  std::lock_guard<std::mutex> lock(mu_);
  return search_.Query(tables_, request);
}

StatusOr<std::vector<QueryMatch>> FingerprintStore::BruteForceQuery(
    const QueryRequest& request) const {
  std::lock_guard<std::mutex> lock(mu_);
  return db::BruteForceQuery(tables_, request);
}

QueryStats FingerprintStore::last_query_stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return search_.last_stats();
}

std::vector<std::string> FingerprintStore::Robots() const {
  std::lock_guard<std::mutex> lock(mu_);
  std::vector<std::string> out;
  for (uint32_t r = 0; r < tables_.num_robots(); ++r) out.push_back(tables_.robot_id(r));
  return out;
}

slam::TagDictionary FingerprintStore::Tags() const {
  std::lock_guard<std::mutex> lock(mu_);
  return tables_.tags();
}

size_t FingerprintStore::num_antennas() const {
  std::lock_guard<std::mutex> lock(mu_);
  return tables_.num_antennas();
}

void FingerprintStore::VisitInquiries(
    std::string_view robot,
    const std::function<void(uint64_t seq, const slam::Inquiry&)>& fn) const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<uint32_t> r = tables_.FindRobot(robot);
  if (!r) return;
  slam::Inquiry inquiry;
  inquiry.robot = std::string(robot);
  for (uint32_t id : tables_.inquiries_of(*r)) {
    inquiry.stamp_s = tables_.inquiry(id).stamp_s;
    tables_.DecodeInquiry(id, inquiry.fingerprint);
    fn(tables_.inquiry(id).seq, inquiry);
  }
}

void FingerprintStore::VisitOdometry(
    std::string_view robot,
    const std::function<void(uint64_t seq, const slam::OdometrySample&)>& fn) const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<uint32_t> r = tables_.FindRobot(robot);
  if (!r) return;
  slam::OdometrySample sample;
  sample.robot = std::string(robot);
  for (uint32_t id : tables_.odometry_of(*r)) {
    const OdometryEntry& e = tables_.odometry(id);
    sample.stamp_s = e.stamp_s;
    sample.pose = slam::Pose2(e.x_m, e.y_m, e.theta_rad);
    fn(e.seq, sample);
  }
}

void FingerprintStore::VisitCombined(
    std::string_view robot,
    const std::function<void(const slam::CombinedFingerprint&, std::span<const uint64_t>)>& fn)
    const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<uint32_t> r = tables_.FindRobot(robot);
  if (!r) return;
  slam::CombinedFingerprint c;
  std::vector<uint32_t> ids;
  std::vector<uint64_t> seqs;
  for (uint32_t id : tables_.combined_of(*r)) {
    tables_.DecodeCombined(id, c);
    tables_.DecodeWindow(id, ids);
    seqs.resize(ids.size());
    for (size_t i = 0; i < ids.size(); ++i) seqs[i] = tables_.inquiry(ids[i]).seq;
    fn(c, seqs);
  }
}

std::optional<slam::Inquiry> FingerprintStore::GetInquiry(std::string_view robot,
                                                          uint64_t seq) const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<uint32_t> r = tables_.FindRobot(robot);
  if (!r) return std::nullopt;
  const std::optional<uint32_t> id = tables_.FindInquiry(*r, seq);
  if (!id) return std::nullopt;
  slam::Inquiry inquiry;
  inquiry.robot = std::string(robot);
  inquiry.stamp_s = tables_.inquiry(*id).stamp_s;
  tables_.DecodeInquiry(*id, inquiry.fingerprint);
  return inquiry;
}

std::optional<slam::CombinedFingerprint> FingerprintStore::GetCombined(std::string_view robot,
                                                                       uint64_t newest_seq) const {
  std::lock_guard<std::mutex> lock(mu_);
  const std::optional<uint32_t> r = tables_.FindRobot(robot);
  if (!r) return std::nullopt;
  const std::optional<uint32_t> id = tables_.FindCombined(*r, newest_seq);
  if (!id) return std::nullopt;
  slam::CombinedFingerprint c;
  tables_.DecodeCombined(*id, c);
  return c;
}

StoreHealth FingerprintStore::Health() const {
  std::lock_guard<std::mutex> lock(mu_);
  return StoreHealth{degraded_, write_failures_, pending_.size()};
}

StoreStats FingerprintStore::Stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  StoreStats s;
  s.robots = tables_.num_robots();
  s.tags = tables_.tags().size();
  s.inquiries = tables_.num_inquiries();
  s.odometry = tables_.num_odometry();
  s.combined = tables_.num_combined();
  s.memory = tables_.Memory();
  s.query_scratch_bytes = search_.MemoryBytes();
  s.syncs = syncs_;
  s.wal_bytes_written = wal_bytes_written_;
  s.current_segment = current_segment_;
  s.snapshots = snapshots_;
  s.degraded = degraded_;
  s.write_failures = write_failures_;
  s.rotation_failures = rotation_failures_;
  s.pending_bytes = pending_.size();
  s.last_write_error = last_write_error_.ok() ? "" : last_write_error_.message();
  return s;
}

}  // namespace tagfleet::db
