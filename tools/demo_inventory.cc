#include "tools/demo_inventory.h"

#ifdef TAGFLEET_HAVE_INVENTORY

#include <algorithm>
#include <cmath>

#include "io/tag_map_csv.h"
#include "io/text_file.h"
#include "services/inventory/query_engine.h"
#include "services/inventory/tag_map_entries.h"

namespace tagfleet::tools {

StatusOr<std::vector<transport::TagMapEntryMsg>> ReadTagMap(const std::filesystem::path& tags_csv) {
  TAGFLEET_ASSIGN_OR_RETURN(const std::vector<io::TagMapRow> rows, io::ReadTagMapCsv(tags_csv));
  return inventory::ToTagMapEntries(rows, 1);
}

std::vector<transport::TagMapEntryMsg> PickDemoTags(std::vector<transport::TagMapEntryMsg> all,
                                                    size_t best, size_t median) {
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
  c.radius95_m = inventory::Radius95M(answer);
  return c;
}

method::TagErrorMetrics CompareTagMap(const std::vector<transport::TagMapEntryMsg>& entries,
                                      const io::Dataset& dataset, const slam::Pose2& map_to_truth) {
  std::vector<io::TagMapRow> rows;
  rows.reserve(entries.size());
  for (const transport::TagMapEntryMsg& e : entries) rows.push_back(inventory::ToTagMapRow(e));
  return method::EvaluateTags(rows, dataset, map_to_truth);
}

}  // namespace tagfleet::tools

#endif  // TAGFLEET_HAVE_INVENTORY
