// Write-ahead log records: framed, scanned and replayed as recovery does, then indexed.
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "fingerprint_db/fingerprint_tables.h"
#include "fingerprint_db/record_apply.h"
#include "fingerprint_db/record_file_reader.h"
#include "fuzz/protobuf_logs.h"
#include "fuzz/record_stream_input.h"
#include "proto/fingerprint_db.pb.h"

namespace {

using namespace tagfleet;

void Replay(std::string_view file, bool may_have_torn_tail) {
  db::FingerprintTables tables;
  tables.BeginBulkLoad();
  db::RecordApplier applier(tables);
  db::Record record;
  const StatusOr<db::RecordFileScan> scan = db::ScanRecordBytes(
      file, "wal", db::FileKind::kWalSegment, may_have_torn_tail,
      [&](std::string_view payload, uint64_t) -> Status {
        if (!record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
          return DataLossError("record does not parse");
        }
        return applier.ApplyWalRecord(record);
      });
  if (scan.ok()) (void)tables.FinishBulkLoad();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tagfleet::fuzz::SilenceProtobufLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tagfleet::fuzz::FileFromInput(std::string_view(reinterpret_cast<const char*>(data), size),
                                    tagfleet::db::FileKind::kWalSegment);
  if (!file.empty()) Replay(file, /*may_have_torn_tail=*/true);
  return 0;
}
