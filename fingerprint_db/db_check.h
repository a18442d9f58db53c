#ifndef TAGFLEET_FINGERPRINT_DB_DB_CHECK_H_
#define TAGFLEET_FINGERPRINT_DB_DB_CHECK_H_

#include <cstdint>
#include <string>
#include <vector>

#include "common/status.h"
#include "fingerprint_db/fingerprint_store.h"

// Offline inspection and repair of a database directory (`tagfleet db`, docs/fingerprint-db.md,
// "Checking, repairing and backing up").
namespace tagfleet::db {

// One file of the directory, read through on its own.
struct DbFileReport {
  std::string name;
  std::string kind;  // "snapshot", "wal segment", "unfinished snapshot", "unreadable snapshot", ...
  uint64_t bytes = 0;
  uint64_t records = 0;
  // Empty if the file is intact. A torn tail of the newest segment is a note, not damage: it is a
  // write that never completed, so nothing in it was acknowledged.
  std::string problem;
  std::string note;
};

struct DbCheckReport {
  std::vector<DbFileReport> files;
  // Whether the store opens, and if not, why: then acknowledged data cannot be recovered by
  // opening (or by `repair`).
  bool opens = false;
  std::string open_error;
  // What an open reads and would change (its warnings), and what it then holds.
  RecoveryReport recovery;
  StoreStats stats;
  std::vector<RobotWatermark> watermarks;

  // Files with a problem, plus one if the store does not open.
  size_t problems() const;
};

// Reads every file of `dir` and opens the store read-only, changing nothing. Works on a live store
// (the newest segment may then end in a write under way). Fails only if `dir` cannot be listed.
[[nodiscard]] StatusOr<DbCheckReport> CheckDatabase(const std::string& dir);

// Makes `dir` open cleanly without losing anything acknowledged, if it can: what an open does
// (unfinished snapshots removed, an unreadable newest snapshot set aside for the previous one and
// the log after it, a torn tail cut, files covered twice deleted), and damaged files that recovery
// no longer needs (segments and snapshots older than the snapshot in use) set aside as
// *.unreadable. Needs the directory's lock (no store may have it open). Returns the check after
// the repair; FailedPrecondition with the check's reason if the store cannot be opened at all.
struct RepairOptions {
  // Also cut a damaged last record of the newest segment that was written completely (it may
  // have been acknowledged: the operator accepts losing it).
  bool drop_damaged_tail = false;
};
[[nodiscard]] StatusOr<DbCheckReport> RepairDatabase(const std::string& dir,
                                                     const RepairOptions& options = {});

// Copies the store in `dir` into the new directory `dest` so that `dest` opens with everything
// that was durable when the copy finished, also while a live store writes to `dir`: sealed
// segments and snapshots never change, so only the newest segment is re-read until a pass sees
// no rotation. `dest` is checked afterwards; the returned report is that check.
[[nodiscard]] StatusOr<DbCheckReport> BackupDatabase(const std::string& dir,
                                                     const std::string& dest);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_DB_CHECK_H_
