#include "method/evaluation_output.h"

#include <fmt/format.h>

#include "io/number_format.h"
#include "io/pose_csv.h"
#include "io/text_file.h"

namespace tagfleet::method {
namespace {

nlohmann::json StatsJson(const slam::ErrorStats& s) {
  return {{"nodes", s.num_nodes},
          {"mean_m", s.mean_m},
          {"rmse_m", s.rmse_m},
          {"max_m", s.max_m},
          {"heading_mean_abs_rad", s.heading_mean_abs_rad}};
}

nlohmann::json FleetJson(const slam::FleetEvaluation& f, bool with_joint) {
  nlohmann::json per_robot = nlohmann::json::object();
  for (const auto& r : f.robots) {
    nlohmann::json j = StatsJson(r.stats);
    j["has_ground_truth"] = r.has_ground_truth;
    j["skipped_nodes"] = r.num_skipped;
    per_robot[r.robot] = std::move(j);
  }
  nlohmann::json j = {{"mean_m", f.pooled.mean_m},
                      {"pooled", StatsJson(f.pooled)},
                      {"per_robot", per_robot},
                      {"skipped_nodes", f.num_skipped}};
  j["joint"] = with_joint ? StatsJson(f.joint) : nlohmann::json(nullptr);
  return j;
}

nlohmann::json OutliersJson(const OutlierReport& o) {
  nlohmann::json injected = nlohmann::json::object(), rejected = nlohmann::json::object();
  for (const OutlierKind k : {OutlierKind::kFlip, OutlierKind::kAlias, OutlierKind::kGroup})
    injected[OutlierKindName(k)] = 0, rejected[OutlierKindName(k)] = 0;
  size_t total_rejected = 0;
  for (size_t i = 0; i < o.injected.size(); ++i) {
    const char* kind = OutlierKindName(o.injected[i].kind);
    injected[kind] = injected[kind].get<size_t>() + 1;
    if (o.rejected[i]) rejected[kind] = rejected[kind].get<size_t>() + 1, ++total_rejected;
  }
  return {{"fraction", o.options.fraction},
          {"kind", OutlierKindName(o.options.kind)},
          {"seed", o.options.seed},
          {"requested", o.requested},
          {"injected", o.injected.size()},
          {"rejected", total_rejected},
          {"injected_by_kind", injected},
          {"rejected_by_kind", rejected},
          {"real_closures_dropped", o.real_dropped}};
}

}  // namespace

std::string FormatLoopClosuresCsv(const std::vector<ClosureReport>& closures) {
  std::string out =
      "query_robot,query_t,match_robot,match_t,similarity,bin,true_distance_m,heading,status\n";
  for (const ClosureReport& c : closures) {
    out += c.query_robot + ",";
    io::AppendDouble(out, c.query_stamp_s);
    out += "," + c.match_robot + ",";
    io::AppendDouble(out, c.match_stamp_s);
    out += ",";
    io::AppendDouble(out, c.similarity);
    out += "," + std::to_string(c.bin) + ",";
    if (c.true_distance_m) io::AppendDouble(out, *c.true_distance_m);
    out += c.mirrored ? ",mirrored," : ",same,";
    out += c.rejected_reason.empty() ? "kept" : "dropped: " + c.rejected_reason;
    out += "\n";
  }
  return out;
}

nlohmann::json MetricsJson(const EvaluationResult& r, const EvaluationInputs& inputs) {
  const MethodConfig& c = r.config;
  nlohmann::json j;
  j["dataset"] = inputs.dataset;
  j["calibration"] = inputs.calibration;
  j["config"] = {{"method", MethodVariantName(c.variant)},
                 {"measure", slam::SimilarityMeasureName(c.measure)},
                 {"theta_s", r.theta_s.theta_s},
                 {"theta_s_automatic", r.theta_s.automatic},
                 {"theta_d_m", c.theta_d_m},
                 {"relaxation", c.relaxation},
                 {"exclusion_m", c.exclusion_m},
                 {"loop_closure_loss", slam::LossKindName(c.loop_closure_loss.kind)},
                 {"loss_scale", c.loop_closure_loss.scale},
                 {"init", slam::InitMethodName(c.init)},
                 {"max_iterations", c.max_iterations}};
  j["antennas"] = inputs.antenna_names;
  // --start-pose: the priors that fix the estimate's frame (empty: the frame is the odometry's).
  nlohmann::json starts = nlohmann::json::array();
  for (const io::StartPose& p : r.start.poses)
    starts.push_back({{"robot", p.robot},
                      {"x_m", p.pose.x_m},
                      {"y_m", p.pose.y_m},
                      {"theta_rad", p.pose.theta_rad}});
  j["start_poses"] = std::move(starts);
  j["robots"] = r.robots;
  j["nodes"] = r.nodes;
  j["inquiries"] = r.stats.inquiries;
  j["graph"] = GraphKindName(r.config.graph);
  // Place reduction: inquiries without a graph node of their own (docs/lifelong.md).
  j["condensed_inquiries"] = r.stats.condensed;
  j["combined_fingerprints"] = r.stats.combined;
  j["candidates_scored"] = r.stats.candidates_scored;
  j["constraints"] = r.closures.size();
  j["queries_below_threshold"] = r.stats.below_threshold;
  j["matches_in_unusable_bins"] = r.stats.unusable_bin;
  j["opposite_direction_matching"] = r.mirror.enabled;
  j["mirrored_constraints"] = r.stats.mirrored_closures;
  j["closure_selection"] = ClosureSelectionName(r.guard.selection);
  // Dropped by whichever selection ran, injected wrong closures included.
  j["closures_dropped"] = r.guard.dropped.size();
  j["closure_guard_rounds"] = r.guard.rounds;
  j["outliers"] = OutliersJson(r.outliers);
  j["frames"] = r.frames;
  j["robots_in_one_frame"] = r.frames <= 1;
  j["has_ground_truth"] = r.scores.has_ground_truth;
  if (r.scores.has_ground_truth) {
    // Odometry frames are unrelated across robots: no joint number for them.
    j["odometry"] = FleetJson(r.scores.odometry, false);
    j["estimate"] = FleetJson(r.scores.estimate, r.robots.size() > 1 && r.frames <= 1);
  } else {
    j["odometry"] = nullptr;
    j["estimate"] = nullptr;
  }
  const auto ce = r.scores.mean_constraint_error_m();
  j["mean_constraint_error_m"] = ce ? nlohmann::json(*ce) : nlohmann::json(nullptr);
  j["timings"] = {{"detection_median_ms", 1e3 * r.timings.detection_median_s},
                  {"detection_p99_ms", 1e3 * r.timings.detection_p99_s},
                  {"detection_max_ms", 1e3 * r.timings.detection_max_s},
                  {"detection_over_10ms", r.timings.detection_over_10ms},
                  {"query_cpu_median_ms", 1e3 * r.timings.query_cpu_median_s},
                  {"query_cpu_p99_ms", 1e3 * r.timings.query_cpu_p99_s},
                  {"query_cpu_max_ms", 1e3 * r.timings.query_cpu_max_s},
                  {"detection_total_s", r.timings.detection_total_s},
                  {"detection_queries", r.stats.detection_seconds.size()},
                  {"graph_building_s", r.timings.feed_s},
                  {"optimization_s", r.timings.optimization_s},
                  {"total_s", r.timings.total_s}};
  j["optimizer"] = {
      {"iterations", r.optimizer.iterations}, {"initial_chi2", r.optimizer.initial_chi2},
      {"final_chi2", r.optimizer.final_chi2}, {"seconds", r.optimizer.seconds},
      {"usable", r.optimizer.usable},         {"converged", r.optimizer.converged},
      {"message", r.optimizer.message}};
  return j;
}

Status WriteEvaluation(const EvaluationResult& result, const EvaluationInputs& inputs,
                       const std::filesystem::path& out) {
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) return UnavailableError("cannot create " + out.string() + ": " + ec.message());
  std::vector<slam::StampedPose> poses;
  for (const auto& r : result.estimates)
    for (size_t i = 0; i < r.trajectory.size(); ++i)
      poses.push_back({r.robot, r.trajectory.stamps_s[i], r.trajectory.poses[i]});
  TAGFLEET_RETURN_IF_ERROR(io::WritePoseCsvFile(out / kEstimatedFile, std::move(poses)));
  TAGFLEET_RETURN_IF_ERROR(
      io::WriteTextFileAtomically(out / kLoopClosuresFile, FormatLoopClosuresCsv(result.closures)));
  return io::WriteTextFileAtomically(out / kMetricsFile,
                                     MetricsJson(result, inputs).dump(2) + "\n");
}

std::string FormatEvaluationSummary(const EvaluationResult& r) {
  std::string s = fmt::format("{}\n", r.config.Describe());
  if (r.theta_s.automatic) s += fmt::format("theta_S {}\n", r.theta_s.Describe());
  s += fmt::format("{} robot(s), {} nodes, {} combined fingerprints, {} loop closures",
                   r.robots.size(), r.nodes, r.stats.combined, r.closures.size());
  if (r.robots.size() > 1)
    s +=
        r.frames <= 1 ? ", all robots in one frame" : fmt::format(", {} separate frames", r.frames);
  s += "\n";
  if (r.scores.has_ground_truth) {
    s += fmt::format("mean residual: odometry {:.3f} m, estimate {:.3f} m",
                     r.scores.odometry.pooled.mean_m, r.scores.estimate.pooled.mean_m);
    if (r.robots.size() > 1 && r.frames <= 1)
      s += fmt::format(" (joint alignment {:.3f} m)", r.scores.estimate.joint.mean_m);
    s += "\n";
    if (const auto ce = r.scores.mean_constraint_error_m())
      s += fmt::format("mean constraint error: {:.3f} m\n", *ce);
  } else {
    s += "no ground truth: no residuals\n";
  }
  s += fmt::format(
      "opposite-direction constraints: {} of {}{}; dropped by closure selection {}: {}\n",
      r.stats.mirrored_closures, r.closures.size(),
      r.mirror.enabled                            ? ""
      : r.config.variant == MethodVariant::kPaper ? " (not matched: the paper's method)"
                                                  : " (not matched: no mirrored model)",
      ClosureSelectionName(r.guard.selection), r.guard.dropped.size());
  if (r.outliers.options.enabled()) {
    size_t rejected = 0;
    for (const bool b : r.outliers.rejected) rejected += b ? 1 : 0;
    s += fmt::format(
        "injected wrong closures ({}, fraction {}, seed {}): {} of {} requested, {} "
        "rejected\n",
        OutlierKindName(r.outliers.options.kind), r.outliers.options.fraction,
        r.outliers.options.seed, r.outliers.injected.size(), r.outliers.requested, rejected);
  }
  s += fmt::format(
      "detection per new fingerprint (wall): median {:.3f} ms, 99% {:.3f} ms, max {:.3f} ms ({} of "
      "{} over 10 ms)\n",
      1e3 * r.timings.detection_median_s, 1e3 * r.timings.detection_p99_s,
      1e3 * r.timings.detection_max_s, r.timings.detection_over_10ms,
      r.stats.detection_seconds.size());
  s += fmt::format(
      "processing per new fingerprint (thread CPU, detection included): median {:.3f} ms, 99% "
      "{:.3f} ms, max {:.3f} ms\n",
      1e3 * r.timings.query_cpu_median_s, 1e3 * r.timings.query_cpu_p99_s,
      1e3 * r.timings.query_cpu_max_s);
  s += fmt::format("optimisation {:.2f} s ({} iterations); total {:.2f} s\n",
                   r.timings.optimization_s, r.optimizer.iterations, r.timings.total_s);
  return s;
}

nlohmann::json TagErrorJson(const TagErrorMetrics& m, bool aligned) {
  return {{"estimated", m.num_estimated},
          {"compared", m.num_compared},
          {"true", m.num_true_tags},
          {"mean_m", m.mean_m},
          {"median_m", m.median_m},
          {"p90_m", m.p90_m},
          {"max_m", m.max_m},
          {"inside_95", m.inside_95},
          {"multimodal", m.multimodal},
          {"unplaced", m.unplaced},
          {"mean_radius95_m", m.mean_radius95_m},
          {"radius_to_error", m.radius_to_error},
          {"aligned", aligned}};
}

}  // namespace tagfleet::method
