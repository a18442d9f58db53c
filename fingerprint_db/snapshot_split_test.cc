// Snapshot chunks closed by size, and posting lists split over chunks (format version 2).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "fingerprint_db/db_files.h"
#include "fingerprint_db/fingerprint_store.h"
#include "fingerprint_db/posix_file.h"
#include "fingerprint_db/record_file_reader.h"
#include "fingerprint_db/testing/store_fixtures.h"
#include "fingerprint_db/testing/temp_dir.h"

namespace tagfleet::db {
namespace {

using testing::ExpectRobot;
using testing::FingerprintFor;
using testing::InternTags;
using testing::TempDir;
using testing::WriteRobot;

// Few tags, so that every list is long compared with a small chunk.
constexpr uint32_t kTags = 6;

struct SnapshotShape {
  uint64_t records = 0;
  uint64_t posting_chunks = 0;
  uint64_t continued = 0;
  uint64_t largest_payload = 0;
};

SnapshotShape ShapeOf(const std::string& dir) {
  StatusOr<std::vector<std::string>> names = ListFiles(dir);
  EXPECT_TRUE(names.ok());
  std::string path;
  for (const std::string& n : *names) {
    if (ParseDbFileName(n).type == DbFileType::kSnapshot) path = dir + "/" + n;
  }
  EXPECT_FALSE(path.empty());
  SnapshotShape shape;
  Record r;
  StatusOr<RecordFileScan> scan =
      ScanRecordFile(path, FileKind::kSnapshot, false, [&](std::string_view payload, uint64_t) {
        EXPECT_TRUE(r.ParseFromArray(payload.data(), static_cast<int>(payload.size())));
        shape.largest_payload = std::max<uint64_t>(shape.largest_payload, payload.size());
        if (r.has_posting_chunk()) {
          ++shape.posting_chunks;
          if (r.posting_chunk().first_list_continued()) ++shape.continued;
        }
        return Status::Ok();
      });
  EXPECT_TRUE(scan.ok()) << scan.status().ToString();
  shape.records = scan.ok() ? scan->records : 0;
  return shape;
}

std::vector<std::vector<QueryMatch>> Queries(FingerprintStore& store) {
  std::vector<std::vector<QueryMatch>> out;
  for (uint64_t seq = 2; seq <= 400; seq += 37) {
    const slam::Fingerprint fp = FingerprintFor("a", seq, kTags);
    QueryRequest q;
    q.measure = slam::SimilarityMeasure::kSingle;
    q.inquiry = &fp;
    q.top_k = 5;
    StatusOr<std::vector<QueryMatch>> m = store.Query(q);
    EXPECT_TRUE(m.ok()) << m.status().ToString();
    StatusOr<std::vector<QueryMatch>> brute = store.BruteForceQuery(q);
    EXPECT_TRUE(brute.ok());
    if (m.ok() && brute.ok()) {
      EXPECT_EQ(*m, *brute);
    }
    out.push_back(m.ok() ? *m : std::vector<QueryMatch>{});
  }
  return out;
}

TEST(SnapshotSplitTest, SmallChunksSplitListsAndReloadTheSameIndex) {
  TempDir dir;
  StoreOptions o;
  o.sync_interval_s = 0.0;
  o.auto_snapshot_wal_bytes = 0;
  o.snapshot_chunk_bytes = kMinSnapshotChunkBytes;
  std::vector<std::vector<QueryMatch>> before;
  {
    auto store = FingerprintStore::Open(dir.path(), o);
    ASSERT_TRUE(store.ok()) << store.status().ToString();
    InternTags(**store, kTags);
    WriteRobot(**store, "a", 400, kTags);
    WriteRobot(**store, "b", 300, kTags);
    before = Queries(**store);
    ASSERT_TRUE((*store)->Snapshot().ok());
    ASSERT_TRUE((*store)->Close().ok());
  }
  const SnapshotShape shape = ShapeOf(dir.path());
  EXPECT_GT(shape.continued, 0u) << "lists should have been split";
  EXPECT_GT(shape.posting_chunks, 2u * kTags);
  EXPECT_LE(shape.largest_payload, kMinSnapshotChunkBytes);

  auto store = FingerprintStore::Open(dir.path(), o);
  ASSERT_TRUE(store.ok()) << store.status().ToString();
  EXPECT_GT((*store)->recovery_report().snapshot_number, 0u);
  EXPECT_EQ((*store)->recovery_report().records_replayed, 1u) << "only the snapshot marker";
  ExpectRobot(**store, "a", 400, kTags);
  ExpectRobot(**store, "b", 300, kTags);
  EXPECT_EQ(Queries(**store), before);
  // The reloaded lists take appends like built ones.
  WriteRobot(**store, "c", 50, kTags);
  Queries(**store);
}

TEST(SnapshotSplitTest, ChunkSizeOutOfRangeIsRefused) {
  TempDir dir;
  StoreOptions o;
  o.snapshot_chunk_bytes = kMinSnapshotChunkBytes - 1;
  EXPECT_EQ(FingerprintStore::Open(dir.path(), o).status().code(), StatusCode::kInvalidArgument);
  o.snapshot_chunk_bytes = kMaxSnapshotChunkBytes + 1;
  EXPECT_EQ(FingerprintStore::Open(dir.path(), o).status().code(), StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace tagfleet::db
