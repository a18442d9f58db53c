#include "services/mapper/mapper_options.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <string>

#include "common/cli.h"
#include "http/listen_address.h"
#include "method/method_config.h"
#include "method/method_config_schema.h"
#include "transport/wire_limits.h"

namespace tagfleet::mapper {
namespace {

int SecondsToMs(double s) { return static_cast<int>(std::lround(s * 1e3)); }
double MsToSeconds(int ms) { return ms / 1e3; }
// A deprecated milliseconds flag's text as seconds; text that is not a number passes unchanged,
// so that parsing it as seconds fails with CLI11's own message.
std::string MsTextToSeconds(const std::string& ms) {
  char* end = nullptr;
  const double v = std::strtod(ms.c_str(), &end);
  if (ms.empty() || end != ms.c_str() + ms.size()) return ms;
  return fmt::format("{}", v / 1e3);
}

}  // namespace

Status MapperOptions::Validate() const {
  if (data_dir.empty()) return InvalidArgumentError("--data is required");
  TAGFLEET_RETURN_IF_ERROR(config.Validate());
  if (dds_domain < -1 || dds_domain > transport::Domain::kMaxId)
    return InvalidArgumentError("--domain must lie in 0..232 (or -1 for the default)");
  if (reorder_buffer == 0) return InvalidArgumentError("--reorder-buffer must be > 0");
  if (max_robots == 0 || max_robots > 4096)
    return InvalidArgumentError("--max-robots must lie in 1..4096");
  if (max_held_mib == 0 || max_held_mib > 65536)
    return InvalidArgumentError("--max-held-mib must lie in 1..65536");
  TAGFLEET_RETURN_IF_ERROR(robot_limits.Validate());
  if (!(sync_interval_s > 0.0) || !std::isfinite(sync_interval_s))
    return InvalidArgumentError("--sync-interval-ms must be > 0 ms");
  if (!(optimize_period_s >= 0.0) || !std::isfinite(optimize_period_s))
    return InvalidArgumentError("--optimize-period-ms must be >= 0 ms");
  if (!(optimize_budget_s > 0.0) || !std::isfinite(optimize_budget_s))
    return InvalidArgumentError("--optimize-budget-s must be > 0");
  if (optimize_iterations <= 0) return InvalidArgumentError("--optimize-iterations must be > 0");
  if (!(tag_map_period_s >= 0.05) || !std::isfinite(tag_map_period_s))
    return InvalidArgumentError("--tag-map-period-s must be >= 0.05");
  if (tag_change_passes < 0 || tag_change_passes > 100)
    return InvalidArgumentError("--tag-change-passes must be in 0..100");
  if (!(final_budget_s >= 0.0) || !std::isfinite(final_budget_s))
    return InvalidArgumentError("--final-budget-s must be >= 0");
  if (!(status_period_s > 0.0) || !std::isfinite(status_period_s))
    return InvalidArgumentError("--status-period-s must be > 0");
  if (!(log_period_s > 0.0)) return InvalidArgumentError("--log-period-s must be > 0");
  if (!(snapshot_interval_s >= 0.0))
    return InvalidArgumentError("--snapshot-interval-s must be >= 0");
  if (!http_listen.empty()) {
    if (const auto listen = http::ParseListenAddress(http_listen); !listen.ok())
      return listen.status().WithContext("--http-listen");
  }
  if (!http_port_file.empty() && http_listen.empty())
    return InvalidArgumentError("--http-port-file needs --http-listen");
  return Status::Ok();
}

void AddMapperOptions(CLI::App& app, MapperOptions* o, MapperCli* cli) {
  app.add_option("--data", o->data_dir,
                 "Data directory: the store (db/), mapper.json, calibration.tfcal, estimated.csv")
      ->required();
  app.add_option("--calibration", o->calibration_path,
                 "Calibration file (tagfleet calibrate); required at the first start, copied to "
                 "DATA/calibration.tfcal");
  app.add_flag("--force", o->force,
               "Restart with options or a calibration that differ from those recorded in DATA");

  // Every field of mapper.json has its flag (MapperConfigSchema: the method's flags as evaluate
  // has them, antennas, start poses and their sigmas).
  method::AddFlags(app, MapperConfigSchema(), o->config, cli->flags);
  method::AddDeprecatedMethodNames(app);

  app.add_option("--domain", o->dds_domain, "DDS domain id (-1: Cyclone's default)")
      ->capture_default_str();
  app.add_option("--partition", o->partition, "DDS partition of every topic (empty: none)");
  tagfleet::cli::AddDeprecatedName(
      app,
      app.add_option("--name", o->node_name, "Node id of the status heartbeat")
          ->capture_default_str(),
      "--node-name");
  app.add_option("--max-reads-per-antenna", o->limits.max_reads_per_antenna,
                 "Inquiries with more tag reads on one antenna are rejected")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--reorder-buffer", o->reorder_buffer,
                 "Messages held per robot ahead of a seq gap")
      ->capture_default_str();
  app.add_option("--max-held-mib", o->max_held_mib,
                 "MiB the messages held per robot ahead of a seq gap may take")
      ->capture_default_str();
  app.add_option("--max-robots", o->max_robots, "Robots served at most")->capture_default_str();
  app.add_option("--max-new-tags-per-s", o->robot_limits.new_tags_per_s,
                 "EPCs never received before that one robot may add per second, sustained; an "
                 "inquiry beyond is refused until the budget refills (0: no limit)")
      ->capture_default_str();
  app.add_option("--new-tags-burst", o->robot_limits.new_tags_burst,
                 "New EPCs one robot may add at once")
      ->capture_default_str();
  app.add_option("--max-inquiries-per-s", o->robot_limits.inquiries_per_s,
                 "Inquiries one robot may send per second, resends included, sustained (0: no "
                 "limit)")
      ->capture_default_str();
  app.add_option("--inquiry-burst", o->robot_limits.inquiry_burst,
                 "Inquiries one robot may send at once")
      ->capture_default_str();
  // The options hold seconds; these flags take milliseconds (FinishMapperOptions converts).
  cli->sync_interval_ms = SecondsToMs(o->sync_interval_s);
  cli->optimize_period_ms = SecondsToMs(o->optimize_period_s);
  app.add_option("--sync-interval-ms", cli->sync_interval_ms,
                 "Group commit interval of the store in milliseconds (acks follow each sync)")
      ->capture_default_str();
  app.add_option("--optimize-period-ms", cli->optimize_period_ms,
                 "Pause between background optimisation rounds in milliseconds")
      ->capture_default_str();
  app.add_option("--optimize-budget-s", o->optimize_budget_s,
                 "Wall-clock budget of one background round")
      ->capture_default_str();
  app.add_option("--optimize-iterations", o->optimize_iterations,
                 "Iterations of one background round at most")
      ->capture_default_str();
  app.add_option("--final-budget-s", o->final_budget_s,
                 "Wall-clock budget of the final optimisation at shutdown (0: none)")
      ->capture_default_str();
  app.add_flag("--publish-own-frames", o->publish_own_frames,
               "Also publish trajectories of robots that have not joined the map frame");
  app.add_option("--trajectory-nodes", o->trajectory_nodes,
                 "Poses per published trajectory after a round: the newest ones (0: the latest "
                 "pose only); the whole trajectory is on the HTTP API and in tagfleet export")
      ->capture_default_str()
      ->check(CLI::Range(size_t{0}, transport::kMaxTrajectoryNodes));
  app.add_flag("--final-rebuild,!--no-final-rebuild", o->final_rebuild,
               "Rebuild the graph from the store in evaluate's order before the final "
               "optimisation (default), or solve the live graph as it stands")
      ->capture_default_str();
  app.add_flag("--no-tags", o->no_tags,
               "Do not map tags: no tag map on tagfleet/tag_map while running, no "
               "DATA/tags_estimated.csv at shutdown");
  app.add_option("--tag-map-period-s", o->tag_map_period_s,
                 "Pause between rounds of the running tag map (tags near new or moved "
                 "inquiries are recomputed and published)")
      ->check(CLI::Range(0.05, 3600.0))
      ->capture_default_str();
  app.add_option("--tag-change-passes", o->tag_change_passes,
                 "Running tag map: a tag is reported missing after this many passes that would "
                 "have read it (probability >= 0.9) did not, and appeared after as many before "
                 "its first read; moves are detected too; 0 = no change detection")
      ->check(CLI::Range(0, 100))
      ->capture_default_str();
  app.add_option("--site-plan", o->site_plan,
                 "The site's storage plan for the tag map (layout.csv: kind,x0,y0,x1,y1; every "
                 "kind but wall holds goods) in the map frame, which --start-pose fixes: tags are "
                 "taken to lie on or next to it")
      ->check(CLI::ExistingFile);
  app.add_option("--http-listen", o->http_listen,
                 "Serve HTTP on HOST:PORT (port 0: any free port): the live map page at / "
                 "(docs/live-map.md); off by default");
  app.add_option("--http-port-file", o->http_port_file,
                 "Write the bound HTTP port to this file once listening (for --http-listen "
                 "HOST:0)");
  tagfleet::cli::AddDeprecatedName(
      app,
      app.add_option("--status-period-s", o->status_period_s, "Status heartbeat period")
          ->capture_default_str(),
      "--status-period-ms", [](const std::string& ms) { return MsTextToSeconds(ms); });
  app.add_option("--log-period-s", o->log_period_s, "Progress log period")->capture_default_str();
  app.add_option("--snapshot-interval-s", o->snapshot_interval_s,
                 "Store snapshot interval (bounds recovery time; 0: never)")
      ->capture_default_str();
}

Status FinishMapperOptions(const MapperCli& cli, MapperOptions* o) {
  o->given = cli.flags.Given();
  method::ApplyVariantDefaults(o->config.method, o->given);
  o->sync_interval_s = MsToSeconds(cli.sync_interval_ms);
  o->optimize_period_s = MsToSeconds(cli.optimize_period_ms);
  return o->Validate();
}

}  // namespace tagfleet::mapper
