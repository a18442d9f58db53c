#ifdef TAGFLEET_HAVE_INVENTORY
#include "tools/query_changes.h"

#include <fmt/format.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <functional>

#include "services/inventory/change_query.h"
#include "services/inventory/tag_json.h"
#include "slam/core/tag_change.h"
#include "transport/participant.h"
#include "transport/subscriber.h"
#include "transport/waitset.h"

namespace tagfleet::tools {
namespace {

std::atomic<bool> g_interrupted{false};
void OnSignal(int) { g_interrupted.store(true); }

std::string Coordinate(bool carried, double v) {
  return carried ? fmt::format("{:.3f}", v) : std::string("-");
}

void PrintHeader() {
  fmt::print("{:>12}  {:>12}  {:<8}  {:<24}  {:>9}  {:>9}  {:>9}  {:>9}  {:>6}\n", "detected_s",
             "change_s", "kind", "epc", "old_x_m", "old_y_m", "new_x_m", "new_y_m", "seq");
}

void PrintLine(const transport::TagChangeMsg& c) {
  const bool old_pos = slam::HasOldPosition(c.kind);
  const bool new_pos = slam::HasNewPosition(c.kind);
  fmt::print("{:>12.3f}  {:>12.3f}  {:<8}  {:<24}  {:>9}  {:>9}  {:>9}  {:>9}  {:>6}\n",
             c.detected_s, c.change_s, slam::TagChangeKindName(c.kind), c.epc.ToString(),
             Coordinate(old_pos, c.old_x_m), Coordinate(old_pos, c.old_y_m),
             Coordinate(new_pos, c.new_x_m), Coordinate(new_pos, c.new_y_m), c.seq);
}

bool Passes(const transport::TagChangeMsg& c, const transport::InventoryRequestMsg& r) {
  return c.detected_s >= r.since_s &&
         (r.change_kind_mask == 0 || (r.change_kind_mask & transport::TagChangeKindBit(c.kind)));
}

}  // namespace

void PrintChanges(const transport::InventoryReplyMsg& reply,
                  const transport::InventoryRequestMsg& r) {
  const size_t n = reply.changes.size();
  fmt::print(
      "{} change{} detected since {:g} s{} (map version {})\n", n, n == 1 ? "" : "s", r.since_s,
      r.change_kind_mask != 0 ? ", kind " + inventory::ChangeKindFilterText(r.change_kind_mask)
                              : std::string(),
      reply.map_version);
  if (!reply.message.empty()) fmt::print("{}\n", reply.message);
  if (n == 0) return;
  PrintHeader();
  for (const transport::TagChangeMsg& c : reply.changes) PrintLine(c);
}

int FollowChanges(const FollowOptions& o, const transport::InventoryRequestMsg& request,
                  const std::function<int(uint64_t* last_seq)>& query) {
  StatusOr<transport::Participant> participant =
      transport::Participant::Create(transport::Domain::FromFlag(o.domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "query: %s\n", participant.status().ToString().c_str());
    return 1;
  }
  transport::SubscriberOptions sub_options;
  sub_options.partition = o.partition;
  auto changes = transport::Subscriber<transport::TagChangeMsg>::Create(*participant, sub_options);
  if (!changes.ok()) {
    std::fprintf(stderr, "query: tag change subscriber: %s\n", changes.status().ToString().c_str());
    return 1;
  }
  StatusOr<transport::WaitSet> waitset = transport::WaitSet::Create(*participant);
  if (!waitset.ok() || !waitset->Attach(changes->read_condition()).ok()) {
    std::fprintf(stderr, "query: cannot wait for tag changes\n");
    return 1;
  }
  uint64_t last_seq = 0;
  if (const int status = query(&last_seq); status != 0) return status;
  std::fflush(stdout);

  g_interrupted.store(false);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline =
      o.for_s > 0.0
          ? Clock::now() +
                std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.for_s))
          : Clock::time_point::max();
  bool header = o.json || last_seq != 0;
  while (!g_interrupted.load() && Clock::now() < deadline) {
    StatusOr<std::vector<transport::TagChangeMsg>> batch = changes->Take(256);
    if (!batch.ok()) {
      std::fprintf(stderr, "query: taking tag changes: %s\n", batch.status().ToString().c_str());
      return 1;
    }
    // The writer's history comes first, in seq order: what the query printed is skipped.
    for (const transport::TagChangeMsg& c : *batch) {
      if (c.seq <= last_seq || !Passes(c, request)) continue;
      last_seq = c.seq;
      if (o.json) {
        fmt::print("{}\n", inventory::ChangeJson(c).dump());
      } else {
        if (!header) PrintHeader();
        header = true;
        PrintLine(c);
      }
    }
    std::fflush(stdout);
    if (!batch->empty()) continue;
    const auto wait = std::min<Clock::duration>(
        std::chrono::milliseconds(200), std::max(deadline - Clock::now(), Clock::duration::zero()));
    (void)waitset->Wait(std::chrono::duration_cast<std::chrono::milliseconds>(wait));
  }
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return 0;
}

}  // namespace tagfleet::tools
#endif  // TAGFLEET_HAVE_INVENTORY
