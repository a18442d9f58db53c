// Writes seed inputs for the record fuzzers from a small real store: its WAL segment and its
// snapshot, each as framed payloads (record_stream_input.h) and raw ('R' + file bytes).
// Usage: db_seed_writer WAL_CORPUS_DIR SNAPSHOT_CORPUS_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/record_file_reader.h"
#include "fingerprint_db/testing/deterministic_records.h"
#include "fingerprint_db/testing/temp_dir.h"
#include "fuzz/record_stream_input.h"

namespace {

using namespace tagfleet;

bool Write(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << bytes;
  return static_cast<bool>(out);
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

StatusOr<std::vector<std::string>> Payloads(const std::string& path, db::FileKind kind) {
  std::vector<std::string> payloads;
  StatusOr<db::RecordFileScan> scan =
      db::ScanRecordFile(path, kind, false, [&](std::string_view p, uint64_t) {
        payloads.emplace_back(p);
        return Status::Ok();
      });
  if (!scan.ok()) return scan.status();
  return payloads;
}

Status Run(const std::string& wal_dir, const std::string& snapshot_dir) {
  db::testing::TempDir tmp;
  db::StoreOptions options;
  options.sync_interval_s = 0.0;
  options.auto_snapshot_wal_bytes = 0;
  StatusOr<std::unique_ptr<db::FingerprintStore>> store =
      db::FingerprintStore::Open(tmp.path(), options);
  if (!store.ok()) return store.status();
  constexpr uint32_t kTags = 12;
  for (uint32_t t = 0; t < kTags; ++t) {
    if (StatusOr<slam::TagIndex> i = (*store)->InternTag(db::testing::EpcFor(t)); !i.ok()) {
      return i.status();
    }
  }
  for (const std::string robot : {"r1", "r2"}) {
    for (uint64_t seq = 1; seq <= 8; ++seq) {
      if (db::testing::IsInquirySeq(seq)) {
        auto put = (*store)->PutInquiry(seq, db::testing::InquiryFor(robot, seq, kTags));
        if (!put.ok()) return put.status();
      } else {
        auto put = (*store)->PutOdometry(seq, db::testing::OdometryFor(robot, seq));
        if (!put.ok()) return put.status();
      }
      if (db::testing::ClosesWindow(seq)) {
        auto put = (*store)->PutCombined(robot, db::testing::CombinedFor(robot, seq, kTags));
        if (!put.ok()) return put.status();
      }
    }
  }
  TAGFLEET_RETURN_IF_ERROR((*store)->Sync());
  const std::string wal_path = tmp.Sub(db::WalSegmentFileName(1));
  const std::string wal_bytes = ReadAll(wal_path);
  StatusOr<std::vector<std::string>> wal = Payloads(wal_path, db::FileKind::kWalSegment);
  if (!wal.ok()) return wal.status();
  TAGFLEET_RETURN_IF_ERROR((*store)->Snapshot());
  TAGFLEET_RETURN_IF_ERROR((*store)->Close());
  std::string snapshot_path;
  for (const auto& entry : std::filesystem::directory_iterator(tmp.path())) {
    if (db::ParseDbFileName(entry.path().filename().string()).type == db::DbFileType::kSnapshot) {
      snapshot_path = entry.path().string();
    }
  }
  if (snapshot_path.empty()) return InternalError("the store wrote no snapshot");
  StatusOr<std::vector<std::string>> snapshot = Payloads(snapshot_path, db::FileKind::kSnapshot);
  if (!snapshot.ok()) return snapshot.status();
  if (!Write(wal_dir + "/store_records", fuzz::JoinPayloads(*wal)) ||
      !Write(wal_dir + "/store_segment_raw", "R" + wal_bytes) ||
      !Write(snapshot_dir + "/store_records", fuzz::JoinPayloads(*snapshot)) ||
      !Write(snapshot_dir + "/store_snapshot_raw", "R" + ReadAll(snapshot_path))) {
    return UnavailableError("cannot write the seeds");
  }
  return Status::Ok();
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: db_seed_writer WAL_CORPUS_DIR SNAPSHOT_CORPUS_DIR\n";
    return 2;
  }
  const Status status = Run(argv[1], argv[2]);
  if (!status.ok()) {
    std::cerr << status.ToString() << "\n";
    return 1;
  }
  return 0;
}
