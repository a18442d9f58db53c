#ifndef TAGFLEET_FINGERPRINT_DB_DB_FILES_H_
#define TAGFLEET_FINGERPRINT_DB_DB_FILES_H_

#include <cstdint>
#include <string>
#include <string_view>

// Names of the files in a database directory:
//   wal-<16-digit number>.log        WAL segments, numbered 1, 2, ... without gaps
//   snapshot-<16-digit number>.snap  snapshot covering every segment below <number>
//   *.tmp                            a snapshot being written; removed on open
//   *.unreadable                     a snapshot that did not load, set aside by recovery
//   LOCK                             flock'ed by the open store
namespace tagfleet::db {

enum class DbFileType { kWalSegment, kSnapshot, kTemporary, kUnreadable, kLock, kOther };

struct DbFileName {
  DbFileType type = DbFileType::kOther;
  uint64_t number = 0;
};

std::string WalSegmentFileName(uint64_t number);
std::string SnapshotFileName(uint64_t number);
std::string TemporaryFileName(std::string_view final_name);
std::string UnreadableFileName(std::string_view final_name);
DbFileName ParseDbFileName(std::string_view name);

}  // namespace tagfleet::db

#endif  // TAGFLEET_FINGERPRINT_DB_DB_FILES_H_
