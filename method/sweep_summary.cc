#include "method/sweep_summary.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <tuple>

#include "method/evaluation.h"

namespace tagfleet::method {
namespace {

using Key = std::tuple<std::string, int, double, double, double, int, double>;

Key KeyOf(const SweepRow& r) {
  return {r.scenario,   static_cast<int>(r.measure),   r.theta_d_m, r.theta_s,
          r.relaxation, static_cast<int>(r.loss.kind), r.loss.scale};
}

std::string LossName(const slam::RobustLoss& loss) {
  return loss.kind == slam::LossKind::kNone
             ? "none"
             : fmt::format("{}:{}", slam::LossKindName(loss.kind), loss.scale);
}

std::string Num(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : ""; }

}  // namespace

std::vector<SummaryRow> Summarize(const std::vector<SweepRow>& rows) {
  std::map<Key, size_t> index;
  std::vector<SummaryRow> out;
  std::vector<std::vector<const SweepRow*>> members;
  for (const SweepRow& r : rows) {
    const auto [it, inserted] = index.try_emplace(KeyOf(r), out.size());
    if (inserted) {
      SummaryRow s;
      s.scenario = r.scenario;
      s.measure = r.measure;
      s.theta_d_m = r.theta_d_m;
      s.theta_s = r.theta_s;
      s.automatic = r.automatic;
      s.relaxation = r.relaxation;
      s.loss = r.loss;
      out.push_back(s);
      members.emplace_back();
    }
    members[it->second].push_back(&r);
  }
  for (size_t i = 0; i < out.size(); ++i) {
    SummaryRow& s = out[i];
    const auto& m = members[i];
    s.runs = m.size();
    double odo = 0.0, est = 0.0, est2 = 0.0, cons = 0.0, ce_sum = 0.0;
    size_t ce_n = 0;
    std::vector<double> medians, cpu_medians;
    for (const SweepRow* r : m) {
      s.unusable += r->usable ? 0 : 1;
      odo += r->odometry_error_m;
      est += r->estimate_error_m;
      est2 += r->estimate_error_m * r->estimate_error_m;
      s.estimate_error_max_m = std::max(s.estimate_error_max_m, r->estimate_error_m);
      cons += static_cast<double>(r->constraints);
      ce_sum += r->constraint_error_sum_m;
      ce_n += r->constraints_with_truth;
      medians.push_back(r->detection_ms_median);
      cpu_medians.push_back(r->query_cpu_ms_median);
      s.detection_ms_max = std::max(s.detection_ms_max, r->detection_ms_max);
      s.query_cpu_ms_max = std::max(s.query_cpu_ms_max, r->query_cpu_ms_max);
    }
    const double n = static_cast<double>(s.runs);
    s.odometry_error_mean_m = odo / n;
    s.estimate_error_mean_m = est / n;
    s.estimate_error_std_m =
        s.runs > 1 ? std::sqrt(std::max(0.0, (est2 - est * est / n) / (n - 1.0))) : 0.0;
    s.constraints_mean = cons / n;
    if (ce_n > 0) s.constraint_error_mean_m = ce_sum / static_cast<double>(ce_n);
    s.detection_ms_median = Median(medians);
    s.query_cpu_ms_median = Median(cpu_medians);
  }
  return out;
}

const SummaryRow* Recommend(const std::vector<SummaryRow>& summary, const std::string& scenario,
                            double tie_m) {
  double best = INFINITY;
  for (const SummaryRow& s : summary)
    if (s.scenario == scenario && s.estimate_error_mean_m < best) best = s.estimate_error_mean_m;
  const SummaryRow* pick = nullptr;
  for (const SummaryRow& s : summary) {
    if (s.scenario != scenario || !(s.estimate_error_mean_m <= best + tie_m)) continue;
    if (pick == nullptr || s.estimate_error_std_m < pick->estimate_error_std_m ||
        (s.estimate_error_std_m == pick->estimate_error_std_m &&
         s.estimate_error_mean_m < pick->estimate_error_mean_m))
      pick = &s;
  }
  return pick;
}

std::vector<const SummaryRow*> RecommendAcross(const std::vector<SummaryRow>& summary,
                                               const std::vector<std::string>& scenarios,
                                               double tie_m) {
  const auto same_configuration = [](const SummaryRow& a, const SummaryRow& b) {
    return a.measure == b.measure && a.theta_d_m == b.theta_d_m && a.theta_s == b.theta_s &&
           a.relaxation == b.relaxation && a.loss.kind == b.loss.kind &&
           a.loss.scale == b.loss.scale;
  };
  struct Candidate {
    std::vector<const SummaryRow*> rows;
    double worst_mean = 0.0;
    double worst_std = 0.0;
  };
  std::vector<Candidate> candidates;
  if (scenarios.empty()) return {};
  for (const SummaryRow& first : summary) {
    if (first.scenario != scenarios.front()) continue;
    Candidate c;
    for (const std::string& scenario : scenarios) {
      const SummaryRow* match = nullptr;
      for (const SummaryRow& s : summary)
        if (s.scenario == scenario && same_configuration(s, first)) match = &s;
      if (match == nullptr) break;
      c.rows.push_back(match);
      c.worst_mean = std::max(c.worst_mean, match->estimate_error_mean_m);
      c.worst_std = std::max(c.worst_std, match->estimate_error_std_m);
    }
    if (c.rows.size() == scenarios.size()) candidates.push_back(std::move(c));
  }
  double best = INFINITY;
  for (const Candidate& c : candidates) best = std::min(best, c.worst_mean);
  const Candidate* pick = nullptr;
  for (const Candidate& c : candidates) {
    if (!(c.worst_mean <= best + tie_m)) continue;
    if (pick == nullptr || c.worst_std < pick->worst_std ||
        (c.worst_std == pick->worst_std && c.worst_mean < pick->worst_mean))
      pick = &c;
  }
  return pick ? pick->rows : std::vector<const SummaryRow*>{};
}

std::string DescribeConfiguration(const SummaryRow& r) {
  return fmt::format("{}, theta_D {} m, theta_S {}, relaxation {}, loss {}",
                     slam::SimilarityMeasureName(r.measure), r.theta_d_m, r.theta_s, r.relaxation,
                     LossName(r.loss));
}

std::string FormatSweepCsv(const std::vector<SweepRow>& rows) {
  std::string out =
      "scenario,seed,measure,theta_d_m,theta_s,relaxation,loss,odometry_error_m,"
      "estimate_error_m,constraints,constraint_error_m,detection_ms_median,detection_ms_p99,"
      "detection_ms_max,query_cpu_ms_median,query_cpu_ms_max,optimization_s,iterations,usable\n";
  for (const SweepRow& r : rows) {
    const auto ce = r.constraint_error_m();
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.scenario,
                       r.seed, slam::SimilarityMeasureName(r.measure), r.theta_d_m, r.theta_s,
                       r.relaxation, LossName(r.loss), Num(r.odometry_error_m),
                       Num(r.estimate_error_m), r.constraints, ce ? Num(*ce) : "",
                       Num(r.detection_ms_median), Num(r.detection_ms_p99), Num(r.detection_ms_max),
                       Num(r.query_cpu_ms_median), Num(r.query_cpu_ms_max), Num(r.optimization_s),
                       r.iterations, r.usable ? 1 : 0);
  }
  return out;
}

std::string FormatSummaryCsv(const std::vector<SummaryRow>& summary) {
  std::string out =
      "scenario,measure,theta_d_m,theta_s,relaxation,loss,runs,unusable,odometry_error_mean_m,"
      "estimate_error_mean_m,estimate_error_std_m,estimate_error_max_m,constraints_mean,"
      "constraint_error_mean_m,detection_ms_median,detection_ms_max,query_cpu_ms_median,"
      "query_cpu_ms_max\n";
  for (const SummaryRow& s : summary) {
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", s.scenario,
                       slam::SimilarityMeasureName(s.measure), s.theta_d_m, s.theta_s, s.relaxation,
                       LossName(s.loss), s.runs, s.unusable, Num(s.odometry_error_mean_m),
                       Num(s.estimate_error_mean_m), Num(s.estimate_error_std_m),
                       Num(s.estimate_error_max_m), Num(s.constraints_mean),
                       s.constraint_error_mean_m ? Num(*s.constraint_error_mean_m) : "",
                       Num(s.detection_ms_median), Num(s.detection_ms_max),
                       Num(s.query_cpu_ms_median), Num(s.query_cpu_ms_max));
  }
  return out;
}

}  // namespace tagfleet::method
