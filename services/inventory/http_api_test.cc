#include "services/inventory/http_api.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "http/server.h"
#include "services/inventory/http_front_end.h"
#include "services/inventory/openapi_document.h"
#include "services/inventory/page_token.h"
#include "services/inventory/tag_json.h"

namespace tagfleet::inventory {
namespace {

using ::testing::HasSubstr;
using transport::InventoryRequestMsg;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::TagMapEntryMsg;

std::string EpcText(uint64_t n) { return fmt::format("E28011606000020000{:06X}", n); }

TagMapEntryMsg Entry(uint64_t n, double x, double y, uint64_t map_version = 3) {
  TagMapEntryMsg e;
  e.epc = *slam::Epc::Parse(EpcText(n));
  e.x_m = x;
  e.y_m = y;
  e.cov_xx_m2 = 0.01 + 0.001 * static_cast<double>(n % 40);
  e.cov_xy_m2 = 0.002;
  e.cov_yy_m2 = 0.02;
  e.n_reads = 1 + static_cast<uint32_t>(n % 12);
  e.last_seen_s = 1000.0 + static_cast<double>(n);
  e.last_robot = fmt::format("r{}", 1 + n % 3);
  e.map_version = map_version;
  return e;
}

// The 400-tag map of tests/inventory_http_test.sh: 10 shelves of 40 tags every 0.5 m, every
// eighth tag (i % 8 == 7) unplaced.
void Fill(SharedTagStore& tags, uint64_t map_version = 3) {
  tags.Write([&](TagStore& store) {
    for (uint64_t i = 0; i < 400; ++i) {
      TagMapEntryMsg e = Entry(i, 0.5 * static_cast<double>(i % 40),
                               2.0 * static_cast<double>(i / 40), map_version);
      if (i % 8 == 7) e.state = slam::TagState::kUnplaced;
      ASSERT_TRUE(store.Upsert(e).ok());
    }
  });
}

class HttpApiTest : public ::testing::Test {
 protected:
  void StartServer(InventoryHttpOptions options = {}) {
    options.server.listen = {"127.0.0.1", 0};
    options.server.max_body_bytes = 64 * 1024;
    options.server.worker_threads = 2;
    front_end_ = std::make_unique<InventoryHttpFrontEnd>(tags_, changes_, std::move(options));
    ASSERT_TRUE(front_end_->Start().ok());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", front_end_->port());
  }
  void SetUp() override {
    Fill(tags_);
    tags_.SetReady();
  }
  void TearDown() override {
    if (front_end_) front_end_->Stop();
  }

  // GET path; the status and the parsed body.
  std::pair<int, nlohmann::json> Get(const std::string& path,
                                     const httplib::Headers& headers = {}) {
    const auto res = client_->Get(path.c_str(), headers);
    if (!res) {
      ADD_FAILURE() << "no response to GET " << path;
      return {0, nullptr};
    }
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << path;
    return {res->status, nlohmann::json::parse(res->body, nullptr, false)};
  }
  std::pair<int, nlohmann::json> Post(const std::string& path, const std::string& body) {
    const auto res = client_->Post(path.c_str(), body, "application/json");
    if (!res) {
      ADD_FAILURE() << "no response to POST " << path;
      return {0, nullptr};
    }
    return {res->status, nlohmann::json::parse(res->body, nullptr, false)};
  }
  // Expects an error: HTTP `status`, JSON body {status: reason, message containing `words`}.
  void ExpectError(const std::pair<int, nlohmann::json>& reply, int status,
                   const std::string& reason, const std::string& words) {
    EXPECT_EQ(reply.first, status) << reply.second.dump();
    EXPECT_EQ(reply.second.value("status", ""), reason) << reply.second.dump();
    EXPECT_THAT(reply.second.value("message", ""), HasSubstr(words));
    EXPECT_EQ(reply.second.size(), 2u) << reply.second.dump();
  }

  SharedTagStore tags_;
  SharedChangeLog changes_;
  std::unique_ptr<InventoryHttpFrontEnd> front_end_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpApiTest, GetTagAnswersTheDocumentOfTagfleetQueryJson) {
  StartServer();
  const std::string epc = EpcText(399);
  const auto [status, doc] = Get("/v1/tags/" + epc);
  ASSERT_EQ(status, 200);
  InventoryRequestMsg request;
  request.kind = QueryKind::kWhere;
  request.epc = *slam::Epc::Parse(epc);
  request.limit = 1;
  const auto expected = ReplyDocument(QueryJson(request, epc),
                                      Answer(tags_.writer_view(), request, QueryLimits{}), request);
  EXPECT_EQ(doc, expected);
  EXPECT_EQ(doc["results"][0]["x_m"], 19.5);
  EXPECT_EQ(doc["results"][0]["y_m"], 18.0);
  EXPECT_EQ(doc["results"][0]["last_robot"], "r1");
  EXPECT_EQ(doc["results"][0]["state"], "unplaced");
  EXPECT_EQ(doc["map_version"], 3);
  EXPECT_FALSE(doc["results"][0].contains("distance_m"));
  EXPECT_EQ(Get("/v1/tags/" + EpcText(398)).second["results"][0]["state"], "present");
  // Either case; the query echoes what was asked.
  const auto lower = Get("/v1/tags/e2801160600002000000018f");
  EXPECT_EQ(lower.first, 200);
  EXPECT_EQ(lower.second["results"], doc["results"]);
  EXPECT_EQ(lower.second["query"]["epc"], "e2801160600002000000018f");
}

TEST_F(HttpApiTest, EveryAnsweredQueryIsReportedWithItsKindAndStatus) {
  std::mutex mu;
  std::vector<std::pair<QueryKind, ReplyStatus>> seen;
  InventoryHttpOptions options;
  options.api.on_query = [&](QueryKind kind, ReplyStatus status, double seconds) {
    EXPECT_GE(seconds, 0.0);
    std::lock_guard<std::mutex> lock(mu);
    seen.emplace_back(kind, status);
  };
  StartServer(std::move(options));
  Get("/v1/tags/" + EpcText(5));
  Get("/v1/tags/" + EpcText(0xFFFFF));
  Get("/v1/tags?near=1,1,-3");
  Get("/v1/tags?box=0,0,2,2");
  std::lock_guard<std::mutex> lock(mu);
  ASSERT_EQ(seen.size(), 4u);
  EXPECT_EQ(seen[0], std::make_pair(QueryKind::kWhere, ReplyStatus::kOk));
  EXPECT_EQ(seen[1], std::make_pair(QueryKind::kWhere, ReplyStatus::kNotFound));
  EXPECT_EQ(seen[2], std::make_pair(QueryKind::kNear, ReplyStatus::kInvalidArgument));
  EXPECT_EQ(seen[3], std::make_pair(QueryKind::kBox, ReplyStatus::kOk));
}

TEST_F(HttpApiTest, GetTagErrors) {
  StartServer();
  ExpectError(Get("/v1/tags/E28011606000020000FFFFFF"), 404, "not_found",
              "tag E28011606000020000FFFFFF not seen");
  ExpectError(Get("/v1/tags/XYZ"), 400, "invalid_argument",
              "malformed EPC 'XYZ': expected 24 hexadecimal digits, got 3 characters");
  ExpectError(Get("/v1/tags/G2801160600002000000018F"), 400, "invalid_argument",
              "character 1 ('G') is not a hexadecimal digit");
  ExpectError(Get("/v1/tags/E2801160600002000000018F?x=1"), 400, "invalid_argument",
              "takes no query parameters");
  ExpectError(Get("/v1/tags/%00%01"), 400, "invalid_argument",
              "malformed EPC '?"
              "?'");
  ExpectError(Get("/v1/tags/" + std::string(5000, 'A')), 400, "invalid_argument",
              "got 5000 characters");
}

TEST_F(HttpApiTest, NearAndBoxAnswerLikeTheEngine) {
  StartServer();
  auto [status, doc] = Get("/v1/tags?near=10,9,1.2");
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["count"], 6);
  EXPECT_EQ(doc["query"],
            (nlohmann::json{
                {"kind", "near"}, {"x_m", 10}, {"y_m", 9}, {"radius_m", 1.2}, {"limit", 100}}));
  EXPECT_EQ(doc["results"][0]["epc"], "E280116060000200000000B4");
  EXPECT_EQ(doc["results"][0]["distance_m"], 1.0);
  EXPECT_FALSE(doc.contains("next_page_token"));

  std::tie(status, doc) = Get("/v1/tags?box=2,2,3,4&limit=3");
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["count"], 3);
  EXPECT_EQ(doc["message"],
            "6 tags matched; the 3 nearest to the box centre are returned (limit 3)");
  EXPECT_TRUE(doc.contains("next_page_token"));
  InventoryRequestMsg box;
  box.kind = QueryKind::kBox;
  box.x0_m = 2;
  box.y0_m = 2;
  box.x1_m = 3;
  box.y1_m = 4;
  box.limit = 3;
  nlohmann::json expected =
      ReplyDocument(QueryJson(box, ""), Answer(tags_.writer_view(), box, QueryLimits{}), box);
  doc.erase("next_page_token");
  EXPECT_EQ(doc, expected);
  // Nothing there is an answer, not an error.
  std::tie(status, doc) = Get("/v1/tags?near=500,500,1");
  EXPECT_EQ(status, 200);
  EXPECT_EQ(doc["count"], 0);
}

TEST_F(HttpApiTest, StateListsOnlyTagsOfTheGivenStatesAndPagesWithThem) {
  StartServer();
  auto [status, doc] = Get("/v1/tags?box=0,0,20,20&state=unplaced&limit=1000");
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["count"], 50);
  EXPECT_EQ(doc["query"]["state"], "unplaced");
  for (const auto& r : doc["results"]) EXPECT_EQ(r["state"], "unplaced") << r.dump();
  InventoryRequestMsg box;
  box.kind = QueryKind::kBox;
  box.x1_m = 20;
  box.y1_m = 20;
  box.limit = 1000;
  box.state_mask = slam::TagStateBit(slam::TagState::kUnplaced);
  EXPECT_EQ(
      doc, ReplyDocument(QueryJson(box, ""), Answer(tags_.writer_view(), box, QueryLimits{}), box));
  std::tie(status, doc) = Get("/v1/tags?near=10,9,50&state=present,unplaced&limit=1");
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["query"]["state"], "present,unplaced");
  EXPECT_EQ(doc["message"], "400 tags matched; the 1 nearest to the centre are returned (limit 1)");
  // Pages of a filtered listing continue with the filter, and only with it.
  std::tie(status, doc) = Get("/v1/tags?box=0,0,20,20&state=present&limit=200");
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["count"], 200);
  const std::string token = doc["next_page_token"];
  std::tie(status, doc) = Get("/v1/tags?box=0,0,20,20&state=present&limit=200&page_token=" + token);
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["count"], 150);
  EXPECT_FALSE(doc.contains("next_page_token"));
  ExpectError(Get("/v1/tags?box=0,0,20,20&limit=200&page_token=" + token), 400, "invalid_argument",
              "page_token belongs to another query");
  std::tie(status, doc) = Get("/v1/tags?box=0,0,20,20&state=moved,missing");
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["count"], 0);
}

TEST_F(HttpApiTest, EveryBadListingIsRefusedWithItsReason) {
  InventoryHttpOptions options;
  options.api.limits.max_radius_m = 50;
  options.api.limits.max_box_area_m2 = 1000;
  StartServer(options);
  const auto bad = [&](const std::string& query, const std::string& words) {
    SCOPED_TRACE(query);
    ExpectError(Get("/v1/tags" + query), 400, "invalid_argument", words);
  };
  bad("", "give exactly one of near=X,Y,R and box=X0,Y0,X1,Y1");
  bad("?near=1,1,1&box=0,0,1,1", "give exactly one of");
  bad("?near=1,2", "near='1,2': expected X,Y,R");
  bad("?near=1,2,3,4", "expected X,Y,R");
  bad("?near=a,b,c", "expected X,Y,R");
  bad("?near=1,,2", "expected X,Y,R");
  bad("?near=%201,2,3", "expected X,Y,R");
  bad("?near=1,2,3%20", "expected X,Y,R");
  bad("?near=", "expected X,Y,R");
  bad("?near=1,2,nan", "near: radius nan is not a finite number");
  bad("?near=1,2,inf", "near: radius inf is not a finite number");
  bad("?near=1,2,-1", "near: radius -1 m is negative");
  bad("?near=1,2,-0.001", "is negative");
  bad("?near=1,2,51", "near: radius 51 m exceeds the limit of 50 m");
  bad("?near=nan,2,1", "near: centre (nan, 2) is not a finite point");
  bad("?near=2e6,2,1", "lies outside");
  // (httplib drops a repeated identical key=value pair itself.)
  bad("?near=1,1,1&near=2,2,2", "query parameter 'near' given 2 times");
  bad("?near=1,1,1&colour=red", "unknown query parameter 'colour'");
  bad("?near=1,1,1&limit=0", "near: result limit 0 is not in 1..10000");
  bad("?near=1,1,1&limit=10001", "near: result limit 10001 is not in 1..10000");
  bad("?near=1,1,1&limit=99999999999999999999", "is not in 1..10000");
  bad("?near=1,1,1&limit=abc", "near: result limit 'abc' is not a whole number");
  bad("?near=1,1,1&limit=-3", "is not a whole number");
  bad("?near=1,1,1&limit=", "is not a whole number");
  bad("?box=0,0,1", "expected X0,Y0,X1,Y1");
  bad("?box=5,0,1,1", "box: inverted box, x0 5 > x1 1");
  bad("?box=0,5,1,1", "inverted box, y0 5 > y1 1");
  bad("?box=0,0,100,100", "box: area 10000 m² exceeds the limit of 1000 m²");
  bad("?box=0,0,inf,1", "is not a finite point");
  bad("?near=" + std::string(300, '1'), "longer than 256 characters");
  bad("?near=1,1,1&page_token=zz", "malformed page_token");
  bad("?near=1,1,1&page_token=1.2", "malformed page_token");
  bad("?near=1,1,1&state=lost", "near: state filter 'lost': 'lost' is not a tag state");
  bad("?box=0,0,1,1&state=", "box: state filter '': an empty name is not a tag state");
  bad("?box=0,0,1,1&state=present,,unplaced", "an empty name is not a tag state");
  bad("?near=1,1,1&state=present&state=unplaced", "query parameter 'state' given 2 times");
}

TEST_F(HttpApiTest, PagesCoverTheListingOnceInOrderFromOneMap) {
  StartServer();
  const auto [all_status, all] = Get("/v1/tags?box=0,0,20,20&limit=10000");
  ASSERT_EQ(all_status, 200);
  ASSERT_EQ(all["count"], 400);
  nlohmann::json paged = nlohmann::json::array();
  std::string token;
  int pages = 0;
  do {
    const std::string path =
        "/v1/tags?box=0,0,20,20&limit=7" + (token.empty() ? "" : "&page_token=" + token);
    const auto [status, doc] = Get(path);
    ASSERT_EQ(status, 200) << doc.dump();
    EXPECT_EQ(doc["map_version"], all["map_version"]);
    for (const auto& r : doc["results"]) paged.push_back(r);
    token = doc.value("next_page_token", "");
    ++pages;
    ASSERT_LT(pages, 100);
  } while (!token.empty());
  EXPECT_EQ(pages, 58);  // ceil(400 / 7)
  EXPECT_EQ(paged, all["results"]);

  // A token continues only its own query, and only while the map stays as it was.
  const auto first = Get("/v1/tags?near=10,9,5&limit=2");
  const std::string next = first.second["next_page_token"];
  ExpectError(Get("/v1/tags?near=10,9,6&limit=2&page_token=" + next), 400, "invalid_argument",
              "page_token belongs to another query");
  EXPECT_EQ(Get("/v1/tags?near=10,9,5&limit=5&page_token=" + next).first, 200);
  tags_.Write([](TagStore& store) { ASSERT_TRUE(store.Upsert(Entry(7, 10.0, 9.0, 4)).ok()); });
  ExpectError(Get("/v1/tags?near=10,9,5&limit=2&page_token=" + next), 409, "map_changed",
              "the tag map changed since this listing began (now map version 4)");
  // A token past the end gives an empty page.
  const PageToken far{.generation = tags_.writer_view().updates(),
                      .offset = 100000,
                      .query_fingerprint = QueryFingerprint([] {
                        InventoryRequestMsg r;
                        r.kind = QueryKind::kNear;
                        r.x_m = 10;
                        r.y_m = 9;
                        r.radius_m = 5;
                        return r;
                      }())};
  const auto past = Get("/v1/tags?near=10,9,5&page_token=" + EncodePageToken(far));
  EXPECT_EQ(past.first, 200);
  EXPECT_EQ(past.second["count"], 0);
  EXPECT_FALSE(past.second.contains("next_page_token"));
}

TEST_F(HttpApiTest, LookupAnswersFoundAndNotSeenInTheOrderAsked) {
  StartServer();
  const auto [status, doc] = Post(
      "/v1/tags:lookup",
      R"({"epcs": ["E2801160600002000000018F", "E28011606000020000FFFFFF", "e28011606000020000000000"]})");
  ASSERT_EQ(status, 200) << doc.dump();
  EXPECT_EQ(doc["count"], 2);
  EXPECT_EQ(doc["results"][0]["epc"], "E2801160600002000000018F");
  EXPECT_EQ(doc["results"][1]["epc"], "E28011606000020000000000");
  EXPECT_EQ(doc["not_found"], nlohmann::json::array({"E28011606000020000FFFFFF"}));
  EXPECT_EQ(doc["query"]["kind"], "lookup");
  // A body sent as a form (curl -d without -H) is read as JSON all the same.
  const auto form = client_->Post("/v1/tags:lookup", R"({"epcs": ["E2801160600002000000018F"]})",
                                  "application/x-www-form-urlencoded");
  ASSERT_TRUE(form);
  EXPECT_EQ(form->status, 200) << form->body;
  // The tag documents are those of GET /v1/tags/{epc}.
  EXPECT_EQ(doc["results"][0], Get("/v1/tags/E2801160600002000000018F").second["results"][0]);
}

TEST_F(HttpApiTest, BadLookupBodiesAreRefused) {
  InventoryHttpOptions options;
  options.api.max_lookup_epcs = 5;
  StartServer(options);
  const auto bad = [&](const std::string& body, int status, const std::string& reason,
                       const std::string& words) {
    SCOPED_TRACE(body.substr(0, 80));
    ExpectError(Post("/v1/tags:lookup", body), status, reason, words);
  };
  bad("", 400, "invalid_argument", "body is not JSON");
  bad("{\"epcs\": [", 400, "invalid_argument", "body is not JSON");
  bad("[\"E2801160600002000000018F\"]", 400, "invalid_argument", "body must be {\"epcs\"");
  bad("{\"epcs\": \"E2801160600002000000018F\"}", 400, "invalid_argument", "body must be");
  bad("{\"epcs\": [], \"more\": 1}", 400, "invalid_argument", "and nothing else");
  bad("{\"epcs\": []}", 400, "invalid_argument", "epcs is empty; give 1 to 5 EPCs");
  bad("{\"epcs\": [1]}", 400, "invalid_argument", "epcs[0] is not a string");
  bad("{\"epcs\": [\"E2801160600002000000018F\", \"XYZ\"]}", 400, "invalid_argument",
      "epcs[1]: malformed EPC 'XYZ'");
  bad(R"({"epcs": ["A","A","A","A","A","A"]})", 413, "payload_too_large",
      "6 EPCs exceed the limit of 5 per lookup");
  // Beyond the server's body limit (64 KiB here): refused before parsing.
  const auto huge =
      client_->Post("/v1/tags:lookup", std::string(100 * 1024, ' '), "application/json");
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->status, 413);
  EXPECT_EQ(nlohmann::json::parse(huge->body)["status"], "payload_too_large");
  ExpectError(Post("/v1/tags:lookup?x=1", "{\"epcs\": [\"A\"]}"), 400, "invalid_argument",
              "takes no query parameters");
}

// Readers on the server's workers while the writer (the DDS loop's place) moves tags: every
// answer is whole and from one map version (run under TSan by scripts/sanitize.sh tsan).
TEST_F(HttpApiTest, ReadsWhileTheStoreIsWrittenAreConsistent) {
  StartServer();
  std::atomic<bool> stop{false};
  std::thread writer([&] {
    for (uint64_t version = 4; !stop.load(); ++version) {
      tags_.Write([&](TagStore& store) {
        for (uint64_t i = 0; i < 400; ++i) {
          ASSERT_TRUE(store
                          .Upsert(Entry(i, 0.5 * static_cast<double>(i % 40),
                                        2.0 * static_cast<double>(i / 40), version))
                          .ok());
        }
      });
      // The loop releases the lock between chunks (it takes samples off DDS meanwhile).
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  });
  std::vector<std::thread> readers;
  std::atomic<int> failures{0};
  for (int t = 0; t < 2; ++t) {
    readers.emplace_back([&] {
      httplib::Client client("127.0.0.1", front_end_->port());
      for (int i = 0; i < 50; ++i) {
        const auto res = client.Get("/v1/tags?box=0,0,20,20&limit=10000");
        if (!res || res->status != 200) {
          ++failures;
          continue;
        }
        const auto doc = nlohmann::json::parse(res->body);
        if (doc["count"] != 400) ++failures;
        for (const auto& r : doc["results"]) {
          if (r["map_version"] != doc["map_version"]) ++failures;
        }
      }
    });
  }
  for (auto& r : readers) r.join();
  stop.store(true);
  writer.join();
  EXPECT_EQ(failures.load(), 0);
}

TEST(HttpApiAvailabilityTest, UnavailableUntilTheMapIsComplete) {
  SharedTagStore tags;
  InventoryHttpOptions options;
  options.server.listen = {"127.0.0.1", 0};
  SharedChangeLog changes;
  InventoryHttpFrontEnd front_end(tags, changes, options);
  ASSERT_TRUE(front_end.Start().ok());
  httplib::Client client("127.0.0.1", front_end.port());
  const auto expect_503 = [&](const httplib::Result& res, const std::string& words) {
    ASSERT_TRUE(res);
    EXPECT_EQ(res->status, 503);
    EXPECT_EQ(res->get_header_value("Retry-After"), "1");
    const auto body = nlohmann::json::parse(res->body);
    EXPECT_EQ(body["status"], "unavailable");
    EXPECT_THAT(body["message"].get<std::string>(), HasSubstr(words));
  };
  expect_503(client.Get("/v1/tags/E2801160600002000000018F"),
             "no tag map received yet; retry later");
  Fill(tags);
  expect_503(client.Get("/v1/tags?near=1,1,1"), "receiving the tag map (400 tags so far)");
  expect_503(client.Post("/v1/tags:lookup", R"({"epcs": ["E2801160600002000000018F"]})",
                         "application/json"),
             "receiving the tag map");
  // Bad input is refused as such even before the map is there.
  const auto bad = client.Get("/v1/tags?near=1,1,-1");
  ASSERT_TRUE(bad);
  EXPECT_EQ(bad->status, 400);
  tags.SetReady();
  const auto ok = client.Get("/v1/tags/E2801160600002000000018F");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  front_end.Stop();
}

TEST_F(HttpApiTest, ServesTheCheckedInOpenApiDocument) {
  StartServer();
  const auto res = client_->Get("/openapi.json");
  ASSERT_TRUE(res);
  EXPECT_EQ(res->status, 200);
  EXPECT_EQ(res->body, OpenApiDocument());
  const char* src = std::getenv("TAGFLEET_SOURCE_DIR");
  ASSERT_NE(src, nullptr) << "TAGFLEET_SOURCE_DIR must name the source tree";
  std::ifstream file(std::string(src) + "/services/inventory/openapi.json");
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(res->body, text.str());
  const auto doc = nlohmann::json::parse(res->body);
  for (const char* path :
       {"/v1/tags/{epc}", "/v1/tags", "/v1/tags:lookup", "/v1/changes", kOpenApiPath}) {
    EXPECT_TRUE(doc["paths"].contains(path)) << path;
  }
}

TEST_F(HttpApiTest, TokensGuardTheApiButNotTheDocument) {
  InventoryHttpOptions options;
  auto tokens = http::BearerTokens::Parse("ops 0123456789abcdef0123\n", "tokens");
  ASSERT_TRUE(tokens.ok());
  options.access.tokens = std::move(*tokens);
  StartServer(options);
  ExpectError(Get("/v1/tags/E2801160600002000000018F"), 401, "unauthenticated",
              "give a bearer token");
  ExpectError(Get("/v1/tags/E2801160600002000000018F", {{"Authorization", "Bearer wrong"}}), 401,
              "unauthenticated", "not known");
  EXPECT_EQ(
      Get("/v1/tags/E2801160600002000000018F", {{"Authorization", "Bearer 0123456789abcdef0123"}})
          .first,
      200);
  EXPECT_EQ(client_->Get("/openapi.json")->status, 200);
  EXPECT_EQ(front_end_->policy().unauthenticated(), 2u);
}

}  // namespace
}  // namespace tagfleet::inventory
