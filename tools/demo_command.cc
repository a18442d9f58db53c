// `tagfleet demo`: the fleet end to end on this machine. Starts the mapper and one agent per
// simulated robot as child processes (build/bin), all on loopback DDS
// (deploy/cyclonedds/loopback.xml), replays a simulated warehouse accelerated, shows live
// progress per robot, then stops the mapper, scores its merged map against ground truth and
// draws it.
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "io/dataset.h"
#include "io/text_file.h"
#include "method/evaluation_output.h"
#include "method/fleet_run_summary.h"
#include "method/method_config.h"
#include "method/trajectory_inputs.h"
#include "sim/simulator.h"
#include "tools/command_registry.h"
#include "tools/demo_credentials.h"
#include "tools/demo_inventory.h"
#include "tools/demo_monitor.h"
#include "tools/demo_process.h"
#include "tools/json_output.h"
#include "transport/security_properties.h"
#ifdef TAGFLEET_HAVE_INVENTORY
#include "services/inventory/inventory_client.h"
#include "transport/participant.h"
#endif

namespace tagfleet::tools {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

struct DemoOptions {
  std::string out = "out/demo-fleet";
  std::string scenario = "warehouse";
  uint64_t seed = 1;
  int robots = 3;
  double rate = 20.0;
  double length_m = 0.0;  // 0: the scenario's default
  std::string calibration;
  uint64_t calibration_seed = 7;
  std::string source = "replay";  // replay | sim
  double timeout_s = 600.0;
  std::string bin;
  int domain = -1;
  bool inventory = true;    // Map tags, run an inventory service, ask it a few questions.
  std::string http_listen;  // The mapper's --http-listen: the live map page (docs/live-map.md).
  bool json = false;        // One JSON document on stdout; the live display goes to stderr.
  bool insecure = false;    // Without DDS Security (development only).

  // Where the live display and the human summary go.
  FILE* human() const { return json ? stderr : stdout; }
};

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void OnInterrupt(int) { g_interrupted = 1; }

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

fs::path SelfDirectory() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : self.parent_path();
}

// Runs one of our own subcommands as a child and waits for it.
Status RunStep(const fs::path& tagfleet, const std::string& name,
               const std::vector<std::string>& args, const fs::path& log) {
  std::vector<std::string> argv = {tagfleet.string()};
  argv.insert(argv.end(), args.begin(), args.end());
  TAGFLEET_ASSIGN_OR_RETURN(ChildProcess child, ChildProcess::Spawn(name, argv, {}, log));
  const std::optional<int> code = child.Wait(milliseconds(30 * 60 * 1000));
  if (code.value_or(1) != 0) {
    return InternalError(fmt::format("{} failed (exit {}); end of {}:\n{}", name, code.value_or(-1),
                                     log.string(), TailOfFile(log, 15)));
  }
  return Status::Ok();
}

// The cached calibration, made once: the loop-closure models from a simulated corridor run, the
// tag detection model from a calibration drive of one robot in the demo's own scenario (its own
// seed and tags, none of the demo's), as a site would calibrate (docs/tag-mapping.md: a corridor
// never shows a warehouse's offsets and distances).
StatusOr<fs::path> EnsureCalibration(const DemoOptions& o, const fs::path& tagfleet,
                                     const fs::path& out, const fs::path& logs) {
  FILE* human = o.human();
  if (!o.calibration.empty()) {
    if (!fs::exists(o.calibration))
      return NotFoundError("--calibration " + o.calibration + ": no such file");
    return fs::path(o.calibration);
  }
  const fs::path cache = out / "cache";
  // Only the model the mapper's defaults use: a few seconds instead of minutes for all nine.
  const method::MethodConfig defaults = method::RecommendedConfig();
  const std::string measure{slam::SimilarityMeasureName(defaults.measure)};
  const std::string theta_d = fmt::format("{}", defaults.theta_d_m);
  // Never the demo's own seed: the drive must not see the tags it is then asked to map.
  const uint64_t site_seed = o.calibration_seed + 100 + (o.calibration_seed + 100 == o.seed);
  const fs::path calibration =
      cache / fmt::format("calibration-corridor-{}-{}-{}m-tags-{}-{}.tfcal", o.calibration_seed,
                          measure, theta_d, o.scenario, site_seed);
  if (fs::exists(calibration)) {
    fmt::print(human, "calibration: {} (cached)\n", calibration.string());
    return calibration;
  }
  fs::create_directories(cache);
  const fs::path corridor = cache / fmt::format("corridor-{}", o.calibration_seed);
  const fs::path site = cache / fmt::format("{}-drive-{}", o.scenario, site_seed);
  fmt::print(
      human,
      "calibration: none cached; simulating a corridor run (seed {}) for the loop-closure models"
      " and a 1500 m {} drive (seed {}) for the tag detection model (first run only)...\n",
      o.calibration_seed, o.scenario, site_seed);
  std::fflush(human);
  if (!fs::exists(corridor / "rfid.jsonl"))
    TAGFLEET_RETURN_IF_ERROR(
        RunStep(tagfleet, "simulate corridor",
                {"simulate", "--scenario", "corridor", "--seed", std::to_string(o.calibration_seed),
                 "--out", corridor.string()},
                logs / "calibration.log"));
  TAGFLEET_RETURN_IF_ERROR(
      RunStep(tagfleet, "simulate calibration drive",
              {"simulate", "--scenario", o.scenario, "--seed", std::to_string(site_seed),
               "--robots", "1", "--length", "1500", "--out", site.string()},
              logs / "calibration.log"));
  const fs::path partial = calibration.string() + ".partial";
  TAGFLEET_RETURN_IF_ERROR(
      RunStep(tagfleet, "calibrate",
              {"calibrate", "--dataset", corridor.string(), "--measure", measure, "--theta-d",
               theta_d, "--tag-training", site.string(), "--out", partial.string()},
              logs / "calibration.log"));
  fs::rename(partial, calibration);
  fmt::print(human, "calibration: wrote {}\n", calibration.string());
  return calibration;
}

std::string FormatCount(uint64_t n) {
  return n >= 100000 ? fmt::format("{:.0f}k", n / 1000.0) : std::to_string(n);
}

#ifdef TAGFLEET_HAVE_AGENT
// "dx=+0.123 m dy=-0.045 m dth=+1.20 deg" out of an agent heartbeat's detail.
std::string CorrectionOf(const transport::StatusMsg* m) {
  if (m == nullptr) return "";
  const size_t at = m->detail.find("correction ");
  return at == std::string::npos ? "-" : m->detail.substr(at + 11);
}

const char* StateName(transport::NodeState s) {
  switch (s) {
    case transport::NodeState::kStarting:
      return "starting";
    case transport::NodeState::kRunning:
      return "running";
    case transport::NodeState::kDegraded:
      return "no mapper";
    case transport::NodeState::kStopping:
      return "done";
  }
  return "?";
}
#endif

struct Table {
  FILE* stream;
  bool tty = isatty(fileno(stream)) != 0;
  size_t lines_drawn = 0;

  void Draw(const std::vector<std::string>& lines) {
    if (tty && lines_drawn > 0) fmt::print(stream, "\x1b[{}F", lines_drawn);
    for (const std::string& l : lines) fmt::print(stream, "{}{}\n", tty ? "\x1b[2K" : "", l);
    lines_drawn = lines.size();
    std::fflush(stream);
  }
};

int Fail(const std::string& message) {
  fmt::print(stderr, "demo: {}\n", message);
  return 1;
}

#ifdef TAGFLEET_HAVE_INVENTORY
// The demo's last act: a few questions to the inventory service, which holds the tag map the
// mapper published, each answer next to the simulator's truth.
int AskInventory(const DemoOptions& o, const io::Dataset& dataset, const fs::path& tags_csv,
                 const slam::Pose2& truth_to_map, nlohmann::ordered_json& doc) {
  FILE* human = o.human();
  fmt::print(human, "\n== inventory ==\n");
  StatusOr<std::vector<transport::TagMapEntryMsg>> tag_map = ReadTagMap(tags_csv);
  if (!tag_map.ok()) return Fail("inventory: " + tag_map.status().message());
  if (tag_map->empty()) return Fail("inventory: " + tags_csv.string() + ": no tags");
  const std::vector<transport::TagMapEntryMsg> picked = PickDemoTags(*tag_map, 3, 2);
  auto participant = transport::Participant::Create(transport::Domain::FromFlag(o.domain));
  if (!participant.ok()) return Fail("inventory: " + participant.status().ToString());
  StatusOr<inventory::InventoryClient> client = inventory::InventoryClient::Create(*participant);
  if (!client.ok()) return Fail("inventory: " + client.status().ToString());
  auto ask = [&](transport::InventoryRequestMsg request,
                 const std::string& text) -> StatusOr<transport::InventoryReplyMsg> {
    TAGFLEET_ASSIGN_OR_RETURN(transport::InventoryReplyMsg reply,
                              client->Query(request, milliseconds(20000)));
    if (reply.status != transport::ReplyStatus::kOk)
      return UnavailableError(text + ": " + reply.message);
    return reply;
  };
  fmt::print(human, "{:<34} {:>15} {:>15} {:>7} {:>8} {:>6}  {}\n", "query", "answer (x, y)",
             "truth (x, y)", "error", "95% r", "reads", "last seen");
  size_t inside = 0, asked = 0;
  nlohmann::ordered_json answers = nlohmann::ordered_json::array();
  auto show = [&](const DemoQueryCheck& c) {
    ++asked;
    inside += c.inside();
    answers.push_back({{"query", c.query},
                       {"epc", c.answer.epc.ToString()},
                       {"x_m", c.answer.x_m},
                       {"y_m", c.answer.y_m},
                       {"truth_x_m", c.truth_x_m},
                       {"truth_y_m", c.truth_y_m},
                       {"error_m", c.error_m},
                       {"radius95_m", c.radius95_m},
                       {"inside_95", c.inside()},
                       {"n_reads", c.answer.n_reads},
                       {"last_seen_s", c.answer.last_seen_s},
                       {"last_robot", c.answer.last_robot}});
    fmt::print(human, "{:<34} {:>15} {:>15} {:>6.2f}m {:>7.2f}m {:>6}  {:.0f} s by {}{}\n", c.query,
               fmt::format("({:.2f}, {:.2f})", c.answer.x_m, c.answer.y_m),
               fmt::format("({:.2f}, {:.2f})", c.truth_x_m, c.truth_y_m), c.error_m, c.radius95_m,
               c.answer.n_reads, c.answer.last_seen_s, c.answer.last_robot,
               c.inside() ? "" : "  (outside its 95 % radius)");
  };
  for (const transport::TagMapEntryMsg& tag : picked) {
    transport::InventoryRequestMsg q;
    q.kind = transport::QueryKind::kWhere;
    q.epc = tag.epc;
    const std::string text = "where " + tag.epc.ToString();
    StatusOr<transport::InventoryReplyMsg> reply = ask(q, text);
    if (!reply.ok()) return Fail("inventory: " + reply.status().message());
    if (reply->results.size() != 1) return Fail("inventory: " + text + ": no single result");
    StatusOr<DemoQueryCheck> c = CheckAgainstTruth(text, reply->results[0], dataset, truth_to_map);
    if (!c.ok()) return Fail("inventory: " + c.status().message());
    show(*c);
  }
  // What is near the best-read tag: the nearest few, each against its truth.
  const transport::TagMapEntryMsg& first = picked.front();
  transport::InventoryRequestMsg near;
  near.kind = transport::QueryKind::kNear;
  near.x_m = first.x_m;
  near.y_m = first.y_m;
  near.radius_m = 1.0;
  near.limit = 3;
  const std::string near_text = fmt::format("near ({:.1f}, {:.1f}) 1 m", first.x_m, first.y_m);
  StatusOr<transport::InventoryReplyMsg> reply = ask(near, near_text);
  if (!reply.ok()) return Fail("inventory: " + reply.status().message());
  for (size_t i = 0; i < reply->results.size(); ++i) {
    StatusOr<DemoQueryCheck> c = CheckAgainstTruth(fmt::format("{} #{}", near_text, i + 1),
                                                   reply->results[i], dataset, truth_to_map);
    if (!c.ok()) return Fail("inventory: " + c.status().message());
    show(*c);
  }
  transport::InventoryRequestMsg unknown;
  unknown.kind = transport::QueryKind::kWhere;
  unknown.epc = *slam::Epc::Parse("FFFFFFFFFFFFFFFFFFFFFFFF");
  StatusOr<transport::InventoryReplyMsg> missing = client->Query(unknown, milliseconds(20000));
  if (!missing.ok()) return Fail("inventory: " + missing.status().message());
  const bool unknown_not_found = missing->status == transport::ReplyStatus::kNotFound;
  fmt::print(human, "{:<34} {}\n", "where FFFFFFFFFFFFFFFFFFFFFFFF",
             unknown_not_found ? "not seen (as expected)" : missing->message);
  fmt::print(
      human,
      "{} of {} answers within their 95 % radius of the truth (truth moved into the map frame by "
      "the trajectory's joint alignment)\n",
      inside, asked);
  const method::TagErrorMetrics whole = CompareTagMap(*tag_map, dataset, truth_to_map.Inverse());
  fmt::print(human,
             "the whole tag map ({}): {} tags, error mean {:.2f} m, median {:.2f} m, p90 {:.2f} m; "
             "inside the 95 % ellipse {:.1f} %\n",
             tags_csv.string(), whole.num_compared, whole.mean_m, whole.median_m, whole.p90_m,
             100.0 * whole.inside_95);
  doc["inventory"] = {{"answers", std::move(answers)},
                      {"asked", asked},
                      {"inside_95", inside},
                      {"unknown_epc_not_found", unknown_not_found},
                      {"tag_map_file", tags_csv.string()},
                      {"tag_map", method::TagErrorJson(whole, /*aligned=*/true)}};
  return 0;
}
#endif

// The --json document's scenario, ingestion and error parts (docs/fleet.md, "`tagfleet demo`").
nlohmann::ordered_json SummaryJson(const DemoOptions& o, const method::FleetRunSummary& summary,
                                   const io::Dataset& dataset, double duration_s) {
  nlohmann::ordered_json robots = nlohmann::ordered_json::array();
  for (const method::IngestionCheck& c : summary.ingestion) {
    nlohmann::ordered_json r = {{"robot", c.robot},     {"inquiries", c.inquiries},
                                {"nodes", c.nodes},     {"exactly_once", c.exact()},
                                {"missing", c.missing}, {"unexpected", c.unexpected}};
    for (const auto& e : summary.odometry.robots)
      if (e.robot == c.robot) r["odometry_mean_m"] = e.stats.mean_m;
    for (const auto& e : summary.estimate.robots) {
      if (e.robot == c.robot) {
        r["estimate_mean_m"] = e.stats.mean_m;
        r["joint_mean_m"] = e.joint_stats.mean_m;
      }
    }
    robots.push_back(std::move(r));
  }
  return {{"scenario", o.scenario},
          {"seed", o.seed},
          {"robots", summary.ingestion.size()},
          {"rate", o.rate},
          {"source", o.source},
          {"secured", !o.insecure},
          {"dataset",
           {{"inquiries", dataset.inquiries.size()},
            {"odometry", dataset.odometry.size()},
            {"duration_s", duration_s}}},
          {"exactly_once", summary.exactly_once()},
          {"per_robot", std::move(robots)},
          {"fleet",
           {{"odometry_mean_m", summary.odometry.pooled.mean_m},
            {"estimate_mean_m", summary.estimate.pooled.mean_m},
            {"joint_mean_m", summary.estimate.joint.mean_m},
            {"joint", ToJson(summary.estimate.joint)}}}};
}

int RunDemo(const DemoOptions& o) {
#ifndef TAGFLEET_HAVE_AGENT
  (void)o;
  return Fail("this tagfleet was built without Cyclone DDS, so there is no agent or mapper");
#else
  FILE* human = o.human();
  const auto t_start = Clock::now();
  const fs::path bin = o.bin.empty() ? SelfDirectory() : fs::path(o.bin);
  const fs::path tagfleet = bin / "tagfleet", mapper_exe = bin / "tagfleet-mapper",
                 agent_exe = bin / "tagfleet-agent";
  for (const fs::path& p : {tagfleet, mapper_exe, agent_exe}) {
    if (access(p.c_str(), X_OK) != 0) {
      return Fail(p.string() + " is missing: build everything first (bash scripts/build.sh)");
    }
  }
  // Every DDS process of the demo, this one included, talks over loopback only.
  const std::optional<fs::path> loopback = FindDeployFile(bin, "cyclonedds/loopback.xml");
  if (!loopback) return Fail("cannot find deploy/cyclonedds/loopback.xml");
  const std::string uri = "file://" + loopback->string();
  if (const char* old = std::getenv("CYCLONEDDS_URI"); old != nullptr && uri != old) {
    fmt::print(stderr, "demo: CYCLONEDDS_URI={} replaced by {} (the demo runs on loopback)\n", old,
               uri);
  }
  setenv("CYCLONEDDS_URI", uri.c_str(), 1);

  const fs::path out = fs::absolute(o.out);
  const fs::path logs = out / "logs", data = out / "data";
  const fs::path dataset_dir = out / fmt::format("{}-{}", o.scenario, o.seed);
  std::error_code ec;
  fs::remove_all(data, ec);
  fs::remove_all(logs, ec);
  fs::create_directories(logs);

  fmt::print(human,
             "tagfleet demo: mapper + {} robot agents, {} (seed {}), {}x real time, loopback DDS\n",
             o.robots, o.scenario, o.seed, o.rate);
  fmt::print(human, "output: {}\n", out.string());
  StatusOr<fs::path> calibration = EnsureCalibration(o, tagfleet, out, logs);
  if (!calibration.ok()) return Fail(calibration.status().message());

  // The run itself, simulated here for its ground truth and written as a dataset folder that
  // the agents replay (with --source sim each agent simulates its robot in-process instead).
  sim::SimulationOptions sim_options;
  sim_options.scenario = o.scenario;
  sim_options.seed = o.seed;
  sim_options.robots = o.robots;
  if (o.length_m > 0.0) sim_options.length_m = o.length_m;
  StatusOr<sim::SimulationResult> simulated = sim::Simulate(sim_options);
  if (!simulated.ok()) return Fail("simulating: " + simulated.status().ToString());
  if (const Status s = io::WriteDataset(simulated->dataset, dataset_dir); !s.ok()) {
    return Fail("writing " + dataset_dir.string() + ": " + s.ToString());
  }
  const io::Dataset& dataset = simulated->dataset;
  double duration_s = 0.0;
  for (const auto& r : simulated->summary.robots) duration_s = std::max(duration_s, r.duration_s);
  fmt::print(human,
             "dataset: {} ({} robots, {} inquiries, {:.0f} s of driving: about {:.0f} s at {}x)\n",
             dataset_dir.string(), simulated->summary.robots.size(), dataset.inquiries.size(),
             duration_s, o.rate > 0 ? duration_s / o.rate : 0.0, o.rate);

  // DDS Security (docs/security.md): each process with an identity of its own, this one (the
  // status monitor and the inventory questions) as the operator.
  std::optional<fs::path> identities;
  auto identity_env = [&](const std::string& name) {
    return identities ? std::vector<std::string>{std::string(transport::kIdentityEnv) + "=" +
                                                 (*identities / name).string()}
                      : std::vector<std::string>{};
  };
  if (o.insecure) {
    unsetenv(transport::kIdentityEnv);  // Not even an identity inherited from the caller.
    fmt::print(stderr,
               "demo: --insecure: DDS Security is off, so any process that reaches loopback "
               "could join this fleet and publish as any robot\n");
  } else {
    StatusOr<fs::path> made =
        EnsureDemoCredentials(bin, out / "credentials", dataset.Robots(), logs / "credentials.log");
    if (!made.ok()) return Fail(made.status().message());
    identities = *made;
    setenv(transport::kIdentityEnv, (*identities / kDemoOperatorIdentity).c_str(), 1);
    fmt::print(human, "DDS Security: on, throwaway credentials in {}\n",
               (out / "credentials").string());
  }

  const transport::Domain domain = transport::Domain::FromFlag(o.domain);
  StatusOr<std::unique_ptr<StatusMonitor>> monitor = StatusMonitor::Create(domain);
  if (!monitor.ok()) return Fail("status monitor: " + monitor.status().ToString());

  std::signal(SIGINT, OnInterrupt);
  std::signal(SIGTERM, OnInterrupt);
  const std::string domain_arg = std::to_string(o.domain);
#ifndef TAGFLEET_HAVE_INVENTORY
  const bool inventory = false;
#else
  const bool inventory = o.inventory;
#endif
  const fs::path inventory_exe = bin / "tagfleet-inventory";
  if (inventory && access(inventory_exe.c_str(), X_OK) != 0)
    return Fail(inventory_exe.string() + " is missing: build everything first, or --no-inventory");
  std::vector<std::string> mapper_argv = {mapper_exe.string(), "--data", data.string(),
                                          "--calibration", calibration->string()};
  if (inventory) {
    // One tag map round, at shutdown along the final trajectories: the robots stream 20 times
    // faster than real time, and a round while they do would be superseded by the next
    // correction. The live map page, though, is there to watch the tags appear.
    mapper_argv.insert(mapper_argv.end(),
                       {"--tag-map-period-s", o.http_listen.empty() ? "3600" : "2"});
  } else {
    mapper_argv.push_back("--no-tags");
  }
  if (o.domain >= 0) mapper_argv.insert(mapper_argv.end(), {"--domain", domain_arg});
  const fs::path port_file = logs / "mapper-http.port";
  if (!o.http_listen.empty()) {
    mapper_argv.insert(mapper_argv.end(),
                       {"--http-listen", o.http_listen, "--http-port-file", port_file.string()});
  }
  StatusOr<ChildProcess> mapper = ChildProcess::Spawn(
      "mapper", mapper_argv, identity_env(kDemoMapperIdentity), logs / "mapper.log");
  if (!mapper.ok()) return Fail(mapper.status().message());
  if (!o.http_listen.empty()) {
    // The mapper writes the port once it listens (before it takes any data).
    std::optional<std::string> port;
    for (int i = 0; i < 200 && !port; ++i) {
      if (StatusOr<std::string> text = io::ReadTextFile(port_file); text.ok() && !text->empty())
        port = text->substr(0, text->find('\n'));
      else
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (!port)
      return Fail("the mapper did not start its HTTP server: see " +
                  (logs / "mapper.log").string());
    const std::string host = o.http_listen.substr(0, o.http_listen.rfind(':'));
    fmt::print(human, "live map: http://{}:{}/\n", host, *port);
  }

  std::optional<ChildProcess> inventory_service;
  if (inventory) {
    std::vector<std::string> argv = {inventory_exe.string(), "--name", "demo-inventory"};
    if (o.domain >= 0) argv.insert(argv.end(), {"--domain", domain_arg});
    StatusOr<ChildProcess> child = ChildProcess::Spawn(
        "inventory", argv, identity_env(kDemoInventoryIdentity), logs / "inventory.log");
    if (!child.ok()) return Fail(child.status().message());
    inventory_service.emplace(std::move(*child));
  }

  const auto t_stream = Clock::now();
  std::vector<ChildProcess> agents;
  std::vector<std::string> robots = dataset.Robots();
  const std::string source = o.source == "sim" && o.length_m <= 0.0
                                 ? fmt::format("sim:{}:{}", o.scenario, o.seed)
                                 : "replay:" + dataset_dir.string();
  for (const std::string& robot : robots) {
    std::vector<std::string> argv = {agent_exe.string(),
                                     "--robot",
                                     robot,
                                     "--source",
                                     source,
                                     "--rate",
                                     fmt::format("{}", o.rate),
                                     "--timeout-s",
                                     fmt::format("{}", o.timeout_s)};
    if (o.domain >= 0) argv.insert(argv.end(), {"--domain", domain_arg});
    StatusOr<ChildProcess> agent = ChildProcess::Spawn("agent " + robot, argv, identity_env(robot),
                                                       logs / ("agent-" + robot + ".log"));
    if (!agent.ok()) return Fail(agent.status().message());
    agents.push_back(std::move(*agent));
  }
  fmt::print(human, "started mapper (pid {}) and agents {} ({}); logs in {}\n\n", mapper->pid(),
             fmt::join(robots, ", "), source.substr(0, source.find(':')), logs.string());

  // Live table until every agent has exited.
  Table table{human};
  const auto deadline = t_stream + milliseconds(static_cast<int64_t>(o.timeout_s * 1000 + 30000));
  auto next_draw = Clock::now();
  const milliseconds period = table.tty ? milliseconds(1000) : milliseconds(5000);
  std::optional<Clock::time_point> t_all_acked;
  while (true) {
    (*monitor)->Poll();
    const bool running =
        std::any_of(agents.begin(), agents.end(), [](ChildProcess& a) { return a.Running(); });
    if (!running && !t_all_acked) t_all_acked = Clock::now();
    const auto now = Clock::now();
    if (now >= next_draw || !running) {
      const transport::StatusMsg* m = (*monitor)->Latest("mapper");
      std::vector<std::string> lines;
      lines.push_back(fmt::format(
          "t={:5.1f}s  mapper: {} inquiries, {} nodes, {} loop closures, {} frame(s), graph v{}, "
          "rejected {}",
          Seconds(now - t_stream),
          FormatCount(StatusMonitor::CounterOr0(m, transport::counters::kInquiriesApplied)),
          FormatCount(StatusMonitor::CounterOr0(m, transport::counters::kNodes)),
          StatusMonitor::CounterOr0(m, transport::counters::kLoopClosures),
          StatusMonitor::CounterOr0(m, transport::counters::kFrames),
          StatusMonitor::CounterOr0(m, transport::counters::kGraphVersion),
          StatusMonitor::CounterOr0(m, transport::counters::kRejectedTotal)));
      lines.push_back(fmt::format("  {:<6} {:>15} {:>8} {:>7}  {:<9}  {}", "robot", "sent/total",
                                  "acked", "resent", "state", "correction (map - odometry)"));
      for (const std::string& robot : robots) {
        const transport::StatusMsg* a = (*monitor)->Latest("agent-" + robot);
        lines.push_back(fmt::format(
            "  {:<6} {:>15} {:>8} {:>7}  {:<9}  {}", robot,
            fmt::format("{}/{}", StatusMonitor::CounterOr0(a, transport::counters::kSentSeq),
                        StatusMonitor::CounterOr0(a, transport::counters::kTotalMessages)),
            StatusMonitor::CounterOr0(a, transport::counters::kAckedSeq),
            StatusMonitor::CounterOr0(a, transport::counters::kResends),
            a ? StateName(a->state) : "waiting", CorrectionOf(a)));
      }
      table.Draw(lines);
      next_draw = now + period;
    }
    if (!running) break;
    if (g_interrupted) {
      fmt::print(human, "\ninterrupted: stopping the agents and the mapper\n");
      for (ChildProcess& a : agents) a.Stop(milliseconds(3000));
      mapper->Stop(milliseconds(10000));
      if (inventory_service) inventory_service->Stop(milliseconds(3000));
      return 130;
    }
    if (now > deadline) {
      fmt::print(human, "\ntimeout: the agents did not finish in {:.0f} s\n", o.timeout_s);
      break;
    }
    if (!mapper->Running()) {
      return Fail(fmt::format("the mapper exited (code {}) while the agents ran; end of {}:\n{}",
                              mapper->exit_code().value_or(-1), mapper->log().string(),
                              TailOfFile(mapper->log(), 20)));
    }
    std::this_thread::sleep_for(milliseconds(100));
  }
  bool agents_ok = true;
  for (ChildProcess& a : agents) {
    const int code = a.Running() ? a.Stop(milliseconds(3000)) : a.exit_code().value_or(1);
    if (code != 0) {
      agents_ok = false;
      fmt::print(stderr, "demo: {} exited with {}; end of {}:\n{}", a.name(), code,
                 a.log().string(), TailOfFile(a.log(), 10));
    }
  }
  const double stream_s = Seconds(t_all_acked.value_or(Clock::now()) - t_stream);
  const transport::StatusMsg* final_status = (*monitor)->Latest("mapper");
  const uint64_t closures =
      StatusMonitor::CounterOr0(final_status, transport::counters::kLoopClosures);
  const uint64_t frames = StatusMonitor::CounterOr0(final_status, transport::counters::kFrames);

  fmt::print(human, "\nstopping the mapper (SIGTERM: final optimisation, {}{})...\n",
             (data / "estimated.csv").string(),
             inventory ? ", the tag map and " + (data / "tags_estimated.csv").string() : "");
  std::fflush(human);
  const auto t_stop = Clock::now();
  mapper->Signal(SIGTERM);
  const std::optional<int> mapper_code = mapper->Wait(milliseconds(600000));
  if (!mapper_code.has_value()) {
    mapper->Stop(milliseconds(1000));
    return Fail("the mapper did not stop within 600 s of SIGTERM");
  }
  if (*mapper_code != 0) {
    return Fail(fmt::format("the mapper exited with {}; end of {}:\n{}", *mapper_code,
                            mapper->log().string(), TailOfFile(mapper->log(), 20)));
  }
  const double final_s = Seconds(Clock::now() - t_stop);
  StatusOr<std::vector<slam::RobotTrajectory>> estimates =
      method::ReadEstimatedTrajectories(data / "estimated.csv");
  if (!estimates.ok()) return Fail(estimates.status().message());

  const method::FleetRunSummary summary = method::SummarizeFleetRun(dataset, *estimates);
  const fs::path svg = out / "merged-map.svg";
  if (const Status s = io::WriteTextFileAtomically(
          svg,
          method::RenderMergedMap(dataset, *estimates, summary,
                                  fmt::format("tagfleet demo: {} robots, {} seed {}, merged map",
                                              robots.size(), o.scenario, o.seed)));
      !s.ok()) {
    return Fail(s.ToString());
  }

  // Summary.
  fmt::print(human, "\n== summary ==\n");
  fmt::print(human, "{:<8} {:>9} {:>7} {:>10}  {:>13} {:>13} {:>13}\n", "robot", "inquiries",
             "nodes", "exact-once", "odometry_m", "estimate_m", "in_joint_map_m");
  for (size_t i = 0; i < summary.ingestion.size(); ++i) {
    const method::IngestionCheck& c = summary.ingestion[i];
    double odo = 0.0, est = 0.0, joint = 0.0;
    for (const auto& r : summary.odometry.robots) {
      if (r.robot == c.robot) odo = r.stats.mean_m;
    }
    for (const auto& r : summary.estimate.robots) {
      if (r.robot == c.robot) {
        est = r.stats.mean_m;
        joint = r.joint_stats.mean_m;
      }
    }
    fmt::print(human, "{:<8} {:>9} {:>7} {:>10}  {:>13.3f} {:>13.3f} {:>13.3f}\n", c.robot,
               c.inquiries, c.nodes,
               c.exact() ? "yes" : fmt::format("NO ({}-/{}+)", c.missing, c.unexpected), odo, est,
               joint);
  }
  fmt::print(human, "{:<8} {:>9} {:>7} {:>10}  {:>13.3f} {:>13.3f} {:>13.3f}\n", "fleet",
             dataset.inquiries.size(), summary.estimate.joint.num_nodes,
             summary.exactly_once() ? "yes" : "NO", summary.odometry.pooled.mean_m,
             summary.estimate.pooled.mean_m, summary.estimate.joint.mean_m);
  fmt::print(
      human,
      "mean Cartesian error per node after rigid alignment to ground truth; odometry: each robot "
      "aligned on its own (pooled); estimate_m: per robot; in_joint_map_m: one alignment for the "
      "whole fleet.\n");
  fmt::print(human,
             "joint error of the merged map {:.3f} m vs odometry {:.3f} m ({:.1f}x better)\n",
             summary.estimate.joint.mean_m, summary.odometry.pooled.mean_m,
             summary.estimate.joint.mean_m > 0
                 ? summary.odometry.pooled.mean_m / summary.estimate.joint.mean_m
                 : 0.0);
  fmt::print(human, "loop closures {} ({}); robots in {} frame(s)\n", closures,
             frames == 1 && robots.size() > 1
                 ? fmt::format("cross-robot: all {} robots joined one map, so at least {}",
                               robots.size(), robots.size() - 1)
                 : std::string("some robots not joined"),
             frames);
  const double inquiries_per_s = stream_s > 0 ? dataset.inquiries.size() / stream_s : 0.0;
  fmt::print(human,
             "throughput: {} inquiries + {} odometry acknowledged in {:.1f} s ({:.0f} inquiries/s, "
             "{:.0f} messages/s; {:.0f}x real time); shutdown (final optimisation{}) {:.1f} s\n",
             dataset.inquiries.size(), dataset.odometry.size(), stream_s, inquiries_per_s,
             stream_s > 0 ? (dataset.inquiries.size() + dataset.odometry.size()) / stream_s : 0.0,
             stream_s > 0 ? duration_s / stream_s : 0.0, inventory ? ", tag map" : "", final_s);
  fmt::print(human, "wrote {} (merged map), {}, logs in {}; total {:.0f} s\n", svg.string(),
             (data / "estimated.csv").string(), logs.string(), Seconds(Clock::now() - t_start));
  nlohmann::ordered_json doc = SummaryJson(o, summary, dataset, duration_s);
  doc["run"] = {{"stream_s", stream_s},
                {"inquiries_per_s", inquiries_per_s},
                {"real_time_factor", stream_s > 0 ? duration_s / stream_s : 0.0},
                {"shutdown_s", final_s},
                {"total_s", Seconds(Clock::now() - t_start)},
                {"loop_closures", closures},
                {"frames", frames},
                {"agents_ok", agents_ok}};
  doc["files"] = {{"out", out.string()},
                  {"estimated", (data / "estimated.csv").string()},
                  {"merged_map_svg", svg.string()},
                  {"logs", logs.string()}};
  int code = 0;
#ifdef TAGFLEET_HAVE_INVENTORY
  if (inventory_service) {
    code = AskInventory(o, dataset, data / "tags_estimated.csv",
                        summary.estimate.joint_alignment.Inverse(), doc);
    inventory_service->Stop(milliseconds(3000));
  }
#endif
  doc["ok"] = code == 0 && agents_ok && summary.exactly_once();
  if (o.json) PrintJson(doc);
  if (!agents_ok) return Fail("an agent failed (see above)");
  if (!summary.exactly_once()) return Fail("ingestion was not exactly once (see the table)");
  return code;
#endif
}

const CommandRegistration kReg("demo", [](CLI::App& app) {
  app.description(
      "The fleet end to end on this machine: the mapper and one agent per robot as separate "
      "processes over loopback DDS, a simulated warehouse replayed accelerated, live progress, "
      "and a summary (errors per robot and of the merged map, closures, throughput) with an SVG "
      "of the merged map; then the tag map and an inventory service, asked where a few tags "
      "are, each answer next to the simulator's truth.");
  auto o = std::make_shared<DemoOptions>();
  app.add_option("--out", o->out, "Output folder (data, logs, dataset, SVG; cache kept)")
      ->capture_default_str();
  app.add_option("--scenario", o->scenario, "Simulated environment")
      ->capture_default_str()
      ->check(CLI::IsMember(sim::ScenarioNames()));
  app.add_option("--seed", o->seed, "Simulation seed")->capture_default_str();
  app.add_option("--robots", o->robots, "Robots (one agent each)")
      ->capture_default_str()
      ->check(CLI::Range(1, 20));
  app.add_option("--rate", o->rate, "Replay speed: stream seconds per wall second (0: unpaced)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 10000.0));
  app.add_option("--length", o->length_m,
                 "Driving length per robot in metres (default: scenario's)")
      ->check(CLI::Range(10.0, 100000.0));
  app.add_option("--calibration", o->calibration,
                 "Calibration file (default: made once, cached in OUT/cache: loop-closure models "
                 "from a simulated corridor, the tag detection model from a 1500 m drive in the "
                 "scenario)");
  app.add_option("--source", o->source, "Agents replay the dataset (replay) or simulate (sim)")
      ->capture_default_str()
      ->check(CLI::IsMember({"replay", "sim"}));
  app.add_option("--timeout-s", o->timeout_s, "Give the agents this long to finish")
      ->capture_default_str();
  app.add_option("--bin", o->bin,
                 "Folder of tagfleet-mapper and tagfleet-agent (default: this "
                 "executable's)");
  app.add_option("--domain", o->domain, "DDS domain id (default: Cyclone's default)")
      ->check(CLI::Range(0, 230));
  app.add_flag("--inventory,!--no-inventory", o->inventory,
               "Map the tags at the end, run an inventory service and ask it a few questions "
               "(default), or only the trajectories")
      ->capture_default_str();
  app.add_flag("--json", o->json,
               "Print the summary as one JSON document on stdout; the live display and the "
               "human summary go to stderr");
  app.add_flag("--insecure", o->insecure,
               "Run without DDS Security (development only: every process warns). By default "
               "the demo makes throwaway credentials in OUT/credentials at its first run "
               "(deploy/security/make-credentials.sh, needs openssl) and runs every process "
               "secured");
  app.add_option("--http-listen", o->http_listen,
                 "Let the mapper serve the live map page on HOST:PORT (port 0: any free port; the "
                 "demo prints the URL), e.g. 127.0.0.1:8080");
  return [o]() -> int { return RunDemo(*o); };
});

}  // namespace
}  // namespace tagfleet::tools
