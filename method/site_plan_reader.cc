#include "method/site_plan_reader.h"

#include "io/layout_csv.h"
#include "io/text_file.h"

namespace tagfleet::method {

slam::SitePlan SitePlanOf(const std::vector<io::LayoutRect>& layout) {
  std::vector<slam::PlanArea> areas;
  for (const io::LayoutRect& r : layout) {
    if (r.kind == "wall") continue;
    areas.push_back({r.x0_m, r.y0_m, r.x1_m, r.y1_m});
  }
  return slam::SitePlan(std::move(areas));
}

StatusOr<slam::SitePlan> ReadSitePlan(const std::filesystem::path& layout_csv) {
  TAGFLEET_ASSIGN_OR_RETURN(std::string text, io::ReadTextFile(layout_csv));
  TAGFLEET_ASSIGN_OR_RETURN(std::vector<io::LayoutRect> rects,
                            io::ParseLayoutCsv(text, layout_csv.string()));
  slam::SitePlan plan = SitePlanOf(rects);
  if (plan.empty())
    return InvalidArgumentError(layout_csv.string() + ": no storage areas (rows other than wall)");
  return plan;
}

}  // namespace tagfleet::method
