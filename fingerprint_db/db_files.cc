#include "fingerprint_db/db_files.h"

#include <cstdio>

namespace tagfleet::db {
namespace {

constexpr std::string_view kWalPrefix = "wal-";
constexpr std::string_view kWalSuffix = ".log";
constexpr std::string_view kSnapshotPrefix = "snapshot-";
constexpr std::string_view kSnapshotSuffix = ".snap";
constexpr std::string_view kTempSuffix = ".tmp";
constexpr std::string_view kUnreadableSuffix = ".unreadable";
constexpr size_t kDigits = 16;

std::string Numbered(std::string_view prefix, uint64_t number, std::string_view suffix) {
  char digits[32];
  std::snprintf(digits, sizeof(digits), "%016llu", static_cast<unsigned long long>(number));
  return std::string(prefix) + digits + std::string(suffix);
}

bool ParseNumbered(std::string_view name, std::string_view prefix, std::string_view suffix,
                   uint64_t* number) {
  if (name.size() != prefix.size() + kDigits + suffix.size()) return false;
  if (!name.starts_with(prefix) || !name.ends_with(suffix)) return false;
  uint64_t n = 0;
  for (char c : name.substr(prefix.size(), kDigits)) {
    if (c < '0' || c > '9') return false;
    n = n * 10 + static_cast<uint64_t>(c - '0');
  }
  *number = n;
  return true;
}

}  // namespace

std::string WalSegmentFileName(uint64_t number) { return Numbered(kWalPrefix, number, kWalSuffix); }

std::string SnapshotFileName(uint64_t number) {
  return Numbered(kSnapshotPrefix, number, kSnapshotSuffix);
}

std::string TemporaryFileName(std::string_view final_name) {
  return std::string(final_name) + std::string(kTempSuffix);
}

std::string UnreadableFileName(std::string_view final_name) {
  return std::string(final_name) + std::string(kUnreadableSuffix);
}

DbFileName ParseDbFileName(std::string_view name) {
  DbFileName f;
  if (ParseNumbered(name, kWalPrefix, kWalSuffix, &f.number)) {
    f.type = DbFileType::kWalSegment;
  } else if (ParseNumbered(name, kSnapshotPrefix, kSnapshotSuffix, &f.number)) {
    f.type = DbFileType::kSnapshot;
  } else if (name.ends_with(kTempSuffix)) {
    f.type = DbFileType::kTemporary;
  } else if (name.ends_with(kUnreadableSuffix)) {
    f.type = DbFileType::kUnreadable;
  } else if (name == "LOCK") {
    f.type = DbFileType::kLock;
  }
  return f;
}

}  // namespace tagfleet::db
