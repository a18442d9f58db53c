// tagfleet-fleet-check: a test tool that judges a fleet run from its files: the mapper's
// estimated.csv against the dataset the agents replayed (exactly-once ingestion: one node per
// inquiry, same stamps), against ground truth (joint error of the merged map vs odometry), and
// optionally against an offline estimate of the same dataset (`tagfleet evaluate`).
//
//   tagfleet-fleet-check --dataset D --estimated DATA/estimated.csv
//       [--max-joint-to-odometry 0.5] [--reference EVAL/estimated.csv --tolerance-m 0.5]
// Prints one line per check and a verdict; exit 0 when every check passes, 1 otherwise.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "common/cli.h"
#include "io/dataset.h"
#include "method/fleet_run_summary.h"
#include "method/trajectory_inputs.h"
#include "slam/eval/rigid_alignment.h"

namespace {

using tagfleet::slam::RobotTrajectory;

// Matches nodes of `a` and `b` by robot and stamp; RMS distance after aligning a onto b.
struct Agreement {
  size_t matched = 0;
  double rms_m = 0.0;
  double max_m = 0.0;
};

Agreement Compare(const std::vector<RobotTrajectory>& a, const std::vector<RobotTrajectory>& b) {
  std::vector<Eigen::Vector2d> pa, pb;
  for (const RobotTrajectory& ra : a) {
    for (const RobotTrajectory& rb : b) {
      if (ra.robot != rb.robot) continue;
      std::map<double, Eigen::Vector2d> by_stamp;
      for (size_t i = 0; i < rb.trajectory.size(); ++i) {
        by_stamp[rb.trajectory.stamps_s[i]] = rb.trajectory.poses[i].translation();
      }
      for (size_t i = 0; i < ra.trajectory.size(); ++i) {
        auto it = by_stamp.lower_bound(ra.trajectory.stamps_s[i] - 1e-6);
        if (it == by_stamp.end() || std::abs(it->first - ra.trajectory.stamps_s[i]) > 1e-6)
          continue;
        pa.push_back(ra.trajectory.poses[i].translation());
        pb.push_back(it->second);
      }
    }
  }
  Agreement g;
  g.matched = pa.size();
  if (pa.empty()) return g;
  const tagfleet::slam::Pose2 t = tagfleet::slam::AlignRigid2d(pa, pb);
  double sum = 0.0;
  for (size_t i = 0; i < pa.size(); ++i) {
    const double d = (t.TransformPoint(pa[i]) - pb[i]).norm();
    sum += d * d;
    g.max_m = std::max(g.max_m, d);
  }
  g.rms_m = std::sqrt(sum / static_cast<double>(pa.size()));
  return g;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Judges a fleet run: exactly-once ingestion, error vs odometry, offline agreement."};
  std::string dataset_dir, estimated, reference;
  double max_ratio = 0.5, tolerance_m = 0.5;
  app.add_option("--dataset", dataset_dir, "Dataset the agents replayed")->required();
  app.add_option("--estimated", estimated, "The mapper's estimated.csv")->required();
  app.add_option("--max-joint-to-odometry", max_ratio,
                 "Pass if joint error of the merged map <= this times the pooled odometry error")
      ->capture_default_str();
  app.add_option("--reference", reference, "An offline estimate (tagfleet evaluate) to agree with");
  app.add_option("--tolerance-m", tolerance_m,
                 "Agreement: |joint error difference| and node RMS distance at most this")
      ->capture_default_str();
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;

  auto dataset = tagfleet::io::ReadDataset(dataset_dir);
  if (!dataset.ok()) {
    std::fprintf(stderr, "fleet-check: %s\n", dataset.status().ToString().c_str());
    return 1;
  }
  auto est = tagfleet::method::ReadEstimatedTrajectories(estimated);
  if (!est.ok()) {
    std::fprintf(stderr, "fleet-check: %s\n", est.status().ToString().c_str());
    return 1;
  }
  bool pass = true;
  const tagfleet::method::FleetRunSummary s = tagfleet::method::SummarizeFleetRun(*dataset, *est);
  for (const auto& c : s.ingestion) {
    fmt::print("ingestion {}: inquiries {}, nodes {}, missing {}, unexpected {}: {}\n", c.robot,
               c.inquiries, c.nodes, c.missing, c.unexpected,
               c.exact() ? "exactly once" : "NOT exactly once");
    pass = pass && c.exact();
  }
  const double odo = s.odometry.pooled.mean_m, joint = s.estimate.joint.mean_m;
  const bool better = odo > 0 && joint <= max_ratio * odo;
  fmt::print(
      "error: odometry pooled mean {:.3f} m, merged map joint mean {:.3f} m (rmse {:.3f}, max "
      "{:.3f}), ratio {:.3f} (pass if <= {}): {}\n",
      odo, joint, s.estimate.joint.rmse_m, s.estimate.joint.max_m, odo > 0 ? joint / odo : 0.0,
      max_ratio, better ? "ok" : "FAIL");
  for (const auto& r : s.estimate.robots) {
    fmt::print("error {}: estimate own {:.3f} m, in joint map {:.3f} m\n", r.robot, r.stats.mean_m,
               r.joint_stats.mean_m);
  }
  pass = pass && better;
  if (!reference.empty()) {
    auto ref = tagfleet::method::ReadEstimatedTrajectories(reference);
    if (!ref.ok()) {
      std::fprintf(stderr, "fleet-check: %s\n", ref.status().ToString().c_str());
      return 1;
    }
    const tagfleet::method::FleetRunSummary r = tagfleet::method::SummarizeFleetRun(*dataset, *ref);
    const Agreement g = Compare(*est, *ref);
    const double diff = std::abs(r.estimate.joint.mean_m - joint);
    const bool agree = g.matched > 0 && diff <= tolerance_m && g.rms_m <= tolerance_m;
    fmt::print(
        "agreement with {}: its joint mean {:.3f} m, difference {:.3f} m; {} nodes matched by "
        "stamp, RMS distance {:.3f} m (max {:.3f}) after rigid alignment; tolerance {} m: {}\n",
        reference, r.estimate.joint.mean_m, diff, g.matched, g.rms_m, g.max_m, tolerance_m,
        agree ? "ok" : "FAIL");
    pass = pass && agree;
  }
  fmt::print("verdict: {}\n", pass ? "PASS" : "FAIL");
  return pass ? 0 : 1;
}
