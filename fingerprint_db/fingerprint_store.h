#ifndef TAGFLEET_FINGERPRINT_DB_FINGERPRINT_STORE_H_
#define TAGFLEET_FINGERPRINT_DB_FINGERPRINT_STORE_H_

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/candidate_search.h"
#include "fingerprint_db/fingerprint_tables.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_apply.h"
#include "fingerprint_db/snapshot.h"
#include "fingerprint_db/wal_writer.h"
#include "proto/fingerprint_db.pb.h"
#include "slam/core/epc.h"
#include "slam/core/fingerprint.h"
#include "slam/core/odometry.h"
#include "slam/core/tag_dictionary.h"
#include "slam/similarity/combined_fingerprint.h"

namespace tagfleet::db {

// A robot's durable watermark: every message of the robot with seq in 1..seq is on stable storage.
struct RobotWatermark {
  std::string robot;
  uint64_t seq = 0;
  bool operator==(const RobotWatermark&) const = default;
};

struct StoreOptions {
  // Group commit: a background thread writes and fdatasyncs the pending records every this many
  // seconds (measured from the end of the previous sync). 0 runs no thread; records then become
  // durable in Sync(), Snapshot(), Close() or when max_pending_bytes is reached.
  double sync_interval_s = 0.010;
  // After a sync leaves the current segment at least this large, the next segment is started.
  uint64_t segment_bytes = uint64_t{64} << 20;
  // A put that finds this many bytes waiting syncs them itself before returning, which bounds
  // memory and makes writers wait when the disk falls behind.
  uint64_t max_pending_bytes = uint64_t{64} << 20;
  // Once this much WAL has been written since the last snapshot, a background thread takes one,
  // so that recovery replays at most about this much log. 0: only explicit Snapshot() calls.
  uint64_t auto_snapshot_wal_bytes = uint64_t{256} << 20;
  // While the log cannot be written (full disk, I/O error) the sync thread retries this often
  // (seconds).
  double retry_interval_s = 0.2;
  // Recovery cuts a damaged last record of the newest segment that was written completely
  // (RecordFileScan::tail_written) instead of failing: it may have been acknowledged, so only an
  // operator asks for this (`tagfleet db repair --drop-damaged-tail`).
  bool drop_damaged_tail = false;
  // The system calls on files; nullptr: the kernel's (FileSystem::Posix). Tests inject faults.
  FileSystem* file_system = nullptr;
  // Reads what is stored and changes nothing: no lock (a live store may be writing meanwhile),
  // no files removed, renamed or cut, no new segment; RecoveryReport::warnings says what a
  // writable open would change. Every write fails with FailedPrecondition. For checks and tools.
  bool read_only = false;
  // Largest snapshot record, in bytes (kMinSnapshotChunkBytes..kMaxSnapshotChunkBytes). Larger
  // chunks parse a little faster; smaller ones bound the memory a snapshot's reader and writer
  // hold per record. Tests set it small to exercise chunk and list splitting.
  uint64_t snapshot_chunk_bytes = kDefaultSnapshotChunkBytes;
  // Called after each sync that advanced some watermark, with the robots whose watermark
  // advanced, in sync order, on the syncing thread. Must only record or enqueue: it must not call
  // Sync(), Snapshot() or Close() (those wait for the sync that is calling it).
  std::function<void(const std::vector<RobotWatermark>&)> on_durable;

  // InvalidArgument for a negative interval, a zero size or a chunk size out of range.
  [[nodiscard]] Status Validate() const;
};

enum class PutOutcome {
  kInserted,   // New; logged and visible to reads and queries.
  kDuplicate,  // (robot, seq) was already stored; nothing changed.
};

// What Open found and did.
struct RecoveryReport {
  uint64_t snapshot_number = 0;  // 0: no snapshot loaded.
  uint64_t snapshot_entries = 0;
  size_t segments_replayed = 0;
  uint64_t records_replayed = 0;
  // Records that repeated an already stored key. The store never logs one, so this stays 0.
  uint64_t duplicate_records = 0;
  // Snapshots that did not load, renamed to UnreadableFileName; recovery used an older one (or
  // the whole log) and the segments after it instead.
  bool snapshot_fallback = false;
  std::vector<uint64_t> unreadable_snapshots;
  bool torn_tail_cut = false;
  std::string torn_tail_file;
  uint64_t torn_tail_offset = 0;      // The segment was truncated to this size.
  std::vector<std::string> warnings;  // Also logged with spdlog::warn.
  double seconds = 0.0;
  double index_seconds = 0.0;  // Of `seconds`: building the inverted indexes.
};

// The store's write health, cheap to read often (StoreStats also sums the tables' memory).
struct StoreHealth {
  bool degraded = false;  // As StoreStats::degraded.
  uint64_t write_failures = 0;
  uint64_t pending_bytes = 0;
};

struct StoreStats {
  uint64_t robots = 0;
  uint64_t tags = 0;
  uint64_t inquiries = 0;
  uint64_t odometry = 0;
  uint64_t combined = 0;
  TableMemory memory;
  size_t query_scratch_bytes = 0;
  uint64_t syncs = 0;
  uint64_t wal_bytes_written = 0;  // Since open.
  uint64_t snapshots = 0;          // Taken since open (explicit and automatic).
  uint64_t current_segment = 0;
  // The log could not be written at the last attempt (the node is DEGRADED): puts are kept in
  // memory, unacknowledged, up to max_pending_bytes and refused with Unavailable beyond.
  bool degraded = false;
  uint64_t write_failures = 0;     // Failed group writes or syncs since open.
  uint64_t rotation_failures = 0;  // Failed starts of a new segment since open.
  uint64_t pending_bytes = 0;
  std::string last_write_error;
};

// The mapper's durable, indexed store of every robot's inquiries, odometry and combined
// fingerprints, plus the EPC dictionary (docs/fingerprint-db.md).
//
// Keys: robot id (a string; a dense index inside) and a per-robot seq. Inquiries and odometry are
// the robot's messages and share one seq space, numbered by the robot from 1. Combined
// fingerprints are keyed by (robot, newest_seq) in a space of their own. A put whose key is
// already stored is a no-op reporting kDuplicate, so resending after a reconnect is harmless.
//
// Durability: puts append to a pending group; a sync writes the group to the current WAL segment
// and fdatasyncs it; only then does the robot's watermark advance, to the highest seq W such that
// all of 1..W are durable. Agents resend everything above W, so this contiguous-prefix watermark
// is what the mapper acknowledges.
//
// Thread-safety: every method may be called from any thread. One mutex guards the tables; the
// sync itself (write + fdatasync) runs outside it, so puts and queries continue while it waits
// on the disk. Visitors run under the mutex and must not call back into the store.
class FingerprintStore {
 public:
  // Opens or creates the database in `dir` and recovers it: newest snapshot, then replay of the
  // WAL segments it does not cover. A newest snapshot that does not load is renamed aside and the
  // previous one (or the whole log) with the segments after it is used, with a warning. A torn
  // tail of the newest segment is cut with a warning; any other damage fails with DataLoss naming
  // file and offset; a file of a newer format fails with FailedPrecondition. Takes an exclusive
  // lock on the directory.
  [[nodiscard]] static StatusOr<std::unique_ptr<FingerprintStore>> Open(const std::string& dir,
                                                                        StoreOptions options = {});
  // Syncs what is pending (logging an error if that fails) and closes.
  ~FingerprintStore();
  FingerprintStore(const FingerprintStore&) = delete;
  FingerprintStore& operator=(const FingerprintStore&) = delete;

  // Stops the sync thread, syncs what is pending and closes the log. Later calls fail.
  [[nodiscard]] Status Close();

  // --- Writes: logged in the pending group and visible to reads and queries on return. ---

  // The index of `epc`, interning (and logging) it if new. Fingerprints may use only interned tags.
  [[nodiscard]] StatusOr<slam::TagIndex> InternTag(const slam::Epc& epc);
  // A robot message. InvalidArgument for an empty robot id, seq 0, a non-finite stamp,
  // non-canonical counts, unknown tags or an antenna count other than the store's.
  [[nodiscard]] StatusOr<PutOutcome> PutInquiry(uint64_t seq, const slam::Inquiry& inquiry);
  [[nodiscard]] StatusOr<PutOutcome> PutOdometry(uint64_t seq, const slam::OdometrySample& sample);
  // A combined fingerprint of `robot`. window_seqs are the seqs of its window's inquiries, oldest
  // first (exactly combined.n, from oldest_seq to newest_seq, all stored); empty means every
  // stored inquiry of the robot with seq in [oldest_seq, newest_seq]. Each window inquiry's tags
  // must appear in the sums (they are its sums). Total and squared norm must be those of
  // slam::UpdateSumScalars.
  [[nodiscard]] StatusOr<PutOutcome> PutCombined(std::string_view robot,
                                                 const slam::CombinedFingerprint& combined,
                                                 std::span<const uint64_t> window_seqs = {});

  // Writes and fdatasyncs everything pending; on return every put made before the call is durable
  // and reflected in the watermarks.
  [[nodiscard]] Status Sync();
  // 0 for an unknown robot or before its seq 1 is durable.
  uint64_t DurableWatermark(std::string_view robot) const;
  std::vector<RobotWatermark> DurableWatermarks() const;

  // Writes a snapshot of everything stored, reads it back, and then deletes what it and the
  // previous snapshot both cover (the store keeps the previous snapshot and the segments after
  // it, so that recovery has something to fall back to). Puts and queries continue meanwhile.
  [[nodiscard]] Status Snapshot();

  // --- Queries ---
  [[nodiscard]] StatusOr<std::vector<QueryMatch>> Query(const QueryRequest& request);
  // The same by scanning every stored combined fingerprint; the reference for tests.
  [[nodiscard]] StatusOr<std::vector<QueryMatch>> BruteForceQuery(
      const QueryRequest& request) const;
  QueryStats last_query_stats() const;

  // --- Reads (what the pipeline replays on restart) ---
  std::vector<std::string> Robots() const;  // In registration order.
  slam::TagDictionary Tags() const;
  size_t num_antennas() const;
  // One robot's entries in increasing seq order. Unknown robots visit nothing.
  void VisitInquiries(std::string_view robot,
                      const std::function<void(uint64_t seq, const slam::Inquiry&)>& fn) const;
  void VisitOdometry(
      std::string_view robot,
      const std::function<void(uint64_t seq, const slam::OdometrySample&)>& fn) const;
  void VisitCombined(std::string_view robot,
                     const std::function<void(const slam::CombinedFingerprint&,
                                              std::span<const uint64_t> window_seqs)>& fn) const;
  std::optional<slam::Inquiry> GetInquiry(std::string_view robot, uint64_t seq) const;
  std::optional<slam::CombinedFingerprint> GetCombined(std::string_view robot,
                                                       uint64_t newest_seq) const;

  const RecoveryReport& recovery_report() const { return report_; }
  StoreStats Stats() const;
  StoreHealth Health() const;
  const std::string& dir() const { return dir_; }

 private:
  FingerprintStore(std::string dir, StoreOptions options);

  Status Recover();
  Status CheckWritable() const;  // mu_ held.
  // The robot's index, registering (and logging) it if new. mu_ held.
  uint32_t RobotIndexLocked(std::string_view robot);
  // Frames it into pending_; InvalidArgument (pending_ unchanged) for a record over the limit.
  // mu_ held.
  [[nodiscard]] Status AppendRecordLocked(const Record& record);
  // Moves pending records into the log and syncs. With `rotate_after`, also starts the next
  // segment and reports its number. sync_mu_ held.
  // What a snapshot covers: the table sizes when its segment was closed.
  struct SnapshotCut {
    SnapshotExtent extent;
    uint32_t num_antennas = 0;
    PostingCut postings;
  };
  Status FlushLocked(bool rotate_after, uint64_t* new_segment,
                     std::vector<RobotWatermark>* advanced, SnapshotCut* cut);
  Status SyncAndNotify();
  StatusOr<PutOutcome> FinishPut(std::unique_lock<std::mutex>& lock);
  void SyncLoop();
  void SnapshotLoop();
  Status WriteSnapshotFile(const std::string& path, uint64_t number, const SnapshotCut& cut);
  // Deletes what two snapshots cover: the snapshots older than the one before
  // `newest_snapshot`, and the WAL segments below that one.
  Status ApplyRetention(uint64_t newest_snapshot);

  const std::string dir_;
  const StoreOptions options_;
  DirectoryLock lock_;

  mutable std::mutex mu_;  // Guards everything below up to sync_mu_.
  FingerprintTables tables_;
  CandidateSearch search_;
  std::string pending_;            // Framed records not yet handed to the log.
  std::vector<uint64_t> durable_;  // Watermark per robot index.
  // After a failed write or sync: the log is cut back to its synced length and the group written
  // again, every retry_interval_s, until it succeeds.
  bool degraded_ = false;
  bool needs_rewind_ = false;
  uint64_t write_failures_ = 0;
  uint64_t rotation_failures_ = 0;
  Status last_write_error_;
  bool closed_ = false;
  bool stop_ = false;
  std::condition_variable wake_;
  // Encoding scratch, one record per kind: Record::Clear() would free the oneof's message (and
  // its repeated fields' capacity) on every put, clearing only the inner message keeps it.
  Record robot_record_, tag_record_, inquiry_record_, odometry_record_, combined_record_;
  std::string payload_;
  WindowTagChecker window_checker_;
  std::vector<uint32_t> window_ids_;
  std::vector<uint64_t> window_seqs_;
  uint64_t syncs_ = 0;
  uint64_t wal_bytes_written_ = 0;
  uint64_t current_segment_ = 0;
  uint64_t wal_bytes_since_snapshot_ = 0;
  uint64_t snapshots_ = 0;
  bool snapshot_requested_ = false;
  std::condition_variable snapshot_wake_;

  std::mutex sync_mu_;  // Guards wal_ and orders syncs.
  WalWriter wal_;
  std::string writing_;  // The group being written.

  std::mutex snapshot_mu_;  // One snapshot at a time.
  Record record_marker_;    // Guarded by sync_mu_.

  RecoveryReport report_;
  std::thread sync_thread_;
  std::thread snapshot_thread_;
};

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_FINGERPRINT_STORE_H_
