// tagfleet-status-probe: a test tool that prints the latest heartbeat (tagfleet/status) of one
// node as "name value" lines (first its state, "state RUNNING", and detail, then the counters),
// optionally waiting until conditions on its counters hold.
//
//   tagfleet-status-probe --node mapper --until rejected_bad_id>=3 --until nodes>=100
//       --timeout-s 20 [--domain D] [--partition P]
// Exit 0 when every condition held on one heartbeat (or, without conditions, on the first
// heartbeat), 1 on timeout (the last heartbeat seen is printed anyway), 2 on bad usage.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "common/cli.h"
#include "transport/participant.h"
#include "transport/status_counters.h"
#include "transport/subscriber.h"

namespace {

struct Condition {
  std::string counter;
  std::string op;
  uint64_t value = 0;
};

bool Holds(const Condition& c, const tagfleet::transport::StatusMsg& m) {
  const std::optional<uint64_t> v = tagfleet::transport::CounterValue(m, c.counter);
  if (!v) return false;
  if (c.op == ">=") return *v >= c.value;
  if (c.op == "<=") return *v <= c.value;
  if (c.op == "==") return *v == c.value;
  if (c.op == ">") return *v > c.value;
  if (c.op == "<") return *v < c.value;
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Prints one node's latest status heartbeat; waits for counter conditions."};
  std::string node, partition;
  std::vector<std::string> until;
  double timeout_s = 10.0;
  int domain = -1;
  app.add_option("--node", node, "Node id, e.g. mapper or agent-r1")->required();
  app.add_option("--until", until, "COUNTER{>=,<=,==,>,<}VALUE, repeatable");
  app.add_option("--timeout-s", timeout_s, "Give up after this long")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default)");
  app.add_option("--partition", partition, "DDS partition");
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_level(spdlog::level::warn);

  std::vector<Condition> conditions;
  const std::regex re(R"(^([A-Za-z0-9_.-]+)(>=|<=|==|>|<)([0-9]+)$)");
  for (const std::string& u : until) {
    std::smatch m;
    if (!std::regex_match(u, m, re)) {
      std::fprintf(stderr, "status-probe: bad condition \"%s\"\n", u.c_str());
      return 2;
    }
    conditions.push_back({m[1], m[2], std::stoull(m[3])});
  }
  namespace tt = tagfleet::transport;
  auto participant = tt::Participant::Create(tt::Domain::FromFlag(domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "status-probe: %s\n", participant.status().ToString().c_str());
    return 1;
  }
  tt::SubscriberOptions so;
  so.partition = partition;
  auto sub = tt::Subscriber<tt::StatusMsg>::Create(*participant, so);
  if (!sub.ok()) {
    std::fprintf(stderr, "status-probe: %s\n", sub.status().ToString().c_str());
    return 1;
  }
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(timeout_s * 1000));
  std::optional<tt::StatusMsg> last;
  bool ok = false;
  while (!ok && std::chrono::steady_clock::now() < deadline) {
    (void)sub->WaitForData(std::chrono::milliseconds(100));
    auto batch = sub->Take();
    if (!batch.ok()) continue;
    for (tt::StatusMsg& m : *batch) {
      if (m.node != node) continue;
      // A condition on a counter this kind of node does not have would wait in vain.
      for (const Condition& c : conditions) {
        if (tt::FindCounter(m.kind, c.counter) == nullptr) {
          std::fprintf(stderr,
                       "status-probe: \"%s\" has no counter \"%s\" (transport/status_counters.h)\n",
                       node.c_str(), c.counter.c_str());
          return 2;
        }
      }
      last = std::move(m);
      ok = true;
      for (const Condition& c : conditions) ok = ok && Holds(c, *last);
      if (ok) break;
    }
  }
  if (!last.has_value()) {
    std::fprintf(stderr, "status-probe: no heartbeat from \"%s\" within %.1f s\n", node.c_str(),
                 timeout_s);
    return 1;
  }
  std::printf("state %s\n", std::string(tt::NodeStateName(last->state)).c_str());
  std::printf("detail %s\n", last->detail.c_str());
  for (const auto& [name, v] : last->counters) {
    std::printf("%s %llu\n", name.c_str(), static_cast<unsigned long long>(v));
  }
  if (!ok) {
    std::fprintf(stderr, "status-probe: conditions on \"%s\" did not hold within %.1f s\n",
                 node.c_str(), timeout_s);
    return 1;
  }
  return 0;
}
