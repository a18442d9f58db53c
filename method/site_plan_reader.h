#ifndef TAGFLEET_METHOD_SITE_PLAN_READER_H_
#define TAGFLEET_METHOD_SITE_PLAN_READER_H_

#include <filesystem>
#include <vector>

#include "common/status.h"
#include "io/dataset.h"
#include "slam/tagmap/site_plan.h"

namespace tagfleet::method {

// The storage areas of a layout (every kind but "wall": walls carry no goods) as a site plan.
slam::SitePlan SitePlanOf(const std::vector<io::LayoutRect>& layout);
// Reads a layout.csv (kind,x0,y0,x1,y1) as a site plan; errors name the file, line and field.
[[nodiscard]] StatusOr<slam::SitePlan> ReadSitePlan(const std::filesystem::path& layout_csv);

}  // namespace tagfleet::method

#endif  // TAGFLEET_METHOD_SITE_PLAN_READER_H_
