#include "services/mapper/mapper_options.h"

#include <fmt/format.h>

#include <cmath>
#include <sstream>

#include "slam/graph/initialization.h"
#include "slam/graph/optimizer.h"
#include "slam/similarity/similarity_measure.h"

namespace tagfleet::mapper {

Status MapperOptions::Validate() const {
  if (data_dir.empty()) return InvalidArgumentError("--data is required");
  TAGFLEET_RETURN_IF_ERROR(config.Validate());
  if (dds_domain < -1 || dds_domain > 232)
    return InvalidArgumentError("--domain must lie in 0..232 (or -1 for the default)");
  if (reorder_buffer == 0) return InvalidArgumentError("--reorder-buffer must be > 0");
  if (max_robots == 0 || max_robots > 4096)
    return InvalidArgumentError("--max-robots must lie in 1..4096");
  if (sync_interval_ms <= 0) return InvalidArgumentError("--sync-interval-ms must be > 0");
  if (optimize_period_ms < 0) return InvalidArgumentError("--optimize-period-ms must be >= 0");
  if (!(optimize_budget_s > 0.0) || !std::isfinite(optimize_budget_s))
    return InvalidArgumentError("--optimize-budget-s must be > 0");
  if (optimize_iterations <= 0) return InvalidArgumentError("--optimize-iterations must be > 0");
  if (!(tag_map_period_s >= 0.05) || !std::isfinite(tag_map_period_s))
    return InvalidArgumentError("--tag-map-period-s must be >= 0.05");
  if (!(final_budget_s >= 0.0) || !std::isfinite(final_budget_s))
    return InvalidArgumentError("--final-budget-s must be >= 0");
  if (status_period_ms <= 0) return InvalidArgumentError("--status-period-ms must be > 0");
  if (!(log_period_s > 0.0)) return InvalidArgumentError("--log-period-s must be > 0");
  if (!(snapshot_interval_s >= 0.0))
    return InvalidArgumentError("--snapshot-interval-s must be >= 0");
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

  MapperConfig& c = o->config;
  cli->measure_text = std::string(slam::SimilarityMeasureName(c.method.measure));
  cli->measure =
      app.add_option("--measure", cli->measure_text, "Similarity measure: single|seq|term")
          ->check(CLI::IsMember({"single", "seq", "term"}))
          ->capture_default_str();
  cli->theta_s = app.add_option("--theta-s", c.method.theta_s, "Loop-closure threshold ϑ_S")
                     ->capture_default_str();
  cli->theta_d =
      app.add_option("--theta-d", c.method.theta_d_m, "Combined-fingerprint window ϑ_D in metres")
          ->capture_default_str();
  cli->relaxation =
      app.add_option("--relaxation", c.method.relaxation, "Factor on every odometry covariance")
          ->capture_default_str();
  cli->exclusion = app.add_option("--exclusion", c.method.exclusion_m,
                                  "Same-robot candidates closer than this along the path (m) are "
                                  "skipped; must match the calibration")
                       ->capture_default_str();
  // Defaults from the recommended method config, as for --measure: the mapper must run what
  // `tagfleet evaluate` runs by default (a fixed "none" here once made the two disagree).
  cli->loss_text = slam::LossKindName(c.method.loop_closure_loss.kind);
  cli->init_text = slam::InitMethodName(c.method.init);
  cli->loss =
      app.add_option("--loss", cli->loss_text, "Robust loss on loop closures: none|huber|cauchy")
          ->check(CLI::IsMember({"none", "huber", "cauchy"}))
          ->capture_default_str();
  cli->loss_scale = app.add_option("--loss-scale", c.method.loop_closure_loss.scale,
                                   "Robust loss scale (Mahalanobis units)")
                        ->capture_default_str();
  cli->init =
      app.add_option("--init", cli->init_text,
                     "Initial guess of the final optimisation: "
                     "as-given|odometry|spanning-tree|orientation-first")
          ->check(CLI::IsMember({"as-given", "odometry", "spanning-tree", "orientation-first"}))
          ->capture_default_str();
  cli->max_iterations = app.add_option("--max-iterations", c.method.max_iterations,
                                       "Iterations of the final optimisation")
                            ->capture_default_str();
  cli->antennas = app.add_option("--antennas", cli->antennas_text,
                                 "Comma-separated antenna names inquiries may carry")
                      ->capture_default_str();
  cli->start_poses = app.add_option("--start-pose", cli->start_pose_texts,
                                    "ROBOT=X,Y,THETA: the robot's map pose at its first odometry "
                                    "sample (e.g. a docking station); repeatable");
  cli->start_sigma_m = app.add_option("--start-sigma-m", c.start_sigma_m,
                                      "Standard deviation of a start pose, position (m)")
                           ->capture_default_str();
  cli->start_sigma_rad = app.add_option("--start-sigma-rad", c.start_sigma_rad,
                                        "Standard deviation of a start pose, heading (rad)")
                             ->capture_default_str();

  app.add_option("--domain", o->dds_domain, "DDS domain id (-1: Cyclone's default)")
      ->capture_default_str();
  app.add_option("--partition", o->partition, "DDS partition of every topic (empty: none)");
  app.add_option("--node-name", o->node_name, "Node id of the status heartbeat")
      ->capture_default_str();
  app.add_option("--max-reads-per-antenna", o->limits.max_reads_per_antenna,
                 "Inquiries with more tag reads on one antenna are rejected")
      ->check(CLI::Range(1, 4096))
      ->capture_default_str();
  app.add_option("--reorder-buffer", o->reorder_buffer,
                 "Messages held per robot ahead of a seq gap")
      ->capture_default_str();
  app.add_option("--max-robots", o->max_robots, "Robots served at most")->capture_default_str();
  app.add_option("--sync-interval-ms", o->sync_interval_ms,
                 "Group commit interval of the store (acks follow each sync)")
      ->capture_default_str();
  app.add_option("--optimize-period-ms", o->optimize_period_ms,
                 "Pause between background optimisation rounds")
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
  app.add_option("--site-plan", o->site_plan,
                 "The site's storage plan for the tag map (layout.csv: kind,x0,y0,x1,y1; every "
                 "kind but wall holds goods) in the map frame, which --start-pose fixes: tags are "
                 "taken to lie on or next to it")
      ->check(CLI::ExistingFile);
  app.add_option("--status-period-ms", o->status_period_ms, "Status heartbeat period")
      ->capture_default_str();
  app.add_option("--log-period-s", o->log_period_s, "Progress log period")->capture_default_str();
  app.add_option("--snapshot-interval-s", o->snapshot_interval_s,
                 "Store snapshot interval (bounds recovery time; 0: never)")
      ->capture_default_str();
}

Status FinishMapperOptions(const MapperCli& cli, MapperOptions* o) {
  MapperConfig& c = o->config;
  const auto m = slam::ParseSimilarityMeasure(cli.measure_text);
  if (!m) return InvalidArgumentError("--measure: unknown measure " + cli.measure_text);
  c.method.measure = *m;
  const auto l = slam::ParseLossKind(cli.loss_text);
  if (!l) return InvalidArgumentError("--loss: unknown loss " + cli.loss_text);
  c.method.loop_closure_loss.kind = *l;
  const auto i = slam::ParseInitMethod(cli.init_text);
  if (!i) return InvalidArgumentError("--init: unknown method " + cli.init_text);
  c.method.init = *i;
  c.antennas.clear();
  std::stringstream ss(cli.antennas_text);
  for (std::string a; std::getline(ss, a, ',');) c.antennas.push_back(a);
  c.start_poses.clear();
  for (const std::string& text : cli.start_pose_texts) {
    TAGFLEET_ASSIGN_OR_RETURN(StartPose s, ParseStartPose(text));
    c.start_poses.push_back(s);
  }
  const std::pair<CLI::Option*, const char*> keys[] = {{cli.measure, "measure"},
                                                       {cli.theta_s, "theta_s"},
                                                       {cli.theta_d, "theta_d_m"},
                                                       {cli.relaxation, "relaxation"},
                                                       {cli.exclusion, "exclusion_m"},
                                                       {cli.loss, "loop_closure_loss"},
                                                       {cli.loss_scale, "loop_closure_loss_scale"},
                                                       {cli.init, "init"},
                                                       {cli.max_iterations, "max_iterations"},
                                                       {cli.antennas, "antennas"},
                                                       {cli.start_poses, "start_poses"},
                                                       {cli.start_sigma_m, "start_sigma_m"},
                                                       {cli.start_sigma_rad, "start_sigma_rad"}};
  o->given.clear();
  for (const auto& [opt, key] : keys)
    if (opt != nullptr && opt->count() > 0) o->given.insert(key);
  return o->Validate();
}

}  // namespace tagfleet::mapper
