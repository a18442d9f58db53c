// Snapshot records: framed, scanned and loaded as recovery loads a snapshot, then indexed.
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

void Load(std::string_view file) {
  db::FingerprintTables tables;
  tables.BeginBulkLoad();
  db::RecordApplier applier(tables);
  db::Record record;
  const StatusOr<db::RecordFileScan> scan = db::ScanRecordBytes(
      file, "snapshot", db::FileKind::kSnapshot, /*may_have_torn_tail=*/false,
      [&](std::string_view payload, uint64_t) -> Status {
        if (!record.ParseFromArray(payload.data(), static_cast<int>(payload.size()))) {
          return DataLossError("record does not parse");
        }
        return applier.ApplySnapshotRecord(record);
      });
  if (scan.ok() && applier.FinishSnapshot().ok()) (void)tables.FinishBulkLoad();
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  tagfleet::fuzz::SilenceProtobufLogs();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string file =
      tagfleet::fuzz::FileFromInput(std::string_view(reinterpret_cast<const char*>(data), size),
                                    tagfleet::db::FileKind::kSnapshot);
  if (!file.empty()) Load(file);
  return 0;
}
