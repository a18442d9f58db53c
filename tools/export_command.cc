// `tagfleet export`: the mapper's result from a stopped mapper's data directory.
#ifdef TAGFLEET_HAVE_MAPPER
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>

#include "common/cli.h"
#include "io/tum_trajectory.h"
#include "method/progress_bar.h"
#include "method/site_plan_reader.h"
#include "method/tag_mapping.h"
#include "services/mapper/data_dir.h"
#include "services/mapper/mapper_core.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct ExportOptions {
  std::string data;
  std::string out;
  std::string tags_out;
  std::string site_plan;
  double max_seconds = 0.0;
  std::string format = "csv";
  bool json = false;
};

// The trajectory formats of --format: csv is the project's pose CSV (docs/dataset-format.md),
// tum the TUM benchmark's, one file per robot, as evo reads it.
const std::vector<std::string>& ExportFormats() {
  static const std::vector<std::string> kFormats = {"csv", "tum"};
  return kFormats;
}

int RunExport(const ExportOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  StatusOr<mapper::DataDirSetup> setup = mapper::LoadDataDir(o.data);
  if (!setup.ok()) {
    std::fprintf(stderr, "export: %s\n", setup.status().ToString().c_str());
    return cli::kExitFailure;
  }
  mapper::CoreOptions options;
  options.sync_interval_s = 0.0;  // Nothing is written to the store.
  StatusOr<std::unique_ptr<mapper::MapperCore>> core = mapper::MapperCore::Open(*setup, options);
  if (!core.ok()) {
    // The mapper holds the store's lock while it runs.
    std::fprintf(stderr, "export: %s\n", core.status().ToString().c_str());
    return cli::kExitFailure;
  }
  std::fprintf(stderr, "export: %s\n", (*core)->recovery().ToString().c_str());
  std::fprintf(stderr, "export: final optimisation of %zu nodes...\n", (*core)->Stats().nodes);
  StatusOr<slam::OptimizerSummary> summary = (*core)->FinalOptimize(
      o.max_seconds > 0.0 ? std::optional<double>(o.max_seconds) : std::nullopt);
  if (!summary.ok()) {
    std::fprintf(stderr, "export: %s\n", summary.status().ToString().c_str());
    return cli::kExitFailure;
  }
  std::vector<std::string> files;
  if (o.format == "tum") {
    StatusOr<std::vector<std::filesystem::path>> written =
        io::WriteTumFiles(o.out, (*core)->EstimatedPoses());
    if (!written.ok()) {
      std::fprintf(stderr, "export: writing %s: %s\n", o.out.c_str(),
                   written.status().ToString().c_str());
      return cli::kExitFailure;
    }
    for (const auto& f : *written) files.push_back(f.string());
  } else {
    if (const Status s = (*core)->WriteEstimatedCsv(o.out); !s.ok()) {
      std::fprintf(stderr, "export: writing %s: %s\n", o.out.c_str(), s.ToString().c_str());
      return cli::kExitFailure;
    }
    files.push_back(o.out);
  }
  if (!o.tags_out.empty()) {
    slam::TagMapOptions tag_options;
    if (!o.site_plan.empty()) {
      if (setup->config.start_poses.empty()) {
        std::fprintf(stderr,
                     "export: --site-plan: the mapper ran without --start-pose, so its map frame "
                     "is not the plan's\n");
        return cli::kExitUsage;
      }
      StatusOr<slam::SitePlan> plan = method::ReadSitePlan(o.site_plan);
      if (!plan.ok()) {
        std::fprintf(stderr, "export: --site-plan: %s\n", plan.status().message().c_str());
        return cli::kExitFailure;
      }
      tag_options.posterior.site_plan =
          std::make_shared<const slam::SitePlan>(std::move(plan).value());
    }
    method::ProgressBar bar(stderr, "tags");
    const Status s = (*core)->WriteTagsCsv(
        o.tags_out, tag_options, [&](size_t done, size_t total) { bar.Update(done, total); });
    bar.Finish();
    if (!s.ok()) {
      std::fprintf(stderr, "export: writing %s: %s\n", o.tags_out.c_str(), s.ToString().c_str());
      return cli::kExitFailure;
    }
  }
  const mapper::CoreStats stats = (*core)->Stats();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (o.json) {
    nlohmann::json doc = {{"format", o.format},
                          {"files", files},
                          {"robots", stats.robots},
                          {"nodes", stats.nodes},
                          {"loop_closures", stats.loop_closures},
                          {"frames", stats.frames},
                          {"initial_chi2", summary->initial_chi2},
                          {"final_chi2", summary->final_chi2},
                          {"iterations", summary->iterations},
                          {"seconds", seconds}};
    if (!o.tags_out.empty()) doc["tags_file"] = o.tags_out;
    PrintJson(doc);
    return cli::kExitOk;
  }
  std::printf(
      "exported %zu robots, %zu nodes, %zu loop closures, %zu frames (chi2 %.6g -> %.6g, %d "
      "iterations) to %s in %.2f s\n",
      stats.robots, stats.nodes, stats.loop_closures, stats.frames, summary->initial_chi2,
      summary->final_chi2, summary->iterations, o.out.c_str(), seconds);
  return cli::kExitOk;
}

const CommandRegistration kReg("export", [](CLI::App& app) {
  app.description(
      "Rebuild a stopped mapper's pipeline from its data directory (store, mapper.json, "
      "calibration copy), run the final optimisation and write every robot's nodes "
      "(robot,t,x,y,theta; map frame of its component), as the mapper writes "
      "DATA/estimated.csv at shutdown. --format tum writes one TUM file per robot instead "
      "(OUT/<robot>.tum: timestamp tx ty tz qx qy qz qw), as evo reads it.");
  auto opts = std::make_shared<ExportOptions>();
  app.add_option("--data", opts->data, "The mapper's data directory")->required();
  app.add_option("--out", opts->out,
                 "File to write (--format csv) or folder of <robot>.tum files (--format tum)")
      ->required();
  app.add_option("--format", opts->format, "Trajectory format: csv or tum")
      ->transform(CLI::IsMember(ExportFormats(), CLI::ignore_case))
      ->capture_default_str();
  app.add_flag("--json", opts->json, "Print the summary as one JSON document on stdout");
  app.add_option("--tags-out", opts->tags_out,
                 "Also map the tags along the result and write tags_estimated.csv here (needs a "
                 "calibration with a detection model)");
  app.add_option("--site-plan", opts->site_plan,
                 "With --tags-out: the site's storage plan (layout.csv), as the mapper's "
                 "--site-plan")
      ->check(CLI::ExistingFile);
  cli::AddDeprecatedName(app,
                         app.add_option("--final-budget-s", opts->max_seconds,
                                        "Wall-clock budget of the final optimisation (0: none), "
                                        "as the mapper's --final-budget-s")
                             ->check(CLI::NonNegativeNumber),
                         "--max-seconds");
  return [opts] { return RunExport(*opts); };
});

}  // namespace
}  // namespace tagfleet::tools
#endif  // TAGFLEET_HAVE_MAPPER
