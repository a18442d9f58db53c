#ifndef TAGFLEET_SERVICES_MAPPER_LIVE_MAP_ASSETS_H_
#define TAGFLEET_SERVICES_MAPPER_LIVE_MAP_ASSETS_H_

#include <span>
#include <string_view>

namespace tagfleet::mapper {

// A file of the live map page (services/mapper/web/), embedded at build time by
// services/mapper/embed_web_assets.cmake, so that the served page is the checked-in one.
struct WebAsset {
  std::string_view path;  // URL path: "/" for index.html, "/NAME" for the others.
  std::string_view content_type;
  std::string_view body;
};

// Every file of services/mapper/web/.
std::span<const WebAsset> LiveMapAssets();

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_LIVE_MAP_ASSETS_H_
