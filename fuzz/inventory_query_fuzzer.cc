// The inventory's queries: an EPC as a person types it, a request with any field values, and
// the answer from a store loaded from a tag-map CSV (the rest of the input).
#include <fuzzer/FuzzedDataProvider.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "io/tag_map_csv.h"
#include "services/inventory/query_engine.h"
#include "services/inventory/tag_map_entries.h"
#include "services/inventory/tag_store.h"

namespace {

using namespace tagfleet;

double Number(FuzzedDataProvider& in) {
  if (in.ConsumeBool()) return in.ConsumeFloatingPointInRange<double>(-100.0, 100.0);
  return in.ConsumeFloatingPoint<double>();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  transport::InventoryRequestMsg request;
  request.client_id = "fuzz";
  const std::string epc_text = in.ConsumeRandomLengthString(40);
  StatusOr<slam::Epc> epc = inventory::ParseEpcText(epc_text);
  if (epc.ok()) request.epc = *epc;
  request.kind = static_cast<transport::QueryKind>(in.ConsumeIntegralInRange<int>(0, 4));
  request.x_m = Number(in);
  request.y_m = Number(in);
  request.radius_m = Number(in);
  request.x0_m = Number(in);
  request.y0_m = Number(in);
  request.x1_m = Number(in);
  request.y1_m = Number(in);
  request.limit = in.ConsumeIntegralInRange<uint32_t>(0, 20000);
  request.since_s = Number(in);
  request.change_kind_mask = in.ConsumeIntegralInRange<uint32_t>(0, 15);
  const bool transport_limits = in.ConsumeBool();
  const inventory::QueryLimits limits =
      transport_limits ? inventory::TransportQueryLimits() : inventory::QueryLimits{};
  (void)inventory::ValidateRequest(request, limits);

  const std::string csv = in.ConsumeRemainingBytesAsString();
  inventory::TagStore store;
  StatusOr<std::vector<io::TagMapRow>> rows = io::ParseTagMapCsv(csv, "tag_map.csv");
  if (rows.ok()) {
    for (const auto& e : inventory::ToTagMapEntries(*rows, 1)) (void)store.Upsert(e);
    (void)io::FormatTagMapCsv(*rows);
  }
  const transport::InventoryReplyMsg reply = inventory::Answer(store, request, limits);
  if (reply.status == transport::ReplyStatus::kOk && reply.results.size() > request.limit) {
    std::abort();
  }
  return 0;
}
