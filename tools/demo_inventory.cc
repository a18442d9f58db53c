#include "tools/demo_inventory.h"

#ifdef TAGFLEET_HAVE_INVENTORY

#include <algorithm>
#include <cmath>

#include "io/text_file.h"
#include "services/inventory/tag_map_csv.h"

namespace tagfleet::tools {

double Radius95(const transport::TagMapEntryMsg& e) {
  const double a = e.cov_xx_m2, b = e.cov_xy_m2, c = e.cov_yy_m2;
  const double lambda_max = 0.5 * (a + c) + std::hypot(0.5 * (a - c), b);
  return std::sqrt(5.991464547107979 * std::max(0.0, lambda_max));
}

StatusOr<std::vector<transport::TagMapEntryMsg>> PickDemoTags(const std::filesystem::path& tags_csv,
                                                              size_t best, size_t median) {
  StatusOr<std::string> text = io::ReadTextFile(tags_csv);
  if (!text.ok()) return text.status();
  auto entries = inventory::ParseTagMapCsv(*text, tags_csv.string(), {});
  if (!entries.ok()) return entries.status();
  std::vector<transport::TagMapEntryMsg> all = std::move(entries).value();
  if (all.empty()) return NotFoundError(tags_csv.string() + ": no tags");
  std::sort(all.begin(), all.end(), [](const auto& a, const auto& b) {
    return a.n_reads != b.n_reads ? a.n_reads > b.n_reads : a.epc < b.epc;
  });
  std::vector<transport::TagMapEntryMsg> out;
  for (size_t i = 0; i < best && i < all.size(); ++i) out.push_back(all[i]);
  const size_t mid = all.size() / 2;
  for (size_t i = 0; i < median && mid + i < all.size(); ++i)
    if (mid + i >= best) out.push_back(all[mid + i]);
  return out;
}

StatusOr<DemoQueryCheck> CheckAgainstTruth(const std::string& query,
                                           const transport::TagMapEntryMsg& answer,
                                           const io::Dataset& dataset,
                                           const slam::Pose2& truth_to_map) {
  const auto it = std::find_if(dataset.tag_truth.begin(), dataset.tag_truth.end(),
                               [&](const io::TagTruth& t) { return t.epc == answer.epc; });
  if (it == dataset.tag_truth.end())
    return NotFoundError("tag " + answer.epc.ToString() + " is not in tags.csv");
  const slam::Pose2 truth = truth_to_map * slam::Pose2(it->x_m, it->y_m, 0.0);
  DemoQueryCheck c;
  c.query = query;
  c.answer = answer;
  c.truth_x_m = truth.x_m;
  c.truth_y_m = truth.y_m;
  c.error_m = std::hypot(answer.x_m - truth.x_m, answer.y_m - truth.y_m);
  c.radius95_m = Radius95(answer);
  return c;
}

StatusOr<DemoTagMapStats> CompareTagMap(const std::filesystem::path& tags_csv,
                                        const io::Dataset& dataset,
                                        const slam::Pose2& truth_to_map) {
  StatusOr<std::string> text = io::ReadTextFile(tags_csv);
  if (!text.ok()) return text.status();
  auto entries = inventory::ParseTagMapCsv(*text, tags_csv.string(), {});
  if (!entries.ok()) return entries.status();
  std::vector<double> errors;
  size_t inside = 0;
  for (const transport::TagMapEntryMsg& e : *entries) {
    StatusOr<DemoQueryCheck> c = CheckAgainstTruth("", e, dataset, truth_to_map);
    if (!c.ok()) continue;
    errors.push_back(c->error_m);
    inside += c->inside();
  }
  DemoTagMapStats stats;
  stats.tags = errors.size();
  if (errors.empty()) return stats;
  std::sort(errors.begin(), errors.end());
  double sum = 0.0;
  for (double e : errors) sum += e;
  stats.mean_m = sum / errors.size();
  stats.median_m = errors[errors.size() / 2];
  stats.inside_radius95 = static_cast<double>(inside) / errors.size();
  return stats;
}

}  // namespace tagfleet::tools

#endif  // TAGFLEET_HAVE_INVENTORY
