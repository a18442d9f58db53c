// `tagfleet status`: every node's heartbeat (tagfleet/status) in one table (docs/metrics.md).
#ifdef TAGFLEET_HAVE_AGENT
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tools/command_registry.h"
#include "tools/json_output.h"
#include "transport/participant.h"
#include "transport/status_counters.h"
#include "transport/subscriber.h"

namespace tagfleet::tools {
namespace {

using transport::CounterSpec;
using transport::NodeKind;
using transport::StatusMsg;
namespace counters = transport::counters;

struct StatusOptions {
  double wait_s = 3.0;
  int domain = -1;
  std::string partition;
  bool json = false;
};

// The work a node kind does, as a rate over its heartbeats.
struct RateOf {
  const CounterSpec* counter = nullptr;
  std::string_view unit;
};

RateOf RateFor(NodeKind kind) {
  switch (kind) {
    case NodeKind::kMapper:
      return {&counters::kInquiriesReceived, "inquiries/s"};
    case NodeKind::kAgent:
      return {&counters::kFirstSends, "messages/s"};
    case NodeKind::kInventory:
      return {&counters::kRequests, "requests/s"};
    case NodeKind::kTool:
      return {};
  }
  return {};
}

// How far a node is behind: an agent's messages not yet acknowledged, the mapper's messages held
// ahead of a gap.
std::optional<uint64_t> LagOf(const StatusMsg& m) {
  if (m.kind == NodeKind::kAgent) {
    const auto last = transport::CounterValue(m, counters::kLastSeq);
    const auto acked = transport::CounterValue(m, counters::kAckedSeq);
    if (last && acked) return *last >= *acked ? *last - *acked : 0;
  } else if (m.kind == NodeKind::kMapper) {
    return transport::CounterValue(m, counters::kHeldNow);
  }
  return std::nullopt;
}

struct NodeSeen {
  StatusMsg first;
  StatusMsg last;
  size_t heartbeats = 0;
};

struct Row {
  std::string kind, node, state;
  double age_s = 0.0;
  size_t heartbeats = 0;
  std::optional<double> rate;
  std::string rate_unit;
  std::string rate_counter;
  std::optional<uint64_t> lag;
  std::string detail;
};

Row RowOf(const NodeSeen& seen, double now_s) {
  Row r;
  r.kind = transport::NodeKindName(seen.last.kind);
  r.node = seen.last.node;
  r.state = transport::NodeStateName(seen.last.state);
  r.age_s = now_s - seen.last.stamp_s;
  r.heartbeats = seen.heartbeats;
  r.lag = LagOf(seen.last);
  r.detail = seen.last.detail;
  const RateOf rate = RateFor(seen.last.kind);
  if (rate.counter != nullptr) {
    r.rate_unit = rate.unit;
    r.rate_counter = rate.counter->name;
    const auto a = transport::CounterValue(seen.first, *rate.counter);
    const auto b = transport::CounterValue(seen.last, *rate.counter);
    const double dt = seen.last.stamp_s - seen.first.stamp_s;
    // A rate needs two heartbeats of one run of the node (a restart resets its counters).
    if (a && b && *b >= *a && dt > 0.0) r.rate = static_cast<double>(*b - *a) / dt;
  }
  return r;
}

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

int Run(const StatusOptions& o) {
  StatusOr<transport::Participant> participant =
      transport::Participant::Create(transport::Domain::FromFlag(o.domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "status: %s\n", participant.status().ToString().c_str());
    return 1;
  }
  transport::SubscriberOptions so;
  so.partition = o.partition;
  StatusOr<transport::Subscriber<StatusMsg>> sub =
      transport::Subscriber<StatusMsg>::Create(*participant, so);
  if (!sub.ok()) {
    std::fprintf(stderr, "status: %s\n", sub.status().ToString().c_str());
    return 1;
  }
  std::map<std::string, NodeSeen> seen;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(o.wait_s * 1000.0));
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    (void)sub->WaitForData(std::min(left, std::chrono::milliseconds(100)));
    StatusOr<std::vector<StatusMsg>> batch = sub->Take();
    if (!batch.ok()) {
      std::fprintf(stderr, "status: %s\n", batch.status().ToString().c_str());
      return 1;
    }
    for (StatusMsg& m : *batch) {
      auto [it, fresh] = seen.try_emplace(m.node);
      if (fresh) it->second.first = m;
      // Counters restart with the node: begin its rate at the new run.
      if (m.stamp_s < it->second.last.stamp_s) it->second.first = m;
      ++it->second.heartbeats;
      it->second.last = std::move(m);
    }
  }
  // Logged once a second as they come; said once more here, so that a short listing shows it.
  if (const uint64_t n = sub->rejects().count(transport::RejectReason::kRobotMismatch); n > 0) {
    std::fprintf(stderr,
                 "status: dropped %llu heartbeat(s) from a writer that may not publish them "
                 "(robot_mismatch: an agent's outside its robot's partition, or another node's "
                 "inside one; docs/security.md)\n",
                 static_cast<unsigned long long>(n));
  }
  const double now_s = WallSeconds();
  std::vector<Row> rows;
  for (const auto& [node, s] : seen) rows.push_back(RowOf(s, now_s));

  if (o.json) {
    nlohmann::json nodes = nlohmann::json::array();
    for (const Row& r : rows) {
      nodes.push_back({{"kind", r.kind},
                       {"node", r.node},
                       {"state", r.state},
                       {"age_s", r.age_s},
                       {"heartbeats", r.heartbeats},
                       {"rate", r.rate ? nlohmann::json(*r.rate) : nlohmann::json(nullptr)},
                       {"rate_unit", r.rate_unit},
                       {"rate_counter", r.rate_counter},
                       {"lag", r.lag ? nlohmann::json(*r.lag) : nlohmann::json(nullptr)},
                       {"detail", r.detail}});
    }
    PrintJson({{"wait_s", o.wait_s}, {"nodes", nodes}});
  } else {
    std::printf("%-10s %-16s %-9s %7s %18s %8s  %s\n", "KIND", "NODE", "STATE", "AGE_S", "RATE",
                "LAG", "DETAIL");
    for (const Row& r : rows) {
      const std::string rate =
          r.rate ? fmt::format("{:.1f} {}", *r.rate, r.rate_unit) : std::string("-");
      const std::string lag = r.lag ? std::to_string(*r.lag) : std::string("-");
      std::printf("%-10s %-16s %-9s %7.1f %18s %8s  %s\n", r.kind.c_str(), r.node.c_str(),
                  r.state.c_str(), r.age_s, rate.c_str(), lag.c_str(), r.detail.c_str());
    }
  }
  if (rows.empty()) {
    std::fprintf(stderr, "status: no heartbeat within %.1f s (domain %s, partition '%s')\n",
                 o.wait_s, o.domain < 0 ? "default" : std::to_string(o.domain).c_str(),
                 o.partition.c_str());
    return 1;
  }
  return 0;
}

std::function<int()> Setup(CLI::App& app) {
  app.description(
      "Listens to the fleet's heartbeats (tagfleet/status) for --wait-s seconds and prints every "
      "node seen: kind, name, state, age of its last heartbeat, its rate over the heartbeats "
      "seen (mapper: inquiries/s received, agent: messages/s first sent, inventory: requests/s) "
      "and its lag (agent: last seq minus acknowledged seq; mapper: messages held ahead of a "
      "gap).\nExit status: 0 at least one node seen, 1 none or a DDS failure, 2 bad usage.");
  auto opts = std::make_shared<StatusOptions>();
  app.add_option("--wait-s", opts->wait_s,
                 "Listen this long; at least two heartbeat periods give every node a rate")
      ->capture_default_str()
      ->check(CLI::Range(0.1, 3600.0));
  app.add_option("--domain", opts->domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  app.add_option("--partition", opts->partition, "DDS partition of the heartbeats (the nodes')");
  app.add_flag("--json", opts->json, "One JSON document on stdout");
  return [opts] { return Run(*opts); };
}

const CommandRegistration kReg("status", Setup);

}  // namespace
}  // namespace tagfleet::tools
#endif  // TAGFLEET_HAVE_AGENT
