#include "services/inventory/http_api.h"

#include <fmt/format.h>

#include <charconv>
#include <chrono>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "http/server.h"
#include "services/inventory/change_query.h"
#include "services/inventory/openapi_document.h"
#include "services/inventory/page_token.h"
#include "services/inventory/tag_json.h"

namespace tagfleet::inventory {
namespace {

using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::ReplyStatus;

// The query parameters of GET /v1/tags.
constexpr std::string_view kNearParam = "near";
constexpr std::string_view kBoxParam = "box";
constexpr std::string_view kLimitParam = "limit";
constexpr std::string_view kPageTokenParam = "page_token";
constexpr std::string_view kStateParam = "state";
// The query parameters of GET /v1/changes (with limit and page_token).
constexpr std::string_view kSinceParam = "since";
constexpr std::string_view kKindParam = "kind";
// Longest parameter value looked at; a longer one is a mistake or an attack.
constexpr size_t kMaxParamChars = 256;

int HttpStatusOf(ReplyStatus status) {
  switch (status) {
    case ReplyStatus::kOk:
      return 200;
    case ReplyStatus::kNotFound:
      return 404;
    case ReplyStatus::kInvalidArgument:
      return 400;
    case ReplyStatus::kUnavailable:
      return 503;
    case ReplyStatus::kInternal:
      return 500;
  }
  return 500;
}

void ReplyStatusError(httplib::Response& res, ReplyStatus status, std::string_view message) {
  if (status == ReplyStatus::kUnavailable) res.set_header("Retry-After", "1");
  http::ReplyError(res, HttpStatusOf(status), ReplyStatusName(status), message);
}

void InvalidArgument(httplib::Response& res, std::string_view message) {
  ReplyStatusError(res, ReplyStatus::kInvalidArgument, message);
}

// The DDS path's words for a replica that is not ready yet.
std::string UnavailableMessage(const TagStore& store) {
  return store.empty()
             ? "no tag map received yet; retry later"
             : fmt::format("receiving the tag map ({} tags so far); retry later", store.size());
}

// "X,Y,R" or "X0,Y0,X1,Y1": exactly `n` numbers, nothing around them. Non-finite numbers parse
// (nan, inf) so that validation names them.
bool ParseNumbers(std::string_view text, size_t n, double* out) {
  for (size_t i = 0; i < n; ++i) {
    const size_t comma = text.find(',');
    const bool last = i + 1 == n;
    if (last != (comma == std::string_view::npos)) return false;
    const std::string_view field = last ? text : text.substr(0, comma);
    if (field.empty()) return false;
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), out[i]);
    if (ec != std::errc() || end != field.data() + field.size()) return false;
    if (!last) text.remove_prefix(comma + 1);
  }
  return true;
}

// The one value of parameter `name`, or nullopt; a repeated one is an error.
StatusOr<std::optional<std::string>> SingleParam(const httplib::Request& req,
                                                 std::string_view name) {
  const std::string key(name);
  const size_t n = req.get_param_value_count(key.c_str());
  if (n == 0) return std::optional<std::string>();
  if (n > 1)
    return InvalidArgumentError(fmt::format("query parameter '{}' given {} times", name, n));
  std::string value = req.get_param_value(key.c_str());
  if (value.size() > kMaxParamChars) {
    return InvalidArgumentError(
        fmt::format("query parameter '{}' is longer than {} characters", name, kMaxParamChars));
  }
  return std::optional<std::string>(std::move(value));
}

std::string Quoted(std::string_view text) {
  std::string shown;
  for (char c : text.substr(0, 40)) {
    shown += (c >= 0x20 && c < 0x7f) ? c : '?';
  }
  if (text.size() > 40) shown += "...";
  return "'" + shown + "'";
}

}  // namespace

InventoryHttpApi::InventoryHttpApi(const SharedTagStore& tags, const SharedChangeLog& changes,
                                   HttpApiOptions options)
    : tags_(tags), changes_(changes), options_(options) {}

void InventoryHttpApi::Mount(httplib::Server& routes) const {
  routes.Get(kOpenApiPath, [](const httplib::Request&, httplib::Response& res) {
    const std::string_view doc = OpenApiDocument();
    res.status = 200;
    res.set_content(doc.data(), doc.size(), "application/json");
  });
  routes.Get(R"(/v1/tags/([^/]+))", [this](const httplib::Request& req, httplib::Response& res) {
    Counted(QueryKind::kWhere, res, [&] { GetTag(req, res); });
  });
  routes.Get("/v1/tags", [this](const httplib::Request& req, httplib::Response& res) {
    Counted(req.has_param("box") ? QueryKind::kBox : QueryKind::kNear, res,
            [&] { ListTags(req, res); });
  });
  routes.Post("/v1/tags:lookup", [this](const httplib::Request& req, httplib::Response& res) {
    Counted(QueryKind::kWhere, res, [&] { Lookup(req, res); });
  });
  routes.Get("/v1/changes", [this](const httplib::Request& req, httplib::Response& res) {
    Counted(QueryKind::kChanges, res, [&] { ListChanges(req, res); });
  });
}

void InventoryHttpApi::Counted(QueryKind kind, const httplib::Response& res,
                               const std::function<void()>& handle) const {
  const auto start = std::chrono::steady_clock::now();
  handle();
  if (!options_.on_query) return;
  const ReplyStatus status = res.status == 200   ? ReplyStatus::kOk
                             : res.status == 404 ? ReplyStatus::kNotFound
                             : res.status == 503 ? ReplyStatus::kUnavailable
                             : res.status >= 500 ? ReplyStatus::kInternal
                                                 : ReplyStatus::kInvalidArgument;
  options_.on_query(
      kind, status,
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
}

void InventoryHttpApi::GetTag(const httplib::Request& req, httplib::Response& res) const {
  if (!req.params.empty()) {
    return InvalidArgument(res, "GET /v1/tags/{epc} takes no query parameters");
  }
  const std::string epc_text = req.matches[1];
  InventoryRequestMsg request;
  request.kind = QueryKind::kWhere;
  request.limit = 1;
  StatusOr<slam::Epc> epc = ParseEpcText(epc_text);
  if (!epc.ok()) return InvalidArgument(res, epc.status().message());
  request.epc = *epc;
  if (!tags_.ready()) {
    return ReplyStatusError(res, ReplyStatus::kUnavailable,
                            tags_.Read([](const TagStore& s) { return UnavailableMessage(s); }));
  }
  const InventoryReplyMsg reply =
      tags_.Read([&](const TagStore& store) { return Answer(store, request, options_.limits); });
  if (reply.status != ReplyStatus::kOk) return ReplyStatusError(res, reply.status, reply.message);
  http::ReplyJson(res, 200, ReplyDocument(QueryJson(request, epc_text), reply, request));
}

void InventoryHttpApi::ListTags(const httplib::Request& req, httplib::Response& res) const {
  for (const auto& [key, value] : req.params) {
    if (key != kNearParam && key != kBoxParam && key != kLimitParam && key != kPageTokenParam &&
        key != kStateParam) {
      return InvalidArgument(res,
                             fmt::format("unknown query parameter {}; GET /v1/tags takes "
                                         "near=X,Y,R or box=X0,Y0,X1,Y1, state, limit, page_token",
                                         Quoted(key)));
    }
  }
  StatusOr<std::optional<std::string>> near = SingleParam(req, kNearParam);
  StatusOr<std::optional<std::string>> box = SingleParam(req, kBoxParam);
  StatusOr<std::optional<std::string>> limit = SingleParam(req, kLimitParam);
  StatusOr<std::optional<std::string>> page_token = SingleParam(req, kPageTokenParam);
  StatusOr<std::optional<std::string>> state = SingleParam(req, kStateParam);
  for (const auto* p : {&near, &box, &limit, &page_token, &state}) {
    if (!p->ok()) return InvalidArgument(res, p->status().message());
  }
  if (near->has_value() == box->has_value()) {
    return InvalidArgument(res, "give exactly one of near=X,Y,R and box=X0,Y0,X1,Y1");
  }
  InventoryRequestMsg request;
  request.limit = options_.limits.default_limit;
  if (near->has_value()) {
    request.kind = QueryKind::kNear;
    double v[3];
    if (!ParseNumbers(**near, 3, v)) {
      return InvalidArgument(
          res, fmt::format("near={}: expected X,Y,R, three numbers separated by commas (m)",
                           Quoted(**near)));
    }
    request.x_m = v[0];
    request.y_m = v[1];
    request.radius_m = v[2];
  } else {
    request.kind = QueryKind::kBox;
    double v[4];
    if (!ParseNumbers(**box, 4, v)) {
      return InvalidArgument(
          res, fmt::format("box={}: expected X0,Y0,X1,Y1, four numbers separated by commas (m)",
                           Quoted(**box)));
    }
    request.x0_m = v[0];
    request.y0_m = v[1];
    request.x1_m = v[2];
    request.y1_m = v[3];
  }
  const char* kind = QueryKindName(request.kind);
  if (state->has_value()) {
    StatusOr<uint32_t> mask = ParseStateFilter(**state);
    if (!mask.ok())
      return InvalidArgument(res, fmt::format("{}: {}", kind, mask.status().message()));
    request.state_mask = *mask;
  }
  if (limit->has_value()) {
    const std::string& text = **limit;
    uint64_t n = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (text.empty() || ec == std::errc::invalid_argument || end != text.data() + text.size()) {
      return InvalidArgument(
          res, fmt::format("{}: result limit {} is not a whole number", kind, Quoted(text)));
    }
    if (ec == std::errc::result_out_of_range || n < 1 || n > options_.limits.max_limit) {
      return InvalidArgument(res, fmt::format("{}: result limit {} is not in 1..{}", kind, text,
                                              options_.limits.max_limit));
    }
    request.limit = static_cast<uint32_t>(n);
  }
  if (const Status valid = ValidateRequest(request, options_.limits); !valid.ok()) {
    return InvalidArgument(res, valid.message());
  }
  std::optional<PageToken> token;
  if (page_token->has_value()) {
    StatusOr<PageToken> decoded = DecodePageToken(**page_token);
    if (!decoded.ok()) return InvalidArgument(res, decoded.status().message());
    if (decoded->query_fingerprint != QueryFingerprint(request)) {
      return InvalidArgument(res,
                             "page_token belongs to another query; repeat the near or box (and "
                             "state) of the first page with it");
    }
    token = *decoded;
  }
  if (!tags_.ready()) {
    return ReplyStatusError(res, ReplyStatus::kUnavailable,
                            tags_.Read([](const TagStore& s) { return UnavailableMessage(s); }));
  }

  struct Page {
    InventoryReplyMsg reply;
    size_t matched = 0;
    uint64_t generation = 0;
    bool stale = false;
  };
  const Page page = tags_.Read([&](const TagStore& store) {
    Page p;
    p.generation = store.updates();
    if (token && token->generation != p.generation) {
      p.stale = true;
      p.reply.map_version = store.map_version();
      return p;
    }
    const size_t offset = token ? static_cast<size_t>(token->offset) : 0;
    p.reply = AnswerPage(store, request, options_.limits, offset, &p.matched);
    return p;
  });
  if (page.stale) {
    return http::ReplyError(
        res, 409, "map_changed",
        fmt::format("the tag map changed since this listing began (now map version {}); list "
                    "again without page_token",
                    page.reply.map_version));
  }
  if (page.reply.status != ReplyStatus::kOk) {
    return ReplyStatusError(res, page.reply.status, page.reply.message);
  }
  nlohmann::json doc = ReplyDocument(QueryJson(request, ""), page.reply, request);
  const uint64_t next = (token ? token->offset : 0) + page.reply.results.size();
  if (next < page.matched) {
    doc["next_page_token"] = EncodePageToken({.generation = page.generation,
                                              .offset = next,
                                              .query_fingerprint = QueryFingerprint(request)});
  }
  http::ReplyJson(res, 200, doc);
}

void InventoryHttpApi::Lookup(const httplib::Request& req, httplib::Response& res) const {
  // Not req.params: httplib also fills them from a form-encoded body (curl -d without a
  // Content-Type), which is still read as JSON here.
  if (req.target.find('?') != std::string::npos) {
    return InvalidArgument(res, "POST /v1/tags:lookup takes no query parameters");
  }
  const nlohmann::json body = nlohmann::json::parse(req.body, nullptr, /*allow_exceptions=*/false);
  if (body.is_discarded()) {
    return InvalidArgument(res, "body is not JSON; send {\"epcs\": [\"EPC\", ...]}");
  }
  if (!body.is_object() || !body.contains("epcs") || !body["epcs"].is_array() || body.size() != 1) {
    return InvalidArgument(res, "body must be {\"epcs\": [\"EPC\", ...]} and nothing else");
  }
  const nlohmann::json& list = body["epcs"];
  if (list.size() > options_.max_lookup_epcs) {
    return http::ReplyError(res, 413, "payload_too_large",
                            fmt::format("{} EPCs exceed the limit of {} per lookup; split them",
                                        list.size(), options_.max_lookup_epcs));
  }
  if (list.empty()) {
    return InvalidArgument(
        res, fmt::format("epcs is empty; give 1 to {} EPCs", options_.max_lookup_epcs));
  }
  std::vector<slam::Epc> epcs;
  epcs.reserve(list.size());
  for (size_t i = 0; i < list.size(); ++i) {
    if (!list[i].is_string()) {
      return InvalidArgument(res, fmt::format("epcs[{}] is not a string", i));
    }
    StatusOr<slam::Epc> epc = ParseEpcText(list[i].get_ref<const std::string&>());
    if (!epc.ok())
      return InvalidArgument(res, fmt::format("epcs[{}]: {}", i, epc.status().message()));
    epcs.push_back(*epc);
  }
  if (!tags_.ready()) {
    return ReplyStatusError(res, ReplyStatus::kUnavailable,
                            tags_.Read([](const TagStore& s) { return UnavailableMessage(s); }));
  }
  // Copies under the lock, JSON outside it: the loop's writes wait for the copying only.
  std::vector<std::optional<transport::TagMapEntryMsg>> found(epcs.size());
  const uint64_t map_version = tags_.Read([&](const TagStore& store) {
    for (size_t i = 0; i < epcs.size(); ++i) {
      if (const transport::TagMapEntryMsg* e = store.Find(epcs[i])) found[i] = *e;
    }
    return store.map_version();
  });
  InventoryRequestMsg where;
  where.kind = QueryKind::kWhere;
  nlohmann::json results = nlohmann::json::array();
  nlohmann::json not_found = nlohmann::json::array();
  for (size_t i = 0; i < epcs.size(); ++i) {
    if (found[i]) {
      results.push_back(ResultJson(*found[i], where));
    } else {
      not_found.push_back(epcs[i].ToString());
    }
  }
  const size_t count = results.size();
  http::ReplyJson(res, 200,
                  {{"query", {{"kind", "lookup"}, {"epcs", list}}},
                   {"status", "ok"},
                   {"message", ""},
                   {"map_version", map_version},
                   {"count", count},
                   {"results", std::move(results)},
                   {"not_found", std::move(not_found)}});
}

void InventoryHttpApi::ListChanges(const httplib::Request& req, httplib::Response& res) const {
  for (const auto& [key, value] : req.params) {
    if (key != kSinceParam && key != kKindParam && key != kLimitParam && key != kPageTokenParam) {
      return InvalidArgument(res, fmt::format("unknown query parameter {}; GET /v1/changes takes "
                                              "since, kind, limit, page_token",
                                              Quoted(key)));
    }
  }
  StatusOr<std::optional<std::string>> since = SingleParam(req, kSinceParam);
  StatusOr<std::optional<std::string>> kind = SingleParam(req, kKindParam);
  StatusOr<std::optional<std::string>> limit = SingleParam(req, kLimitParam);
  StatusOr<std::optional<std::string>> page_token = SingleParam(req, kPageTokenParam);
  for (const auto* p : {&since, &kind, &limit, &page_token}) {
    if (!p->ok()) return InvalidArgument(res, p->status().message());
  }
  InventoryRequestMsg request;
  request.kind = QueryKind::kChanges;
  request.limit = options_.limits.default_limit;
  if (since->has_value()) {
    double v = 0.0;
    if (!ParseNumbers(**since, 1, &v)) {
      return InvalidArgument(
          res,
          fmt::format("changes: since={} is not a number (fleet-clock seconds)", Quoted(**since)));
    }
    request.since_s = v;
  }
  if (kind->has_value()) {
    StatusOr<uint32_t> mask = ParseChangeKindFilter(**kind);
    if (!mask.ok())
      return InvalidArgument(res, fmt::format("changes: {}", mask.status().message()));
    request.change_kind_mask = *mask;
  }
  if (limit->has_value()) {
    const std::string& text = **limit;
    uint64_t n = 0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), n);
    if (text.empty() || ec == std::errc::invalid_argument || end != text.data() + text.size()) {
      return InvalidArgument(
          res, fmt::format("changes: result limit {} is not a whole number", Quoted(text)));
    }
    if (ec == std::errc::result_out_of_range || n < 1 || n > options_.limits.max_limit) {
      return InvalidArgument(res, fmt::format("changes: result limit {} is not in 1..{}", text,
                                              options_.limits.max_limit));
    }
    request.limit = static_cast<uint32_t>(n);
  }
  if (const Status valid = ValidateRequest(request, options_.limits); !valid.ok()) {
    return InvalidArgument(res, valid.message());
  }
  if (page_token->has_value()) {
    StatusOr<PageToken> decoded = DecodePageToken(**page_token);
    if (!decoded.ok()) return InvalidArgument(res, decoded.status().message());
    if (decoded->generation != 0 || decoded->query_fingerprint != QueryFingerprint(request)) {
      return InvalidArgument(res,
                             "page_token belongs to another query; repeat the since and kind of "
                             "the first page with it");
    }
    request.after_seq = decoded->offset;
  }
  if (changes_.settling()) {
    return ReplyStatusError(res, ReplyStatus::kUnavailable, changes_.Read([](const ChangeLog& log) {
      return fmt::format("receiving the tag changes ({} so far); retry later", log.size());
    }));
  }
  size_t matched = 0;
  const InventoryReplyMsg reply = changes_.Read(
      [&](const ChangeLog& log) { return AnswerChanges(log, request, options_.limits, &matched); });
  if (reply.status != ReplyStatus::kOk) return ReplyStatusError(res, reply.status, reply.message);
  nlohmann::json doc = ReplyDocument(QueryJson(request, ""), reply, request);
  if (matched > reply.changes.size()) {
    doc["next_page_token"] = EncodePageToken({.generation = 0,
                                              .offset = reply.changes.back().seq,
                                              .query_fingerprint = QueryFingerprint(request)});
  }
  http::ReplyJson(res, 200, doc);
}

}  // namespace tagfleet::inventory
