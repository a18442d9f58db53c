// `tagfleet query where|near|box|changes`: asks the inventory service (docs/inventory.md).
#ifdef TAGFLEET_HAVE_INVENTORY
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "services/inventory/change_query.h"
#include "services/inventory/inventory_client.h"
#include "services/inventory/query_engine.h"
#include "services/inventory/tag_json.h"
#include "slam/core/tag_state.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"
#include "tools/query_changes.h"
#include "transport/participant.h"

namespace tagfleet::tools {
namespace {

using inventory::Radius95M;
using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::TagMapEntryMsg;

// Exit codes beyond the CLI's 0/1/2, so that scripts can tell an absent tag from a failure.
constexpr int kExitNotSeen = 3;

struct QueryOptions {
  std::string epc;
  double x_m = 0.0, y_m = 0.0, radius_m = 0.0;
  double x0_m = 0.0, y0_m = 0.0, x1_m = 0.0, y1_m = 0.0;
  uint32_t limit = inventory::QueryLimits{}.default_limit;
  std::string state;        // near/box: the state filter as typed; empty = every state
  double since_s = 0.0;     // changes
  std::string change_kind;  // changes: the kind filter as typed; empty = every kind
  bool follow = false;
  double for_s = 0.0;  // --follow: stop after this long; 0 = until interrupted
  std::string map_partition;
  double timeout_s = 5.0;
  std::string partition;
  std::string client_id;
  int domain = -1;
  bool json = false;
};

void PrintWhere(const TagMapEntryMsg& e, uint64_t map_version) {
  fmt::print("tag {}\n", e.epc.ToString());
  fmt::print("  position     x {:.3f} m, y {:.3f} m\n", e.x_m, e.y_m);
  fmt::print(
      "  uncertainty  95 % within {:.3f} m (cov_xx {:.4g}, cov_xy {:.4g}, cov_yy {:.4g} m²)\n",
      Radius95M(e), e.cov_xx_m2, e.cov_xy_m2, e.cov_yy_m2);
  fmt::print("  reads        {}\n", e.n_reads);
  fmt::print("  last seen    {:.3f} s by robot {}\n", e.last_seen_s, e.last_robot);
  fmt::print("  state        {}\n", slam::TagStateName(e.state));
  fmt::print("  map version  {}\n", map_version);
}

void PrintTable(const InventoryReplyMsg& reply, const InventoryRequestMsg& r) {
  const size_t n = reply.results.size();
  if (r.kind == QueryKind::kNear) {
    fmt::print("{} tag{} within {:g} m of ({:g}, {:g}), nearest first (map version {})\n", n,
               n == 1 ? "" : "s", r.radius_m, r.x_m, r.y_m, reply.map_version);
  } else {
    fmt::print(
        "{} tag{} in [{:g}, {:g}] x [{:g}, {:g}], nearest its centre first (map version {})\n", n,
        n == 1 ? "" : "s", r.x0_m, r.x1_m, r.y0_m, r.y1_m, reply.map_version);
  }
  if (r.state_mask != 0) fmt::print("state {}\n", inventory::StateFilterText(r.state_mask));
  if (!reply.message.empty()) fmt::print("{}\n", reply.message);
  if (n == 0) return;
  fmt::print("{:<24}  {:>10}  {:>10}  {:>8}  {:>7}  {:>6}  {:>12}  {:<8}  {}\n", "epc", "x_m",
             "y_m", "dist_m", "r95_m", "reads", "last_seen_s", "state", "robot");
  double ox = 0.0, oy = 0.0;
  inventory::DistanceOrigin(r, &ox, &oy);
  for (const TagMapEntryMsg& e : reply.results) {
    fmt::print("{:<24}  {:>10.3f}  {:>10.3f}  {:>8.3f}  {:>7.3f}  {:>6}  {:>12.3f}  {:<8}  {}\n",
               e.epc.ToString(), e.x_m, e.y_m, std::hypot(e.x_m - ox, e.y_m - oy), Radius95M(e),
               e.n_reads, e.last_seen_s, slam::TagStateName(e.state), e.last_robot);
  }
}

// Prints a failure (JSON on stdout with --json, the message on stderr either way).
int Fail(const QueryOptions& o, const nlohmann::json& query, const char* status,
         const std::string& message, int exit_code) {
  if (o.json) PrintJson(inventory::FailureDocument(query, status, message));
  std::fprintf(stderr, "query: %s\n", message.c_str());
  return exit_code;
}

// Runs the query and prints the answer; *last_seq (if given) receives the seq of the last change
// a changes query printed.
int Run(QueryKind kind, const QueryOptions& o, uint64_t* last_seq = nullptr) {
  InventoryRequestMsg request;
  request.kind = kind;
  request.x_m = o.x_m;
  request.y_m = o.y_m;
  request.radius_m = o.radius_m;
  request.x0_m = o.x0_m;
  request.y0_m = o.y0_m;
  request.x1_m = o.x1_m;
  request.y1_m = o.y1_m;
  request.limit = kind == QueryKind::kWhere ? 1 : o.limit;
  if (kind == QueryKind::kChanges) request.since_s = o.since_s;
  std::optional<Status> bad_state;
  if (!o.state.empty()) {
    StatusOr<uint32_t> mask = inventory::ParseStateFilter(o.state);
    if (mask.ok()) {
      request.state_mask = *mask;
    } else {
      bad_state = mask.status();
    }
  }
  std::optional<Status> bad_kind;
  if (kind == QueryKind::kChanges && !o.change_kind.empty()) {
    StatusOr<uint32_t> mask = inventory::ParseChangeKindFilter(o.change_kind);
    if (mask.ok()) {
      request.change_kind_mask = *mask;
    } else {
      bad_kind = mask.status();
    }
  }
  const nlohmann::json query = inventory::QueryJson(request, o.epc);
  if (bad_kind) {
    return Fail(o, query, "invalid_argument", fmt::format("changes: {}", bad_kind->message()), 1);
  }
  if (bad_state) {
    return Fail(o, query, "invalid_argument",
                fmt::format("{}: {}", inventory::QueryKindName(kind), bad_state->message()), 1);
  }
  if (kind == QueryKind::kWhere) {
    StatusOr<slam::Epc> epc = inventory::ParseEpcText(o.epc);
    if (!epc.ok()) return Fail(o, query, "invalid_argument", epc.status().message(), 1);
    request.epc = *epc;
  }
  // The transport drops what breaks its own rules without an answer, so those are caught here;
  // the service checks its configured limits (radius, area) itself.
  if (const Status valid = inventory::ValidateRequest(request, inventory::TransportQueryLimits());
      !valid.ok()) {
    return Fail(o, query, "invalid_argument", valid.message(), 1);
  }

  StatusOr<transport::Participant> participant =
      transport::Participant::Create(transport::Domain::FromFlag(o.domain));
  if (!participant.ok()) return Fail(o, query, "internal", participant.status().ToString(), 1);
  inventory::InventoryClientOptions client_options;
  client_options.client_id = o.client_id;
  client_options.partition = o.partition;
  StatusOr<inventory::InventoryClient> client =
      inventory::InventoryClient::Create(*participant, client_options);
  if (!client.ok()) {
    return Fail(o, query, "invalid_argument", client.status().message(), 2);
  }
  const auto timeout =
      std::chrono::milliseconds(static_cast<int64_t>(std::llround(o.timeout_s * 1000.0)));
  StatusOr<InventoryReplyMsg> reply = client->Query(request, timeout);
  if (!reply.ok()) return Fail(o, query, "unavailable", reply.status().message(), 1);

  if (reply->status != ReplyStatus::kOk) {
    const bool not_seen = reply->status == ReplyStatus::kNotFound;
    if (o.json) {
      PrintJson(inventory::ReplyDocument(query, *reply, request));
    } else if (not_seen) {
      fmt::print("tag {}: not seen\n", request.epc.ToString());
    }
    if (!not_seen) std::fprintf(stderr, "query: %s\n", reply->message.c_str());
    return not_seen ? kExitNotSeen : 1;
  }
  if (kind == QueryKind::kChanges && last_seq != nullptr && !reply->changes.empty())
    *last_seq = reply->changes.back().seq;
  if (o.json && o.follow) {
    // JSON Lines: the changes the query returned, then those --follow receives.
    for (const transport::TagChangeMsg& c : reply->changes)
      fmt::print("{}\n", inventory::ChangeJson(c).dump());
  } else if (o.json) {
    PrintJson(inventory::ReplyDocument(query, *reply, request));
  } else if (kind == QueryKind::kChanges) {
    PrintChanges(*reply, request);
  } else if (kind == QueryKind::kWhere) {
    if (!reply->results.empty()) PrintWhere(reply->results.front(), reply->map_version);
  } else {
    PrintTable(*reply, request);
  }
  return 0;
}

std::function<int()> Setup(CLI::App& app) {
  app.description(
      "Ask the inventory service: where is a tag, which tags are near a point, which are in a "
      "box (--state lists the tags of chosen states), which tags changed since a time. Results "
      "carry the position covariance, the 95 % radius sqrt(5.991 λmax) and the tag's state.\n"
      "Exit status: 0 answered, 1 invalid query, service error or no answer within "
      "--timeout-s, 2 bad usage, 3 tag not seen.");
  auto opts = std::make_shared<QueryOptions>();
  auto kind = std::make_shared<QueryKind>(QueryKind::kWhere);
  app.require_subcommand(1);
  // Options may come before or after the query kind.
  app.fallthrough();
  app.add_flag("--json", opts->json, "One JSON document on stdout");
  app.add_option("--limit", opts->limit,
                 "near/box/changes: at most this many results, nearest first (changes: earliest "
                 "seq first) (1..10000)")
      ->capture_default_str();
  app.add_option("--state", opts->state,
                 "near/box: only tags in these states, comma-separated (present, moved, missing, "
                 "unplaced)");
  app.add_option("--timeout-s", opts->timeout_s,
                 "Give up when no service answered within this long, s")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 3600.0));
  app.add_option("--partition", opts->partition,
                 "DDS partition of the service's requests and replies (its --query-partition)");
  app.add_option("--domain", opts->domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  app.add_option("--client-id", opts->client_id,
                 "Client id (default: <host>-<pid>-<random>; must be unique)");

  CLI::App* where = app.add_subcommand("where",
                                       "Where is tag EPC: position, uncertainty, "
                                       "reads, last seen and by which robot, state");
  where->add_option("EPC", opts->epc, "24 hexadecimal digits")->required();
  where->callback([kind] { *kind = QueryKind::kWhere; });

  CLI::App* near = app.add_subcommand("near", "Tags within R m of (X, Y), nearest first");
  near->add_option("X", opts->x_m, "m")->required();
  near->add_option("Y", opts->y_m, "m")->required();
  near->add_option("R", opts->radius_m, "radius, m (0..1000 by default)")->required();
  near->callback([kind] { *kind = QueryKind::kNear; });

  CLI::App* box = app.add_subcommand(
      "box", "Tags in [X0, X1] x [Y0, Y1], nearest the box centre first (area up to 1e6 m²)");
  box->add_option("X0", opts->x0_m, "m")->required();
  box->add_option("Y0", opts->y0_m, "m")->required();
  box->add_option("X1", opts->x1_m, "m")->required();
  box->add_option("Y1", opts->y1_m, "m")->required();
  box->callback([kind] { *kind = QueryKind::kBox; });

  CLI::App* changes = app.add_subcommand(
      "changes",
      "Tag changes (moved, appeared, missing) the mapper detected at or after --since, in "
      "detection order: one line each with the time, kind, EPC, old and new position");
  changes
      ->add_option("--since", opts->since_s,
                   "Only changes detected at or after this fleet-clock time, s (>= 0)")
      ->capture_default_str();
  changes->add_option("--kind", opts->change_kind,
                      "Only these kinds, comma-separated (" + slam::TagChangeKindNames() + ")");
  changes->add_flag("--follow", opts->follow,
                    "Then keep printing changes as the mapper publishes them, until interrupted "
                    "(SIGINT/SIGTERM; exit 0) or --for; with --json one JSON object per line");
  changes
      ->add_option("--for", opts->for_s, "With --follow: stop after this many seconds (0: never)")
      ->check(CLI::Range(0.0, 1.0e7))
      ->needs("--follow");
  changes->add_option("--map-partition", opts->map_partition,
                      "With --follow: DDS partition of the mapper's tag changes (the service's "
                      "--partition; default --partition)");
  changes->callback([kind] { *kind = QueryKind::kChanges; });

  return [opts, kind] {
    if (*kind != QueryKind::kChanges || !opts->follow) return Run(*kind, *opts);
    FollowOptions follow;
    follow.partition = opts->map_partition.empty() ? opts->partition : opts->map_partition;
    follow.domain = opts->domain;
    follow.for_s = opts->for_s;
    follow.json = opts->json;
    InventoryRequestMsg filter;
    filter.since_s = opts->since_s;
    if (!opts->change_kind.empty()) {
      StatusOr<uint32_t> mask = inventory::ParseChangeKindFilter(opts->change_kind);
      if (mask.ok()) filter.change_kind_mask = *mask;
    }
    return FollowChanges(follow, filter,
                         [&](uint64_t* last_seq) { return Run(*kind, *opts, last_seq); });
  };
}

const CommandRegistration kReg("query", Setup);

}  // namespace
}  // namespace tagfleet::tools
#endif  // TAGFLEET_HAVE_INVENTORY
