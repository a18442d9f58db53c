#include "method/sweep_tables.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>

namespace tagfleet::method {
namespace {

std::string LossName(const slam::RobustLoss& loss) {
  return loss.kind == slam::LossKind::kNone
             ? "none"
             : fmt::format("{}:{}", slam::LossKindName(loss.kind), loss.scale);
}

bool SameLoss(const slam::RobustLoss& a, const slam::RobustLoss& b) {
  return a.kind == b.kind && (a.kind == slam::LossKind::kNone || a.scale == b.scale);
}

const SummaryRow* Better(const SummaryRow* best, const SummaryRow& s) {
  return best == nullptr || s.estimate_error_mean_m < best->estimate_error_mean_m ? &s : best;
}

}  // namespace

std::string FormatBestTable(const std::vector<SummaryRow>& summary, const std::string& scenario) {
  std::map<std::pair<int, double>, const SummaryRow*> best;
  for (const SummaryRow& s : summary) {
    if (s.scenario != scenario) continue;
    auto& b = best[{static_cast<int>(s.measure), s.theta_d_m}];
    b = Better(b, s);
  }
  std::string out = fmt::format(
      "| {} | theta_D | best theta_S | relaxation | loss | mean error [m] | std [m] | worst seed "
      "[m] | constraints | constraint error [m] |\n|---|---|---|---|---|---|---|---|---|---|\n",
      scenario);
  for (const auto& [key, s] : best) {
    out +=
        fmt::format("| S_{} | {} m | {} | {} | {} | {:.3f} | {:.3f} | {:.3f} | {:.0f} | {} |\n",
                    slam::SimilarityMeasureName(s->measure), s->theta_d_m, s->theta_s,
                    s->relaxation, LossName(s->loss), s->estimate_error_mean_m,
                    s->estimate_error_std_m, s->estimate_error_max_m, s->constraints_mean,
                    s->constraint_error_mean_m ? fmt::format("{:.3f}", *s->constraint_error_mean_m)
                                               : std::string("-"));
  }
  return out;
}

std::string FormatThresholdTable(const std::vector<SummaryRow>& summary, const FigureSlice& slice,
                                 TableValue value) {
  std::set<double> thresholds;
  std::map<std::tuple<int, double>, std::map<double, const SummaryRow*>> cells;
  for (const SummaryRow& s : summary) {
    if (s.scenario != slice.scenario || s.relaxation != slice.relaxation ||
        !SameLoss(s.loss, slice.loss) ||
        std::find(slice.theta_d_m.begin(), slice.theta_d_m.end(), s.theta_d_m) ==
            slice.theta_d_m.end())
      continue;
    thresholds.insert(s.theta_s);
    cells[{static_cast<int>(s.measure), s.theta_d_m}][s.theta_s] = &s;
  }
  std::string out = "| measure | theta_D |";
  std::string rule = "|---|---|";
  for (double t : thresholds) {
    out += fmt::format(" {} |", t);
    rule += "---|";
  }
  out += "\n" + rule + "\n";
  for (const auto& [key, row] : cells) {
    out += fmt::format(
        "| S_{} | {} m |",
        slam::SimilarityMeasureName(static_cast<slam::SimilarityMeasure>(std::get<0>(key))),
        std::get<1>(key));
    for (double t : thresholds) {
      const auto it = row.find(t);
      if (it == row.end()) {
        out += " |";
        continue;
      }
      const SummaryRow& s = *it->second;
      switch (value) {
        case TableValue::kErrorMeanStd:
          out += fmt::format(" {:.3f} ± {:.3f} |", s.estimate_error_mean_m, s.estimate_error_std_m);
          break;
        case TableValue::kConstraints:
          out += fmt::format(" {:.1f} |", s.constraints_mean);
          break;
        case TableValue::kConstraintError:
          out += s.constraint_error_mean_m ? fmt::format(" {:.3f} |", *s.constraint_error_mean_m)
                                           : std::string(" - |");
          break;
      }
    }
    out += "\n";
  }
  return out;
}

std::string FormatRelaxationTable(const std::vector<SummaryRow>& summary,
                                  const std::string& scenario) {
  std::map<std::tuple<double, int, double>, const SummaryRow*> best;
  for (const SummaryRow& s : summary) {
    if (s.scenario != scenario) continue;
    auto& b = best[{s.relaxation, static_cast<int>(s.loss.kind), s.loss.scale}];
    b = Better(b, s);
  }
  std::string out = fmt::format(
      "| {} | relaxation | loss | best configuration | mean error [m] | std [m] |\n"
      "|---|---|---|---|---|---|\n",
      scenario);
  for (const auto& [key, s] : best) {
    out += fmt::format("| | {} | {} | S_{}, theta_D {} m, theta_S {} | {:.3f} | {:.3f} |\n",
                       s->relaxation, LossName(s->loss), slam::SimilarityMeasureName(s->measure),
                       s->theta_d_m, s->theta_s, s->estimate_error_mean_m, s->estimate_error_std_m);
  }
  return out;
}

std::string FormatAutomaticTable(const std::vector<SummaryRow>& summary,
                                 const std::string& scenario) {
  struct Group {
    const SummaryRow* automatic = nullptr;
    const SummaryRow* best = nullptr;
  };
  std::map<std::tuple<int, double, double, int, double>, Group> groups;
  for (const SummaryRow& s : summary) {
    if (s.scenario != scenario) continue;
    Group& g = groups[{static_cast<int>(s.measure), s.theta_d_m, s.relaxation,
                       static_cast<int>(s.loss.kind), s.loss.scale}];
    if (s.automatic) g.automatic = &s;
    g.best = Better(g.best, s);
  }
  const auto cell = [](const SummaryRow& s) {
    return fmt::format("{} | {:.3f} ± {:.3f} | {:.3f}", s.theta_s, s.estimate_error_mean_m,
                       s.estimate_error_std_m, s.estimate_error_max_m);
  };
  std::string rows;
  for (const auto& [key, g] : groups) {
    if (g.automatic == nullptr) continue;
    const SummaryRow& a = *g.automatic;
    rows += fmt::format("| S_{} | {} m | {} | {} | {:.3f} | {} | {} | {:+.3f} |\n",
                        slam::SimilarityMeasureName(a.measure), a.theta_d_m, a.relaxation,
                        LossName(a.loss), a.odometry_error_mean_m, cell(a), cell(*g.best),
                        a.estimate_error_mean_m - g.best->estimate_error_mean_m);
  }
  if (rows.empty()) return "";
  return fmt::format(
             "| {} | theta_D | relaxation | loss | odometry [m] | automatic theta_S | mean ± std "
             "[m] | worst seed [m] | best theta_S | mean ± std [m] | worst seed [m] | automatic "
             "- best [m] |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n",
             scenario) +
         rows;
}

}  // namespace tagfleet::method
