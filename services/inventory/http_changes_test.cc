// GET /v1/changes on an in-process server: the document, the since and kind filters, paging by
// seq, errors, and 503 while a change history is still arriving.
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "services/inventory/change_query.h"
#include "services/inventory/http_front_end.h"
#include "services/inventory/tag_json.h"

namespace tagfleet::inventory {
namespace {

using slam::TagChangeKind;
using ::testing::HasSubstr;
using transport::TagChangeMsg;

TagChangeMsg Change(uint64_t seq, TagChangeKind kind, double detected_s) {
  TagChangeMsg c;
  c.seq = seq;
  c.epc = *slam::Epc::Parse(fmt::format("E28011606000020000{:06X}", seq % 7));
  c.kind = kind;
  c.detected_s = detected_s;
  c.change_s = detected_s - 5.0;
  if (slam::HasOldPosition(kind)) {
    c.old_x_m = 1.0 + static_cast<double>(seq);
    c.old_y_m = 2.0;
  }
  if (slam::HasNewPosition(kind)) {
    c.new_x_m = 3.0;
    c.new_y_m = 4.0 + static_cast<double>(seq);
  }
  c.map_version = 5;
  return c;
}

class HttpChangesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // 30 changes, one a second from t = 100 s, the kinds in turn.
    changes_.Write([](ChangeLog& log) {
      for (uint64_t seq = 1; seq <= 30; ++seq) {
        log.Add(Change(seq, slam::kTagChangeKinds[seq % 3], 99.0 + static_cast<double>(seq)));
      }
    });
    InventoryHttpOptions options;
    options.server.listen = {"127.0.0.1", 0};
    options.server.worker_threads = 2;
    front_end_ = std::make_unique<InventoryHttpFrontEnd>(tags_, changes_, std::move(options));
    ASSERT_TRUE(front_end_->Start().ok());
    client_ = std::make_unique<httplib::Client>("127.0.0.1", front_end_->port());
  }
  void TearDown() override { front_end_->Stop(); }

  std::pair<int, nlohmann::json> Get(const std::string& path) {
    const auto res = client_->Get(path.c_str());
    if (!res) {
      ADD_FAILURE() << "no response to GET " << path;
      return {0, nullptr};
    }
    EXPECT_EQ(res->get_header_value("Content-Type"), "application/json") << path;
    return {res->status, nlohmann::json::parse(res->body, nullptr, false)};
  }
  void ExpectInvalid(const std::string& path, const std::string& words) {
    const auto [status, body] = Get(path);
    EXPECT_EQ(status, 400) << path << " " << body.dump();
    EXPECT_EQ(body.value("status", ""), "invalid_argument") << path;
    EXPECT_THAT(body.value("message", ""), HasSubstr(words)) << path;
  }
  std::vector<uint64_t> Seqs(const nlohmann::json& doc) {
    std::vector<uint64_t> seqs;
    for (const auto& r : doc["results"]) seqs.push_back(r["seq"].get<uint64_t>());
    return seqs;
  }

  SharedTagStore tags_;  // Never ready: changes do not wait for the tag map.
  SharedChangeLog changes_;
  std::unique_ptr<InventoryHttpFrontEnd> front_end_;
  std::unique_ptr<httplib::Client> client_;
};

TEST_F(HttpChangesTest, SinceAndKindSelectAndTheDocumentIsTheCliOne) {
  const auto [status, doc] = Get("/v1/changes?since=120&kind=missing,moved");
  ASSERT_EQ(status, 200) << doc.dump();
  // seq s is detected at 99 + s and of kind s % 3 (moved 0, appeared 1, missing 2).
  std::vector<uint64_t> expected;
  for (uint64_t s = 21; s <= 30; ++s)
    if (s % 3 != 1) expected.push_back(s);
  EXPECT_EQ(Seqs(doc), expected);
  EXPECT_EQ(doc["count"], expected.size());
  EXPECT_EQ(doc["status"], "ok");
  EXPECT_EQ(doc["message"], "");
  EXPECT_EQ(doc["map_version"], 5);
  EXPECT_FALSE(doc.contains("next_page_token"));

  transport::InventoryRequestMsg request;
  request.kind = transport::QueryKind::kChanges;
  request.since_s = 120.0;
  request.change_kind_mask = *ParseChangeKindFilter("moved,missing");
  const transport::InventoryReplyMsg reply =
      changes_.Read([&](const ChangeLog& log) { return AnswerChanges(log, request, {}); });
  EXPECT_EQ(doc, ReplyDocument(QueryJson(request, ""), reply, request));

  // A missing change has only its old position, an appeared one only its new.
  for (const auto& r : doc["results"]) {
    EXPECT_EQ(r.contains("old_x_m"), r["kind"] != "appeared") << r.dump();
    EXPECT_EQ(r.contains("new_x_m"), r["kind"] != "missing") << r.dump();
  }
  const auto [all_status, all] = Get("/v1/changes");
  EXPECT_EQ(all_status, 200);
  EXPECT_EQ(all["count"], 30);
  EXPECT_EQ(all["query"]["since_s"], 0.0);
}

TEST_F(HttpChangesTest, PagesFollowTheSeqOrderAndNewChangesDoNotBreakThem) {
  std::vector<uint64_t> seen;
  std::string path = "/v1/changes?since=100&limit=7";
  for (int page = 0; page < 10; ++page) {
    const auto [status, doc] = Get(path);
    ASSERT_EQ(status, 200) << doc.dump();
    for (uint64_t s : Seqs(doc)) seen.push_back(s);
    if (page == 1) {
      // Changes detected meanwhile come after the page's cursor: the listing picks them up.
      changes_.Write([](ChangeLog& log) { log.Add(Change(31, TagChangeKind::kMoved, 200.0)); });
    }
    if (!doc.contains("next_page_token")) break;
    path = "/v1/changes?since=100&limit=7&page_token=" + doc["next_page_token"].get<std::string>();
  }
  std::vector<uint64_t> expected;
  for (uint64_t s = 1; s <= 31; ++s) expected.push_back(s);  // seq 1 is at 100 s: since is >=
  EXPECT_EQ(seen, expected);

  const auto [status, first] = Get("/v1/changes?limit=2");
  ASSERT_EQ(status, 200);
  EXPECT_THAT(first["message"].get<std::string>(), HasSubstr("31 changes matched"));
  const std::string token = first["next_page_token"];
  ExpectInvalid("/v1/changes?limit=2&since=5&page_token=" + token, "belongs to another query");
  ExpectInvalid("/v1/changes?kind=moved&page_token=" + token, "belongs to another query");
  ExpectInvalid("/v1/changes?page_token=zz", "malformed page_token");
}

TEST_F(HttpChangesTest, BadParametersAreRefusedWithTheirWords) {
  ExpectInvalid("/v1/changes?since=-1", "since -1 s is negative");
  ExpectInvalid("/v1/changes?since=nan", "not a finite number");
  ExpectInvalid("/v1/changes?since=soon", "since='soon' is not a number");
  ExpectInvalid("/v1/changes?since=1&since=2", "given 2 times");
  ExpectInvalid("/v1/changes?kind=lost",
                "'lost' is not a change kind; give one or more of moved, appeared or missing");
  ExpectInvalid("/v1/changes?kind=moved,", "an empty name");
  ExpectInvalid("/v1/changes?limit=0", "result limit 0 is not in 1..10000");
  ExpectInvalid("/v1/changes?limit=x", "is not a whole number");
  ExpectInvalid("/v1/changes?state=present", "unknown query parameter 'state'");
}

TEST_F(HttpChangesTest, UnavailableWhileTheHistoryArrivesAndEmptyIsAnAnswer) {
  changes_.SetSettling(true);
  const auto [status, body] = Get("/v1/changes");
  EXPECT_EQ(status, 503);
  EXPECT_EQ(body.value("status", ""), "unavailable");
  EXPECT_THAT(body.value("message", ""), HasSubstr("receiving the tag changes (30 so far)"));
  changes_.SetSettling(false);
  const auto [none_status, none] = Get("/v1/changes?since=1000");
  EXPECT_EQ(none_status, 200);
  EXPECT_EQ(none["count"], 0);
  EXPECT_TRUE(none["results"].empty());
}

}  // namespace
}  // namespace tagfleet::inventory
