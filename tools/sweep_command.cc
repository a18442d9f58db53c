// `tagfleet sweep`: the experiment of Sect. V-B: measures × ϑ_D × ϑ_S (× relaxation, × robust
// loss) over simulated supermarket, sparse and warehouse-both-ways trajectories; writes the runs,
// their summary over seeds, Figs. 3-5 and the recommended configuration.
#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "common/cli.h"
#include "io/calibration_file.h"
#include "io/text_file.h"
#include "method/evaluation.h"
#include "method/method_config.h"
#include "method/method_config_schema.h"
#include "method/progress_bar.h"
#include "method/sweep.h"
#include "method/sweep_figures.h"
#include "method/sweep_summary.h"
#include "method/sweep_tables.h"
#include "sim/simulator.h"
#include "tools/command_registry.h"
#include "tools/json_output.h"

namespace tagfleet::tools {
namespace {

struct SweepCommandOptions {
  std::string calibration;
  std::string out;
  bool json = false;
  int supermarket_seeds = 10;
  int sparse_seeds = 6;
  int both_ways_seeds = 10;
  bool no_automatic = false;
  std::vector<std::string> measures = {"single", "seq", "term"};
  std::vector<double> theta_d = {1.0, 2.0, 3.0};
  std::vector<double> theta_s = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9};
  std::vector<double> relaxation = {method::RecommendedConfig().relaxation};
  std::vector<std::string> losses = {"none"};
  std::string init{slam::InitMethodName(method::RecommendedConfig().init)};
  int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
};

// The scenarios of the sweep: the paper's two (one-way routes) and a warehouse whose aisles are
// driven both ways (docs/simulator.md).
constexpr const char* kScenarios[] = {"supermarket", "sparse", "warehouse-both-ways"};

// "none", "huber:1.5", "cauchy:2" (scale in standard deviations, default 1).
std::optional<slam::RobustLoss> ParseLoss(const std::string& text) {
  const size_t colon = text.find(':');
  const auto kind = slam::ParseLossKind(text.substr(0, colon));
  if (!kind) return std::nullopt;
  slam::RobustLoss loss{*kind, 1.0};
  if (colon != std::string::npos) {
    try {
      loss.scale = std::stod(text.substr(colon + 1));
    } catch (...) {
      return std::nullopt;
    }
    if (!(loss.scale > 0.0)) return std::nullopt;
  }
  return loss;
}

Status WriteText(const std::filesystem::path& path, const std::string& text) {
  return io::WriteTextFileAtomically(path, text);
}

// tables.md: the numbers behind the figures and the recommendation, as markdown.
std::string Tables(const std::vector<method::SummaryRow>& summary,
                   const std::vector<method::SweepRow>& rows, method::FigureSlice slice) {
  std::string out;
  for (const std::string scenario : kScenarios) {
    if (method::Recommend(summary, scenario) == nullptr) continue;
    out += "## " + scenario + ": best configuration per measure and theta_D\n\n" +
           method::FormatBestTable(summary, scenario) + "\n";
    if (const std::string a = method::FormatAutomaticTable(summary, scenario); !a.empty())
      out += "## " + scenario + ": automatic theta_S against the best fixed one\n\n" + a + "\n";
    out += "## " + scenario + ": best configuration per relaxation and loss\n\n" +
           method::FormatRelaxationTable(summary, scenario) + "\n";
    slice.scenario = scenario;
    slice.theta_d_m = {1.0, 2.0, 3.0};
    out += fmt::format("## {}: mean error ± std [m] vs theta_S (relaxation {}, loss {})\n\n",
                       scenario, slice.relaxation, slam::LossKindName(slice.loss.kind)) +
           method::FormatThresholdTable(summary, slice, method::TableValue::kErrorMeanStd) + "\n";
    out += fmt::format("## {}: constraints per trajectory vs theta_S\n\n", scenario) +
           method::FormatThresholdTable(summary, slice, method::TableValue::kConstraints) + "\n";
    out += fmt::format("## {}: constraint error [m] vs theta_S\n\n", scenario) +
           method::FormatThresholdTable(summary, slice, method::TableValue::kConstraintError) +
           "\n";
  }
  // Detection does not depend on theta_S, relaxation or loss: one sample per detection run.
  std::vector<double> medians, maxima, cpu_medians, cpu_maxima;
  std::set<std::tuple<std::string, uint64_t, int, double>> seen;
  for (const auto& r : rows) {
    if (!seen.insert({r.scenario, r.seed, static_cast<int>(r.measure), r.theta_d_m}).second)
      continue;
    medians.push_back(r.detection_ms_median);
    maxima.push_back(r.detection_ms_max);
    cpu_medians.push_back(r.query_cpu_ms_median);
    cpu_maxima.push_back(r.query_cpu_ms_max);
  }
  out += fmt::format(
      "## Loop-closure detection time per new fingerprint ({} detection runs)\n\n"
      "| clock | median of run medians [ms] | largest run median [ms] | largest single query "
      "[ms] |\n|---|---|---|---|\n"
      "| wall (pipeline) | {:.3f} | {:.3f} | {:.1f} |\n"
      "| thread CPU (whole step) | {:.3f} | {:.3f} | {:.1f} |\n",
      medians.size(), method::Median(medians), method::Max(medians), method::Max(maxima),
      method::Median(cpu_medians), method::Max(cpu_medians), method::Max(cpu_maxima));
  return out;
}

// Whether evaluate's defaults already are the sweep's recommendation.
bool SameAsDefaults(const method::SummaryRow& best) {
  const method::MethodConfig c = method::RecommendedConfig();
  const bool same_threshold = c.theta_s ? best.theta_s == *c.theta_s : best.automatic;
  return best.measure == c.measure && best.theta_d_m == c.theta_d_m && same_threshold &&
         best.relaxation == c.relaxation && best.loss.kind == c.loop_closure_loss.kind &&
         (best.loss.kind == slam::LossKind::kNone || best.loss.scale == c.loop_closure_loss.scale);
}

int Run(const SweepCommandOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  method::SweepGrid grid;
  grid.measures.clear();
  for (const auto& m : o.measures) grid.measures.push_back(*slam::ParseSimilarityMeasure(m));
  grid.theta_d_m = o.theta_d;
  grid.theta_s = o.theta_s;
  std::sort(grid.theta_s.begin(), grid.theta_s.end());
  grid.relaxation = o.relaxation;
  grid.losses.clear();
  for (const auto& l : o.losses) {
    const auto loss = ParseLoss(l);
    if (!loss) {
      fmt::print(stderr,
                 "sweep: --loop-closure-loss {}: expected none, huber[:SCALE] or cauchy[:SCALE]\n",
                 l);
      return 2;
    }
    grid.losses.push_back(*loss);
  }
  grid.init = *slam::ParseInitMethod(o.init);
  grid.automatic_threshold = !o.no_automatic;
  if (const Status v = grid.Validate(); !v.ok()) {
    fmt::print(stderr, "sweep: {}\n", v.message());
    return 2;
  }
  StatusOr<io::CalibrationSet> calibration = io::ReadCalibrationFile(o.calibration);
  if (!calibration.ok()) {
    fmt::print(stderr, "sweep: {}\n", calibration.status().message());
    return 1;
  }

  // Models without an automatic threshold run on the fixed grid only: say which and why.
  if (grid.automatic_threshold) {
    for (const auto m : grid.measures) {
      for (const double d : grid.theta_d_m) {
        method::MethodConfig c;
        c.measure = m;
        c.theta_d_m = d;
        const StatusOr<method::ThetaSChoice> choice = method::ChooseThetaS(c, *calibration);
        if (choice.ok())
          fmt::print(stderr, "{} at theta_D {} m: automatic theta_S {}\n",
                     slam::SimilarityMeasureName(m), d, choice->Describe());
        else if (choice.status().code() == StatusCode::kNotFound)
          fmt::print(stderr,
                     "sweep: note: {} at theta_D {} m has no automatic theta_S ({}); it "
                     "runs on the fixed grid only\n",
                     slam::SimilarityMeasureName(m), d, choice.status().message());
      }
    }
  }

  std::vector<method::SweepDataset> datasets;
  fmt::print(stderr,
             "simulating {} supermarket, {} sparse and {} warehouse-both-ways trajectories\n",
             o.supermarket_seeds, o.sparse_seeds, o.both_ways_seeds);
  const int seeds_of[] = {o.supermarket_seeds, o.sparse_seeds, o.both_ways_seeds};
  for (size_t k = 0; k < std::size(kScenarios); ++k) {
    const std::string scenario = kScenarios[k];
    const int seeds = seeds_of[k];
    for (int seed = 1; seed <= seeds; ++seed) {
      sim::SimulationOptions so;
      so.scenario = scenario;
      so.seed = static_cast<uint64_t>(seed);
      StatusOr<sim::SimulationResult> r = sim::Simulate(so);
      if (!r.ok()) {
        fmt::print(stderr, "sweep: simulating {} seed {}: {}\n", scenario, seed,
                   r.status().message());
        return 1;
      }
      datasets.push_back({scenario, so.seed, std::move(r->dataset)});
    }
  }
  fmt::print(stderr, "simulated {} datasets; {} optimisations on {} thread(s)\n", datasets.size(),
             datasets.size() * grid.RunsPerDataset(), o.threads);

  method::ProgressBar bar(stderr, "runs");
  StatusOr<std::vector<method::SweepRow>> rows =
      method::RunSweep(datasets, *calibration, grid, o.threads,
                       [&](size_t done, size_t total) { bar.Update(done, total); });
  bar.Finish();
  if (!rows.ok()) {
    fmt::print(stderr, "sweep: {}\n", rows.status().message());
    return 1;
  }
  const std::vector<method::SummaryRow> summary = method::Summarize(*rows);

  const std::filesystem::path out(o.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    fmt::print(stderr, "sweep: cannot create {}: {}\n", o.out, ec.message());
    return 1;
  }
  const method::SummaryRow* best = method::Recommend(summary, "supermarket");
  // Figures show the paper's dimensions at the recommended relaxation and loss.
  method::FigureSlice slice;
  if (best) {
    slice.relaxation = best->relaxation;
    slice.loss = best->loss;
  } else {
    slice.relaxation = grid.relaxation.front();
    slice.loss = grid.losses.front();
  }
  std::vector<std::pair<std::string, std::string>> files = {
      {"sweep.csv", method::FormatSweepCsv(*rows)},
      {"summary.csv", method::FormatSummaryCsv(summary)}};
  for (const std::string scenario : kScenarios) {
    if (method::Recommend(summary, scenario) == nullptr) continue;
    slice.scenario = scenario;
    files.push_back({"fig3_" + scenario + ".svg", method::RenderErrorFigure(summary, slice)});
  }
  slice.scenario = "supermarket";
  files.push_back({"fig4.svg", method::RenderConstraintCountFigure(summary, slice)});
  method::FigureSlice fig5 = slice;
  fig5.theta_d_m = {2.0};
  files.push_back({"fig5.svg", method::RenderConstraintErrorFigure(summary, fig5)});
  files.push_back({"tables.md", Tables(summary, *rows, slice)});
  const auto row_json = [](const method::SummaryRow& r) {
    return nlohmann::json{{"scenario", r.scenario},
                          {"measure", slam::SimilarityMeasureName(r.measure)},
                          {"theta_d_m", r.theta_d_m},
                          {"theta_s", r.theta_s},
                          {"relaxation", r.relaxation},
                          {"loop_closure_loss", slam::LossKindName(r.loss.kind)},
                          {"loss_scale", r.loss.scale},
                          {"estimate_error_mean_m", r.estimate_error_mean_m},
                          {"estimate_error_std_m", r.estimate_error_std_m},
                          {"odometry_error_mean_m", r.odometry_error_mean_m},
                          {"runs", r.runs}};
  };
  std::vector<std::string> scenarios;
  for (const std::string scenario : kScenarios)
    if (method::Recommend(summary, scenario)) scenarios.push_back(scenario);
  const std::vector<const method::SummaryRow*> across = method::RecommendAcross(summary, scenarios);
  nlohmann::json recommended = nlohmann::json::object();
  if (!across.empty()) {
    nlohmann::json& j = recommended;
    for (const std::string& scenario : scenarios)
      j["best_per_scenario"][scenario] = row_json(*method::Recommend(summary, scenario));
    for (const method::SummaryRow* r : across) j["across_scenarios"].push_back(row_json(*r));
    files.push_back({"recommended.json", j.dump(2) + "\n"});
  }
  for (const auto& [name, text] : files) {
    if (const Status w = WriteText(out / name, text); !w.ok()) {
      fmt::print(stderr, "sweep: {}\n", w.message());
      return 1;
    }
  }

  if (o.json) {
    // The document of recommended.json, with the output folder.
    recommended["out"] = o.out;
    PrintJson(recommended);
    return 0;
  }
  fmt::print("{}\n", method::FormatBestTable(summary, "supermarket"));
  for (const std::string scenario : kScenarios) {
    const method::SummaryRow* b = method::Recommend(summary, scenario);
    if (!b) continue;
    if (const std::string a = method::FormatAutomaticTable(summary, scenario); !a.empty())
      fmt::print("{}\n", a);
    fmt::print("{}: odometry {:.3f} m; best {:.3f} m (std {:.3f}, {} runs): {}\n", scenario,
               b->odometry_error_mean_m, b->estimate_error_mean_m, b->estimate_error_std_m, b->runs,
               method::DescribeConfiguration(*b));
  }
  if (!across.empty()) {
    std::string errors;
    for (const method::SummaryRow* r : across)
      errors += fmt::format("{}{} {:.3f} m", errors.empty() ? "" : ", ", r->scenario,
                            r->estimate_error_mean_m);
    fmt::print("across scenarios (lowest worst-scenario mean): {} ({})\n",
               method::DescribeConfiguration(*across.front()), errors);
    if (!SameAsDefaults(*across.front()))
      fmt::print("note: evaluate's built-in defaults ({}) differ from this recommendation\n",
                 method::RecommendedConfig().Describe());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  fmt::print("wrote {} files to {} in {:.0f} s\n", files.size(), o.out, seconds);
  return 0;
}

const CommandRegistration kReg("sweep", [](CLI::App& app) {
  app.description(
      "The paper's experiment (Sect. V-B): every measure x theta_D x theta_S over simulated "
      "supermarket, sparse and warehouse-both-ways trajectories, in parallel, with each model's "
      "automatic theta_S beside the best fixed one. Writes OUT/sweep.csv (one row per run), "
      "OUT/summary.csv (mean and std over seeds), fig3_supermarket.svg, fig3_sparse.svg, "
      "fig4.svg, fig5.svg and recommended.json (the best configuration per scenario, and the one "
      "whose worst scenario is best: evaluate's defaults).");
  auto opts = std::make_shared<SweepCommandOptions>();
  app.add_option("--calibration", opts->calibration,
                 "Calibration file holding every model of the grid (tagfleet calibrate)")
      ->required();
  app.add_option("--out", opts->out, "Output folder (created if missing)")->required();
  app.add_flag("--json", opts->json,
               "Print the recommendation (recommended.json, plus out) as one JSON document on "
               "stdout instead of the tables");
  app.add_option("--supermarket-seeds", opts->supermarket_seeds,
                 "Supermarket trajectories (seeds 1..N)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--sparse-seeds", opts->sparse_seeds, "Sparse trajectories (seeds 1..N)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_option("--both-ways-seeds", opts->both_ways_seeds,
                 "Warehouse trajectories whose aisles are driven both ways (seeds 1..N)")
      ->check(CLI::Range(0, 1000))
      ->capture_default_str();
  app.add_flag("--no-automatic-threshold", opts->no_automatic,
               "Do not also run each model at its automatic theta_S (needed for calibration files "
               "without heading statistics)");
  // Each grid is a comma-separated list of one method field's values (method_config_schema.h).
  auto grid = [&](const char* flag, const char* key, auto& values) {
    const auto& field = method::MethodConfigField(key);
    return app.add_option(flag, values, "Comma-separated: " + field.help)
        ->delimiter(',')
        ->check(field.check)
        ->capture_default_str();
  };
  grid("--measures", "measure", opts->measures);
  grid("--theta-d", "theta_d_m", opts->theta_d);
  grid("--theta-s", "theta_s", opts->theta_s);
  grid("--relaxation", "relaxation", opts->relaxation);
  cli::AddDeprecatedName(
      app,
      app.add_option("--loop-closure-loss", opts->losses,
                     "Comma-separated loop-closure losses (beyond the paper): none, "
                     "huber[:SCALE], cauchy[:SCALE]")
          ->delimiter(',')
          ->capture_default_str(),
      "--loss");
  const auto& init = method::MethodConfigField("init");
  app.add_option("--init", opts->init, init.help)->check(init.check)->capture_default_str();
  app.add_option("--threads", opts->threads, "Worker threads")
      ->check(CLI::Range(1, 256))
      ->capture_default_str();
  return [opts]() -> int { return Run(*opts); };
});

}  // namespace
}  // namespace tagfleet::tools
