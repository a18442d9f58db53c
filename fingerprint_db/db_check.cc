#include "fingerprint_db/db_check.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_file_reader.h"
#include "fingerprint_db/snapshot.h"
#include "proto/fingerprint_db.pb.h"

namespace tagfleet::db {
namespace {

bool BelongsInWal(const Record& r) {
  switch (r.kind_case()) {
    case Record::kRobotRegistered:
    case Record::kTagInterned:
    case Record::kInquiry:
    case Record::kOdometry:
    case Record::kCombined:
    case Record::kSnapshotMarker:
      return true;
    default:
      return false;
  }
}

uint64_t NewestSegment(const std::vector<std::string>& names) {
  uint64_t newest = 0;
  for (const std::string& name : names) {
    const DbFileName f = ParseDbFileName(name);
    if (f.type == DbFileType::kWalSegment) newest = std::max(newest, f.number);
  }
  return newest;
}

DbFileReport CheckSegment(const std::string& dir, const std::string& name, uint64_t number,
                          bool newest) {
  DbFileReport f;
  f.name = name;
  f.kind = "wal segment";
  const std::string path = dir + "/" + name;
  StatusOr<uint64_t> size = FileSize(path);
  if (!size.ok()) {
    f.problem = size.status().message();
    return f;
  }
  f.bytes = *size;
  if (f.bytes < kFileHeaderBytes && newest) {
    f.note = "shorter than a header: a crash during segment creation (removed on open)";
    return f;
  }
  Record record;
  StatusOr<RecordFileScan> scan = ScanRecordFile(
      path, FileKind::kWalSegment, newest, [&](std::string_view payload, uint64_t) -> Status {
        if (!record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
          return DataLossError("record does not parse as tagfleet.db.Record");
        }
        if (!BelongsInWal(record)) {
          return DataLossError("record kind " + std::to_string(record.kind_case()) +
                               " does not belong in a write-ahead log segment");
        }
        return Status::Ok();
      });
  if (!scan.ok()) {
    f.problem = scan.status().message();
    return f;
  }
  f.records = scan->records;
  if (scan->header.file_number != number) {
    f.problem = path + ": header names segment " + std::to_string(scan->header.file_number);
  } else if (scan->torn_tail) {
    f.note = "ends in a write that never completed: " + scan->torn_reason + ", " +
             std::to_string(scan->file_bytes - scan->valid_end) + " bytes (cut on open)";
  }
  return f;
}

DbFileReport CheckSnapshot(const std::string& dir, const std::string& name, uint64_t number) {
  DbFileReport f;
  f.name = name;
  f.kind = "snapshot";
  const std::string path = dir + "/" + name;
  if (StatusOr<uint64_t> size = FileSize(path); size.ok()) f.bytes = *size;
  const Status s = VerifySnapshot(path, number, std::nullopt, FileSystem::Posix(), &f.records);
  if (!s.ok()) f.problem = s.message();
  return f;
}

// The directory's files, each checked on its own, in name order.
StatusOr<std::vector<DbFileReport>> CheckFiles(const std::string& dir) {
  TAGFLEET_ASSIGN_OR_RETURN(std::vector<std::string> names, ListFiles(dir));
  const uint64_t newest_segment = NewestSegment(names);
  // The retention rule (FingerprintStore::ApplyRetention): below the snapshot before the newest,
  // everything is covered twice.
  std::vector<uint64_t> snapshots;
  for (const std::string& name : names) {
    const DbFileName f = ParseDbFileName(name);
    if (f.type == DbFileType::kSnapshot) snapshots.push_back(f.number);
  }
  std::sort(snapshots.begin(), snapshots.end());
  const uint64_t kept_from = snapshots.size() >= 2 ? snapshots[snapshots.size() - 2] : 0;
  std::vector<DbFileReport> out;
  for (const std::string& name : names) {
    const DbFileName f = ParseDbFileName(name);
    switch (f.type) {
      case DbFileType::kWalSegment:
        out.push_back(CheckSegment(dir, name, f.number, f.number == newest_segment));
        break;
      case DbFileType::kSnapshot:
        out.push_back(CheckSnapshot(dir, name, f.number));
        break;
      case DbFileType::kTemporary:
        out.push_back({name, "unfinished snapshot", 0, 0, "",
                       "left by a crash while a snapshot was written (removed on open)"});
        break;
      case DbFileType::kUnreadable:
        out.push_back({name, "unreadable snapshot", 0, 0, "",
                       "set aside by an earlier recovery; not used, safe to inspect or delete"});
        break;
      case DbFileType::kLock:
        break;
      case DbFileType::kOther:
        out.push_back({name, "other", 0, 0, "", "not a database file; ignored"});
        break;
    }
    const bool covered = (f.type == DbFileType::kWalSegment || f.type == DbFileType::kSnapshot) &&
                         f.number < kept_from;
    if (covered && !out.empty() && out.back().name == name && out.back().note.empty()) {
      out.back().note = "covered by two newer snapshots (deleted on open)";
    }
    if (StatusOr<uint64_t> size = FileSize(dir + "/" + name);
        size.ok() && !out.empty() && out.back().name == name) {
      out.back().bytes = *size;
    }
  }
  return out;
}

Status CopyFile(const std::string& from, const std::string& to) {
  std::ifstream in(from, std::ios::binary);
  if (!in) return NotFoundError(from + ": cannot be opened for reading");
  if (std::filesystem::exists(to)) TAGFLEET_RETURN_IF_ERROR(RemoveFile(to));
  TAGFLEET_ASSIGN_OR_RETURN(FileHandle out, FileHandle::CreateNew(to));
  std::string buffer(size_t{1} << 20, '\0');
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    const auto n = static_cast<size_t>(in.gcount());
    if (n > 0) TAGFLEET_RETURN_IF_ERROR(out.Append(std::string_view(buffer.data(), n)));
  }
  if (in.bad()) return DataLossError(from + ": read error while copying");
  TAGFLEET_RETURN_IF_ERROR(out.Sync());
  return out.Close();
}

}  // namespace

size_t DbCheckReport::problems() const {
  size_t n = opens ? 0 : 1;
  for (const DbFileReport& f : files) n += f.problem.empty() ? 0 : 1;
  return n;
}

StatusOr<DbCheckReport> CheckDatabase(const std::string& dir) {
  if (!std::filesystem::is_directory(dir)) return NotFoundError(dir + ": no such directory");
  DbCheckReport report;
  TAGFLEET_ASSIGN_OR_RETURN(report.files, CheckFiles(dir));
  StoreOptions options;
  options.read_only = true;
  StatusOr<std::unique_ptr<FingerprintStore>> store = FingerprintStore::Open(dir, options);
  if (!store.ok()) {
    report.open_error = store.status().ToString();
    return report;
  }
  report.opens = true;
  report.recovery = (*store)->recovery_report();
  report.stats = (*store)->Stats();
  report.watermarks = (*store)->DurableWatermarks();
  return report;
}

StatusOr<DbCheckReport> RepairDatabase(const std::string& dir, const RepairOptions& repair) {
  TAGFLEET_ASSIGN_OR_RETURN(DbCheckReport before, CheckDatabase(dir));
  StoreOptions options;
  options.sync_interval_s = 0.0;
  options.auto_snapshot_wal_bytes = 0;
  options.drop_damaged_tail = repair.drop_damaged_tail;
  if (!before.opens && repair.drop_damaged_tail) {
    StoreOptions probe = options;
    probe.read_only = true;
    before.opens = FingerprintStore::Open(dir, probe).ok();
  }
  if (!before.opens) {
    return FailedPreconditionError("cannot repair " + dir +
                                   " without losing acknowledged data: " + before.open_error);
  }
  uint64_t in_use = 0;
  {
    TAGFLEET_ASSIGN_OR_RETURN(std::unique_ptr<FingerprintStore> store,
                              FingerprintStore::Open(dir, options));
    in_use = store->recovery_report().snapshot_number;
    // Damaged files below the snapshot in use are no fallback any more: set them aside.
    for (const DbFileReport& f : before.files) {
      const DbFileName name = ParseDbFileName(f.name);
      const bool below = (name.type == DbFileType::kWalSegment && name.number < in_use) ||
                         (name.type == DbFileType::kSnapshot && name.number < in_use);
      if (!f.problem.empty() && below && std::filesystem::exists(dir + "/" + f.name)) {
        TAGFLEET_RETURN_IF_ERROR(
            RenameFile(dir + "/" + f.name, dir + "/" + UnreadableFileName(f.name)));
      }
    }
    TAGFLEET_RETURN_IF_ERROR(SyncDirectory(dir));
    TAGFLEET_RETURN_IF_ERROR(store->Close());
  }
  TAGFLEET_ASSIGN_OR_RETURN(DbCheckReport after, CheckDatabase(dir));
  // What the writable open changed is what the read-only open before had announced.
  after.recovery.warnings = before.recovery.warnings;
  return after;
}

StatusOr<DbCheckReport> BackupDatabase(const std::string& dir, const std::string& dest) {
  if (!std::filesystem::is_directory(dir)) return NotFoundError(dir + ": no such directory");
  if (std::filesystem::exists(dest)) {
    return FailedPreconditionError(dest + ": exists; a backup goes into a new directory");
  }
  TAGFLEET_RETURN_IF_ERROR(CreateDirectories(dest));
  std::set<std::string> sealed;  // Copied and never to change again.
  constexpr int kMaxPasses = 100;
  for (int pass = 0; pass < kMaxPasses; ++pass) {
    TAGFLEET_ASSIGN_OR_RETURN(std::vector<std::string> names, ListFiles(dir));
    const uint64_t newest = NewestSegment(names);
    bool vanished = false;
    for (const std::string& name : names) {
      const DbFileName f = ParseDbFileName(name);
      const bool db_file = f.type == DbFileType::kWalSegment || f.type == DbFileType::kSnapshot;
      if (!db_file || sealed.count(name)) continue;
      const Status s = CopyFile(dir + "/" + name, dest + "/" + name);
      if (!s.ok()) {
        // Retention deleted it meanwhile: what covers it is copied in this or the next pass.
        if (!std::filesystem::exists(dir + "/" + name)) {
          vanished = true;
          continue;
        }
        return s;
      }
      if (!(f.type == DbFileType::kWalSegment && f.number == newest)) sealed.insert(name);
    }
    // The copy of the newest segment is complete up to some write if no later segment appeared.
    TAGFLEET_ASSIGN_OR_RETURN(std::vector<std::string> again, ListFiles(dir));
    if (!vanished && NewestSegment(again) == newest) {
      TAGFLEET_RETURN_IF_ERROR(SyncDirectory(dest));
      return CheckDatabase(dest);
    }
  }
  return UnavailableError("the store in " + dir + " rotated its log during each of " +
                          std::to_string(kMaxPasses) + " copy passes; try again");
}

}  // namespace tagfleet::db
