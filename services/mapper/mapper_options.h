#ifndef TAGFLEET_SERVICES_MAPPER_MAPPER_OPTIONS_H_
#define TAGFLEET_SERVICES_MAPPER_MAPPER_OPTIONS_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <set>
#include <string>

#include "common/status.h"
#include "method/config_schema.h"
#include "services/mapper/mapper_config.h"
#include "services/mapper/robot_limits.h"
#include "slam/tagmap/tag_map.h"
#include "transport/domain.h"
#include "transport/rejection.h"

namespace tagfleet::mapper {

// Everything `tagfleet-mapper` is started with. `config` decides the results and is recorded in
// DATA/mapper.json; the rest is how the service runs and may change between starts.
struct MapperOptions {
  std::string data_dir;
  // Required at the first start (copied to DATA/calibration.tfcal); later optional.
  std::string calibration_path;
  MapperConfig config;
  // Names of the `config` fields given on the command line (mapper.json keys); on a restart the
  // others come from DATA/mapper.json, and a given one that differs is refused unless `force`.
  std::set<std::string> given;
  bool force = false;

  // DDS
  int dds_domain = -1;  // -1: Cyclone's default domain.
  std::string partition;
  std::string node_name = "mapper";  // Status heartbeat id.
  // Receiver limits of the inquiry and odometry subscribers (a sample beyond them is rejected).
  transport::ValidationLimits limits;

  // Ingest
  size_t reorder_buffer = 2048;  // Messages held ahead of a gap, per robot.
  size_t max_held_mib = 32;      // Their bytes, per robot (IngestSequencer::Options).
  size_t max_robots = 1024;
  // Budgets of new EPCs and inquiries per robot (robot_limits.h); max_robots is taken from above.
  RobotLimitOptions robot_limits;
  double sync_interval_s = 0.010;  // Group commit of the store; acks follow each sync.

  // Background optimisation
  double optimize_period_s = 0.2;  // At least this long from the end of one round to the next.
  double optimize_budget_s = 0.5;  // Ceres wall-clock budget per round.
  int optimize_iterations = 20;    // Iterations per round at most.
  double final_budget_s = 0.0;     // Final optimisation at shutdown; 0: no time limit.
  // Rebuild the graph from the store before the final optimisation (MapperCore::FinalOptimize):
  // the result then equals `tagfleet evaluate`'s, whatever the arrival order was. Costs one
  // replay (loop-closure detection over every stored inquiry again).
  bool final_rebuild = true;
  bool publish_own_frames = false;  // Also publish robots that have not joined the map frame.
  // Poses per trajectory sample after a round: the newest ones, so that a round's messages do
  // not grow with the hours of history (docs/wire-protocol.md, "Trajectory"); the whole
  // trajectory is on the HTTP API (kTrajectoriesPath) and in `tagfleet export`.
  size_t trajectory_nodes = 256;
  // Skip DATA/tags_estimated.csv at shutdown: tag mapping walks every inquiry against the
  // detection model and can take minutes on a long run, after estimated.csv is already written.
  bool no_tags = false;
  // Pause between rounds of the running tag map (published on tagfleet/tag_map); without
  // --no-tags and with a detection model in the calibration.
  double tag_map_period_s = 5.0;
  // Change detection in the running tag map (docs/tag-mapping.md, "Inventory changes"): a tag is
  // missing after this many qualifying passes without a read, and appeared after as many before
  // its first; 0 turns change detection off.
  int tag_change_passes = slam::ChangeDetectionOptions{}.missed_passes;
  // The site's storage plan (layout.csv) for the tag map, in the map frame: needs a start pose
  // of at least one robot (docs/tag-mapping.md, "Site plan"). Read at every start.
  std::string site_plan;

  // HTTP front end (docs/http.md): HOST:PORT (http::ParseListenAddress; port 0: any free
  // port), empty: none. Serves the live map (docs/live-map.md).
  std::string http_listen;
  std::string http_port_file;  // Receives the bound port (for port 0); needs http_listen.

  // Housekeeping
  double status_period_s = 1.0;
  double log_period_s = 5.0;
  double snapshot_interval_s = 300.0;  // Store snapshot; 0: never.

  [[nodiscard]] Status Validate() const;
};

// Adds every option of `tagfleet-mapper` to `app`, writing into `options`. After app.parse(),
// call FinishMapperOptions to fill `given` and validate.
struct MapperCli {
  method::AddedFlags flags;  // The flags of MapperConfigSchema, by key.
  // The flags given in milliseconds; FinishMapperOptions converts them to the options' seconds.
  int sync_interval_ms = 0;
  int optimize_period_ms = 0;
};
void AddMapperOptions(CLI::App& app, MapperOptions* options, MapperCli* cli);
[[nodiscard]] Status FinishMapperOptions(const MapperCli& cli, MapperOptions* options);

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_MAPPER_OPTIONS_H_
