#include "services/mapper/live_map_routes.h"

#include <charconv>
#include <optional>
#include <string>

#include "http/server.h"  // After live_map_routes.h: see there.
#include "services/mapper/live_map_assets.h"

namespace tagfleet::mapper {
namespace {

// The page polls; a cached reply would show a stale map.
void NoStore(httplib::Response& res) { res.set_header("Cache-Control", "no-store"); }

// Not "application/json": for that exact type cpp-httplib 0.11 compresses every reply with
// Brotli when the client accepts it (every browser does), at its highest quality: 7.6 s for
// the 3 MB of 10 000 tags, 1.9 s for a 100-robot state on the 2-core machine, against 0.1 s
// uncompressed. With the charset the type is the same to clients and sent as it is.
constexpr char kJsonContentType[] = "application/json; charset=utf-8";

void ReplyBody(httplib::Response& res, const std::string& body) {
  res.status = 200;
  NoStore(res);
  res.set_content(body, kJsonContentType);
}

std::optional<uint64_t> ParseVersion(const std::string& text) {
  uint64_t v = 0;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, v);
  if (text.empty() || ec != std::errc() || ptr != end) return std::nullopt;
  return v;
}

}  // namespace

void MountLiveMapRoutes(httplib::Server& server, const LiveMap& live_map) {
  for (const WebAsset& asset : LiveMapAssets()) {
    server.Get(std::string(asset.path), [&asset](const httplib::Request&, httplib::Response& res) {
      res.status = 200;
      NoStore(res);
      res.set_content(asset.body.data(), asset.body.size(), std::string(asset.content_type));
    });
  }
  server.Get(kLiveStatePath, [&live_map](const httplib::Request&, httplib::Response& res) {
    ReplyBody(res, *live_map.StateJson());
  });
  server.Get(kLiveLayoutPath, [&live_map](const httplib::Request&, httplib::Response& res) {
    ReplyBody(res, *live_map.LayoutJson());
  });
  server.Get(kLiveTagsPath, [&live_map](const httplib::Request& req, httplib::Response& res) {
    std::optional<uint64_t> since;
    if (req.has_param("since_version")) {
      since = ParseVersion(req.get_param_value("since_version"));
      if (!since) {
        http::ReplyError(res, 400, "bad_request",
                         "since_version must be a non-negative integer (a reply's \"version\")");
        return;
      }
    }
    const LiveTagsReply reply =
        live_map.Tags(since, req.get_param_value("epoch"), req.get_header_value("If-None-Match"));
    res.set_header("ETag", reply.etag);
    if (reply.unchanged) {
      // 304 has no body; a delta request that is current gets 304 as well.
      res.status = 304;
      NoStore(res);
      return;
    }
    ReplyBody(res, *reply.body);
  });
}

}  // namespace tagfleet::mapper
