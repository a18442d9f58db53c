// The service over DDS in one process: late-joining replicas, answers equal across replicas,
// request floods. Each test runs in a partition of its own, in a domain taken from the pid.
#include "services/inventory/inventory_service.h"

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <map>
#include <thread>
#include <vector>

#include "services/inventory/inventory_client.h"
#include "transport/test_support.h"
#include "transport/testing/raw_sample_writer.h"

namespace tagfleet::inventory {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;
using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::Participant;
using transport::Publisher;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::Subscriber;
using transport::TagMapEntryMsg;
using transport::testing::Eventually;
using transport::testing::MakeParticipant;
using transport::testing::TestDomain;
using transport::testing::TestPartition;

constexpr milliseconds kTimeout{10000};

slam::Epc EpcOf(uint64_t n) { return *slam::Epc::Parse(fmt::format("E2801160600002{:010X}", n)); }

// Tags on shelves: rows every 2 m, a tag every 0.5 m along a row, a little scatter.
std::vector<TagMapEntryMsg> Shelves(int n) {
  std::vector<TagMapEntryMsg> out;
  for (int i = 0; i < n; ++i) {
    TagMapEntryMsg e;
    e.epc = EpcOf(static_cast<uint64_t>(i));
    e.x_m = 0.5 * (i % 80) + 0.01 * (i % 7);
    e.y_m = 2.0 * (i / 80) + 0.013 * (i % 5);
    e.cov_xx_m2 = 0.02 + 0.001 * (i % 3);
    e.cov_xy_m2 = 0.001 * (i % 2);
    e.cov_yy_m2 = 0.03;
    e.n_reads = static_cast<uint32_t>(1 + i % 9);
    e.last_seen_s = 1000.0 + i;
    e.last_robot = i % 2 ? "r1" : "r2";
    e.map_version = 5;
    out.push_back(e);
  }
  return out;
}

InventoryRequestMsg Near(double x, double y, double r, uint32_t limit = 100) {
  InventoryRequestMsg q;
  q.kind = QueryKind::kNear;
  q.x_m = x;
  q.y_m = y;
  q.radius_m = r;
  q.limit = limit;
  return q;
}

InventoryRequestMsg Box(double x0, double y0, double x1, double y1) {
  InventoryRequestMsg q;
  q.kind = QueryKind::kBox;
  q.x0_m = x0;
  q.y0_m = y0;
  q.x1_m = x1;
  q.y1_m = y1;
  return q;
}

InventoryRequestMsg Where(uint64_t n) {
  InventoryRequestMsg q;
  q.kind = QueryKind::kWhere;
  q.epc = EpcOf(n);
  q.limit = 1;
  return q;
}

class InventoryServiceTest : public ::testing::Test {
 protected:
  InventoryServiceTest() : participant_(MakeParticipant()), other_participant_(MakeParticipant()) {}

  InventoryServiceOptions Options(const std::string& name, const std::string& query_suffix) {
    InventoryServiceOptions o;
    o.name = name;
    o.domain = TestDomain();
    o.partition = TestPartition();
    o.query_partition = TestPartition() + query_suffix;
    o.status_period = milliseconds(0);
    return o;
  }

  std::unique_ptr<InventoryService> MakeService(InventoryServiceOptions o) {
    StatusOr<std::unique_ptr<InventoryService>> s = InventoryService::Create(std::move(o));
    EXPECT_TRUE(s.ok()) << s.status().ToString();
    return s.ok() ? std::move(*s) : nullptr;
  }

  InventoryClient MakeClient(const std::string& query_suffix, const std::string& id = "") {
    InventoryClientOptions o;
    o.client_id = id;
    o.partition = TestPartition() + query_suffix;
    StatusOr<InventoryClient> c = InventoryClient::Create(participant_, o);
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    return std::move(*c);
  }

  Publisher<TagMapEntryMsg> MakeMapPublisher() {
    transport::PublisherOptions o;
    o.partition = TestPartition();
    auto p = Publisher<TagMapEntryMsg>::Create(participant_, o);
    EXPECT_TRUE(p.ok()) << p.status().ToString();
    return std::move(*p);
  }

  Participant participant_;
  // A second client process: the service's fairness is per participant.
  Participant other_participant_;
};

// Everything but the ids, which differ between clients.
void ExpectSameAnswer(const InventoryReplyMsg& a, const InventoryReplyMsg& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.message, b.message);
  EXPECT_EQ(a.map_version, b.map_version);
  EXPECT_EQ(a.results, b.results);
}

TEST_F(InventoryServiceTest, LateReplicaReceivesTheWholeMapAndAnswersTheSame) {
  const std::vector<TagMapEntryMsg> map = Shelves(1200);
  std::unique_ptr<InventoryService> early = MakeService(Options("inv-early", "-a"));
  ASSERT_NE(early, nullptr);
  early->Start();
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  ASSERT_TRUE(mapper.WaitForSubscribers(1, kTimeout).ok());
  for (const TagMapEntryMsg& e : map) ASSERT_TRUE(mapper.Write(e).ok());
  ASSERT_TRUE(Eventually([&] { return early->stats().tags == map.size(); }, kTimeout));

  // Started after every entry was written: only the writer's transient-local history has them.
  std::unique_ptr<InventoryService> late = MakeService(Options("inv-late", "-b"));
  ASSERT_NE(late, nullptr);
  late->Start();
  ASSERT_TRUE(Eventually([&] { return late->stats().tags == map.size(); }, kTimeout))
      << late->stats().tags << " of " << map.size();

  InventoryClient to_early = MakeClient("-a");
  InventoryClient to_late = MakeClient("-b");
  std::vector<InventoryRequestMsg> queries = {Where(0),
                                              Where(617),
                                              Where(1199),
                                              Where(5000),
                                              Near(10.0, 4.0, 1.5),
                                              Near(0.0, 0.0, 3.0, 5),
                                              Near(100.0, 100.0, 2.0),
                                              Near(20.0, 10.0, 0.0),
                                              Box(3.0, 1.0, 8.0, 6.5),
                                              Box(-5.0, -5.0, 0.2, 0.2),
                                              Box(0.0, 0.0, 40.0, 30.0)};
  for (const InventoryRequestMsg& q : queries) {
    StatusOr<InventoryReplyMsg> a = to_early.Query(q, kTimeout);
    StatusOr<InventoryReplyMsg> b = to_late.Query(q, kTimeout);
    ASSERT_TRUE(a.ok()) << a.status().ToString();
    ASSERT_TRUE(b.ok()) << b.status().ToString();
    ExpectSameAnswer(*a, *b);
    EXPECT_EQ(a->map_version, 5u);
  }
  StatusOr<InventoryReplyMsg> where = to_late.Query(Where(617), kTimeout);
  ASSERT_TRUE(where.ok());
  ASSERT_EQ(where->status, ReplyStatus::kOk);
  ASSERT_EQ(where->results.size(), 1u);
  EXPECT_EQ(where->results[0], map[617]);
  StatusOr<InventoryReplyMsg> unknown = to_late.Query(Where(5000), kTimeout);
  ASSERT_TRUE(unknown.ok());
  EXPECT_EQ(unknown->status, ReplyStatus::kNotFound);
  EXPECT_THAT(unknown->message, HasSubstr("not seen"));
  StatusOr<InventoryReplyMsg> big = to_early.Query(Box(0.0, 0.0, 40.0, 30.0), kTimeout);
  ASSERT_TRUE(big.ok());
  EXPECT_EQ(big->results.size(), 100u);                       // The default limit...
  EXPECT_THAT(big->message, HasSubstr("1200 tags matched"));  // ...and how many there were.

  // An update reaches both replicas; the moved tag is found at its new place only.
  TagMapEntryMsg moved = map[617];
  moved.x_m = 300.0;
  moved.y_m = 300.0;
  moved.map_version = 6;
  ASSERT_TRUE(mapper.Write(moved).ok());
  for (InventoryClient* c : {&to_early, &to_late}) {
    ASSERT_TRUE(Eventually(
        [&] {
          StatusOr<InventoryReplyMsg> r = c->Query(Near(300.0, 300.0, 0.5), kTimeout);
          return r.ok() && r->results.size() == 1 && r->results[0] == moved;
        },
        kTimeout));
    StatusOr<InventoryReplyMsg> old_place =
        c->Query(Near(map[617].x_m, map[617].y_m, 0.0), kTimeout);
    ASSERT_TRUE(old_place.ok());
    EXPECT_TRUE(old_place->results.empty());
    EXPECT_EQ(old_place->map_version, 6u);
  }
}

TEST_F(InventoryServiceTest, TagStatesFromTheMapComeBackInWhereAndFilterListings) {
  // As the mapper publishes them: every fifth tag unplaced, the rest present.
  std::vector<TagMapEntryMsg> map = Shelves(200);
  for (size_t i = 0; i < map.size(); i += 5) map[i].state = slam::TagState::kUnplaced;
  std::unique_ptr<InventoryService> service = MakeService(Options("inv-state", "-s"));
  ASSERT_NE(service, nullptr);
  service->Start();
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  ASSERT_TRUE(mapper.WaitForSubscribers(1, kTimeout).ok());
  for (const TagMapEntryMsg& e : map) ASSERT_TRUE(mapper.Write(e).ok());
  ASSERT_TRUE(Eventually([&] { return service->stats().tags == map.size(); }, kTimeout));
  InventoryClient client = MakeClient("-s");

  for (uint64_t n : {10, 11}) {
    StatusOr<InventoryReplyMsg> where = client.Query(Where(n), kTimeout);
    ASSERT_TRUE(where.ok()) << where.status().ToString();
    ASSERT_EQ(where->results.size(), 1u);
    EXPECT_EQ(where->results[0].state,
              n == 10 ? slam::TagState::kUnplaced : slam::TagState::kPresent);
    EXPECT_EQ(where->results[0], map[n]);
  }

  InventoryRequestMsg unplaced = Box(-1.0, -1.0, 50.0, 10.0);
  unplaced.limit = 1000;
  unplaced.state_mask = slam::TagStateBit(slam::TagState::kUnplaced);
  StatusOr<InventoryReplyMsg> listed = client.Query(unplaced, kTimeout);
  ASSERT_TRUE(listed.ok()) << listed.status().ToString();
  ASSERT_EQ(listed->status, ReplyStatus::kOk);
  EXPECT_EQ(listed->results.size(), 40u);
  for (const TagMapEntryMsg& e : listed->results) EXPECT_EQ(e.state, slam::TagState::kUnplaced);
  InventoryRequestMsg present = Near(10.0, 2.0, 100.0, 1000);
  present.state_mask = slam::TagStateBit(slam::TagState::kPresent);
  StatusOr<InventoryReplyMsg> rest = client.Query(present, kTimeout);
  ASSERT_TRUE(rest.ok()) << rest.status().ToString();
  EXPECT_EQ(rest->results.size(), 160u);

  // The mapper places the tag after all: the new state replaces the old.
  TagMapEntryMsg placed = map[10];
  placed.state = slam::TagState::kPresent;
  placed.map_version = 6;
  ASSERT_TRUE(mapper.Write(placed).ok());
  ASSERT_TRUE(Eventually(
      [&] {
        StatusOr<InventoryReplyMsg> r = client.Query(Where(10), kTimeout);
        return r.ok() && r->results.size() == 1 && r->results[0] == placed;
      },
      kTimeout));
}

TEST_F(InventoryServiceTest, ReplicasSharingAPartitionBothAnswerAndTheClientTakesOne) {
  // The client goes on as soon as the faster replica answers, so the slower one can fall a
  // whole run behind; with room for all of it, it answers every request rather than "busy".
  InventoryServiceOptions oa = Options("inv-a", "-shared");
  InventoryServiceOptions ob = Options("inv-b", "-shared");
  oa.per_client_queue = ob.per_client_queue = 256;
  std::unique_ptr<InventoryService> a = MakeService(oa);
  std::unique_ptr<InventoryService> b = MakeService(ob);
  ASSERT_TRUE(a && b);
  a->Start();
  b->Start();
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  const std::vector<TagMapEntryMsg> map = Shelves(50);
  for (const TagMapEntryMsg& e : map) ASSERT_TRUE(mapper.Write(e).ok());
  // Both ready: a replica still settling would answer "receiving the tag map" instead.
  ASSERT_TRUE(Eventually([&] { return a->stats().ready && b->stats().ready; }, kTimeout));
  ASSERT_EQ(a->stats().tags, 50u);
  ASSERT_EQ(b->stats().tags, 50u);
  InventoryClient client = MakeClient("-shared");
  ASSERT_TRUE(Eventually([&] { return client.Query(Where(1), kTimeout).ok(); }, kTimeout));
  for (uint64_t n = 0; n < 20; ++n) {
    StatusOr<InventoryReplyMsg> r = client.Query(Where(n), kTimeout);
    ASSERT_TRUE(r.ok()) << r.status().ToString();
    EXPECT_EQ(r->request_id, client.last_request_id());
    ASSERT_EQ(r->results.size(), 1u);
    EXPECT_EQ(r->results[0], map[n]);  // Never the late duplicate of an earlier query.
  }
  EXPECT_TRUE(Eventually(
      [&] { return a->stats().answered_ok >= 20 && b->stats().answered_ok >= 20; }, kTimeout))
      << "a: " << a->stats().requests << " requests, " << a->stats().answered_ok << " ok, "
      << a->stats().busy << " busy, " << a->stats().reply_failures
      << " failed; b: " << b->stats().requests << " requests, " << b->stats().answered_ok << " ok, "
      << b->stats().busy << " busy, " << b->stats().reply_failures << " failed";
  EXPECT_EQ(a->stats().busy + b->stats().busy, 0u);
}

TEST_F(InventoryServiceTest, WithoutAMapQueriesAreUnavailableAndTheClientRetriesUntilOne) {
  std::unique_ptr<InventoryService> s = MakeService(Options("inv-empty", "-e"));
  ASSERT_NE(s, nullptr);
  s->Start();
  InventoryClientOptions o;
  o.partition = TestPartition() + "-e";
  o.retry_unavailable = false;
  StatusOr<InventoryClient> once = InventoryClient::Create(participant_, o);
  ASSERT_TRUE(once.ok());
  StatusOr<InventoryReplyMsg> r = once->Query(Where(1), kTimeout);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->status, ReplyStatus::kUnavailable);
  EXPECT_EQ(r->message, "no tag map received yet; retry later");

  // A retrying client gets its answer once the map arrives during its wait.
  InventoryClient patient = MakeClient("-e");
  std::atomic<bool> answered_yet{false};
  const std::string partition = TestPartition();
  std::thread mapper_thread([&] {
    std::this_thread::sleep_for(milliseconds(300));
    transport::PublisherOptions po;
    po.partition = partition;
    auto mapper = Publisher<TagMapEntryMsg>::Create(participant_, po);
    ASSERT_TRUE(mapper.ok());
    for (const TagMapEntryMsg& e : Shelves(3)) EXPECT_TRUE(mapper->Write(e).ok());
    // The writer, and with it the transient-local history, lives until the answer came.
    Eventually([&] { return answered_yet.load(); }, kTimeout);
  });
  // The last entry written: a replica that answered before the stream settled could call it
  // "not seen".
  StatusOr<InventoryReplyMsg> answered = patient.Query(Where(2), kTimeout);
  answered_yet.store(true);
  mapper_thread.join();
  ASSERT_TRUE(answered.ok()) << answered.status().ToString();
  EXPECT_EQ(answered->status, ReplyStatus::kOk);
  EXPECT_GE(s->stats().unavailable, 1u);
  EXPECT_TRUE(s->stats().ready);
}

TEST_F(InventoryServiceTest, NoServiceIsATimeoutNotAHang) {
  InventoryClient client = MakeClient("-nobody");
  const auto start = std::chrono::steady_clock::now();
  StatusOr<InventoryReplyMsg> r = client.Query(Where(1), milliseconds(300));
  EXPECT_EQ(r.status().code(), StatusCode::kUnavailable);
  EXPECT_THAT(r.status().message(), HasSubstr("no inventory service found"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, milliseconds(3000));
}

// Raw endpoints of a client that does not wait for its replies.
struct RawClient {
  Publisher<InventoryRequestMsg> requests;
  Subscriber<InventoryReplyMsg> replies;
};

RawClient MakeRawClient(const Participant& p, const std::string& partition, const std::string& id) {
  transport::PublisherOptions po;
  po.partition = partition;
  transport::SubscriberOptions so;
  so.partition = partition;
  so.only_client_id = id;
  auto pub = Publisher<InventoryRequestMsg>::Create(p, po);
  auto sub = Subscriber<InventoryReplyMsg>::Create(p, so);
  EXPECT_TRUE(pub.ok() && sub.ok());
  return RawClient{std::move(*pub), std::move(*sub)};
}

// A client that never unregisters its requests makes DDS keep every one of them in the
// service's reader; past max_open_requests its participant gets no answers, and others do.
TEST_F(InventoryServiceTest, AParticipantHoldingRequestsOpenIsCutOffAndOthersAreServed) {
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  for (const TagMapEntryMsg& e : Shelves(10)) ASSERT_TRUE(mapper.Write(e).ok());
  InventoryServiceOptions options = Options("inv-open", "-o");
  options.max_open_requests = 8;
  options.per_client_queue = 1000;
  options.map_settle = milliseconds(0);
  std::unique_ptr<InventoryService> s = MakeService(options);
  ASSERT_NE(s, nullptr);
  s->Start();
  auto hoarder = transport::testing::RawRequestWriter::Create(participant_, TestPartition() + "-o");
  ASSERT_TRUE(hoarder.ok()) << hoarder.status().ToString();
  RawClient quiet = MakeRawClient(other_participant_, TestPartition() + "-o", "quiet");
  ASSERT_TRUE((*hoarder)->WaitForReaders(1, kTimeout).ok());
  ASSERT_TRUE(quiet.requests.WaitForSubscribers(1, kTimeout).ok());
  ASSERT_TRUE(quiet.replies.WaitForPublishers(1, kTimeout).ok());
  // Each with its own client id as well: rotating ids buys nothing.
  constexpr uint64_t kHoarded = 40;
  auto hoard = [&](uint64_t id) {
    InventoryRequestMsg q = Where(42);
    q.client_id = "hoard" + std::to_string(id);
    q.request_id = id;
    ASSERT_TRUE((*hoarder)->Write(q).ok());
  };
  // Up to the limit, answered; the limit is checked against what the participant holds when the
  // service takes a request, so the rest follow once the first are in.
  for (uint64_t id = 1; id <= 8; ++id) hoard(id);
  ASSERT_TRUE(Eventually([&] {
    const InventoryStats st = s->stats();
    return st.answered_ok + st.not_found == 8;
  }));
  for (uint64_t id = 9; id <= kHoarded; ++id) hoard(id);
  ASSERT_TRUE(Eventually([&] { return s->stats().unclosed == kHoarded - 8; }, kTimeout))
      << s->stats().unclosed;
  // A client whose publisher unregisters each request holds none open, however many it sends.
  for (uint64_t id = 1; id <= 20; ++id) {
    InventoryRequestMsg mine = Where(42);
    mine.client_id = "quiet";
    mine.request_id = id;
    ASSERT_TRUE(quiet.requests.Write(mine).ok());
  }
  const std::vector<InventoryReplyMsg> replies =
      transport::testing::TakeAtLeast(quiet.replies, 20, kTimeout);
  EXPECT_EQ(replies.size(), 20u);
  const InventoryStats stats = s->stats();
  EXPECT_EQ(stats.unclosed, kHoarded - 8);
  EXPECT_EQ(stats.answered_ok + stats.not_found, 8u + 20u);
}

TEST_F(InventoryServiceTest, BacklogOfOneClientIsCappedRefusedAndShedWhileTheOtherIsServed) {
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  for (const TagMapEntryMsg& e : Shelves(100)) ASSERT_TRUE(mapper.Write(e).ok());
  InventoryServiceOptions options = Options("inv-fair", "-q");
  options.per_client_queue = 4;
  options.busy_replies_per_round = 100;
  options.map_settle = milliseconds(0);  // Answer in the first round, with the map of that round.
  // Created, not started: the requests below pile up in its reader (Cyclone delivers to readers
  // of the same process within the write), so the first round sees the whole backlog at once.
  std::unique_ptr<InventoryService> s = MakeService(options);
  ASSERT_NE(s, nullptr);
  RawClient flood = MakeRawClient(participant_, TestPartition() + "-q", "flood");
  RawClient quiet = MakeRawClient(other_participant_, TestPartition() + "-q", "quiet");
  ASSERT_TRUE(flood.requests.WaitForSubscribers(1, kTimeout).ok());
  ASSERT_TRUE(quiet.requests.WaitForSubscribers(1, kTimeout).ok());
  ASSERT_TRUE(flood.replies.WaitForPublishers(1, kTimeout).ok());
  ASSERT_TRUE(quiet.replies.WaitForPublishers(1, kTimeout).ok());
  constexpr uint64_t kFlood = 600;
  for (uint64_t id = 1; id <= kFlood; ++id) {
    InventoryRequestMsg q = Near(10.0, 1.0, 5.0, 1000);
    q.client_id = "flood";
    q.request_id = id;
    ASSERT_TRUE(flood.requests.Write(q).ok());
  }
  InventoryRequestMsg mine = Where(42);
  mine.client_id = "quiet";
  mine.request_id = 1;
  ASSERT_TRUE(quiet.requests.Write(mine).ok());
  s->Start();

  // 4 answers, 100 refusals, and nothing for the rest of the flood.
  const std::vector<InventoryReplyMsg> quiet_replies =
      transport::testing::TakeAtLeast(quiet.replies, 1, kTimeout);
  ASSERT_TRUE(Eventually([&] { return s->stats().busy == 100; }, kTimeout));
  const std::vector<InventoryReplyMsg> flood_replies =
      transport::testing::TakeAtLeast(flood.replies, 105, milliseconds(500));
  ASSERT_EQ(flood_replies.size(), 104u);
  ASSERT_EQ(quiet_replies.size(), 1u);
  EXPECT_EQ(quiet_replies[0].status, ReplyStatus::kOk);
  std::map<uint64_t, ReplyStatus> by_id;
  for (const InventoryReplyMsg& r : flood_replies) {
    by_id[r.request_id] = r.status;
    if (r.status == ReplyStatus::kUnavailable) {
      EXPECT_EQ(r.message, "busy: 4 requests of this client are already waiting; retry later");
    }
  }
  ASSERT_EQ(by_id.size(), 104u);  // One reply per request at most.
  for (const auto& [id, status] : by_id) {
    EXPECT_EQ(status, id <= 4 ? ReplyStatus::kOk : ReplyStatus::kUnavailable) << "request " << id;
    EXPECT_LE(id, 104u);  // The first refused are told; the later ones are shed.
  }
  const InventoryStats stats = s->stats();
  EXPECT_EQ(stats.busy, 100u);
  EXPECT_EQ(stats.shed, kFlood - 104);
  EXPECT_EQ(stats.answered_ok, 5u);
  EXPECT_EQ(stats.max_queued, 5u);  // 4 of the flood and the quiet one: nothing else was kept.
}

// Fairness is keyed on the participant that wrote a request, not on the client id it carries: a
// client that rotates its id gets the share of one client (docs/inventory.md).
TEST_F(InventoryServiceTest, ClientIdsRotatedFromOneParticipantShareOneQueue) {
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  for (const TagMapEntryMsg& e : Shelves(100)) ASSERT_TRUE(mapper.Write(e).ok());
  InventoryServiceOptions options = Options("inv-rotate", "-r");
  options.per_client_queue = 4;
  options.busy_replies_per_round = 100;
  options.map_settle = milliseconds(0);
  std::unique_ptr<InventoryService> s = MakeService(options);  // Started after the backlog.
  ASSERT_NE(s, nullptr);
  RawClient rotating = MakeRawClient(participant_, TestPartition() + "-r", "rot-1");
  ASSERT_TRUE(rotating.requests.WaitForSubscribers(1, kTimeout).ok());
  constexpr uint64_t kRequests = 40;
  for (uint64_t id = 1; id <= kRequests; ++id) {
    InventoryRequestMsg q = Where(id);
    q.client_id = "rot-" + std::to_string(id);
    q.request_id = id;
    ASSERT_TRUE(rotating.requests.Write(q).ok());
  }
  s->Start();
  ASSERT_TRUE(Eventually(
      [&] { return s->stats().busy + s->stats().answered_ok + s->stats().not_found == kRequests; },
      kTimeout));
  const InventoryStats stats = s->stats();
  EXPECT_EQ(stats.busy, kRequests - 4) << "40 client ids, one participant: one queue of 4";
  EXPECT_EQ(stats.max_queued, 4u);
}

TEST_F(InventoryServiceTest, QuietClientIsAnsweredWithinABoundDuringAStorm) {
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  const std::vector<TagMapEntryMsg> map = Shelves(1000);
  for (const TagMapEntryMsg& e : map) ASSERT_TRUE(mapper.Write(e).ok());
  InventoryServiceOptions options = Options("inv-storm", "-s");
  options.per_client_queue = 8;
  std::unique_ptr<InventoryService> s = MakeService(options);
  ASSERT_NE(s, nullptr);
  s->Start();
  ASSERT_TRUE(Eventually([&] { return s->stats().ready; }, kTimeout));
  ASSERT_EQ(s->stats().tags, map.size());

  RawClient flood = MakeRawClient(participant_, TestPartition() + "-s", "storm");
  ASSERT_TRUE(flood.requests.WaitForSubscribers(1, kTimeout).ok());
  ASSERT_TRUE(flood.replies.WaitForPublishers(1, kTimeout).ok());
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> sent{0}, replies{0}, busy{0};
  // Each flood query asks for the whole map (1000 results sorted and sent), a write costs the
  // flooder far less, so its queue overflows at once and stays full.
  std::thread storm([&] {
    uint64_t id = 0;
    while (!stop.load()) {
      for (int burst = 0; burst < 50; ++burst) {
        InventoryRequestMsg q = Near(20.0, 12.0, 1000.0, 10000);
        q.client_id = "storm";
        q.request_id = ++id;
        if (flood.requests.Write(q).ok()) sent.fetch_add(1);
      }
      StatusOr<std::vector<InventoryReplyMsg>> got = flood.replies.Take(100000);
      if (got.ok()) {
        for (const InventoryReplyMsg& r : *got) {
          replies.fetch_add(1);
          if (r.status == ReplyStatus::kUnavailable) busy.fetch_add(1);
        }
      }
    }
  });

  InventoryClientOptions quiet_options;
  quiet_options.partition = TestPartition() + "-s";
  quiet_options.retry_unavailable = false;  // A busy reply would be a failure here.
  StatusOr<InventoryClient> quiet = InventoryClient::Create(other_participant_, quiet_options);
  ASSERT_TRUE(quiet.ok());
  ASSERT_TRUE(Eventually([&] { return sent.load() > 500; }, kTimeout));
  // The bound: one flood answer ahead of ours per round, plus the refusals of one intake.
  // Measured in milliseconds; a second leaves room for a loaded machine.
  constexpr milliseconds kBound{1000};
  milliseconds worst{0};
  for (uint64_t n = 0; n < 20; ++n) {
    const auto start = std::chrono::steady_clock::now();
    StatusOr<InventoryReplyMsg> r = quiet->Query(Where(n * 37), kBound);
    const auto took =
        std::chrono::duration_cast<milliseconds>(std::chrono::steady_clock::now() - start);
    worst = std::max(worst, took);
    ASSERT_TRUE(r.ok()) << "query " << n << ": " << r.status().ToString();
    ASSERT_EQ(r->status, ReplyStatus::kOk) << r->message;
    ASSERT_EQ(r->results.size(), 1u);
    EXPECT_EQ(r->results[0], map[n * 37]);
  }
  stop.store(true);
  storm.join();
  // Every flood request was answered, ok or busy, or shed.
  EXPECT_TRUE(Eventually(
      [&] {
        StatusOr<std::vector<InventoryReplyMsg>> got = flood.replies.Take(100000);
        if (got.ok()) {
          for (const InventoryReplyMsg& r : *got) {
            replies.fetch_add(1);
            if (r.status == ReplyStatus::kUnavailable) busy.fetch_add(1);
          }
        }
        return replies.load() + s->stats().shed == sent.load();
      },
      kTimeout))
      << replies.load() << " replies and " << s->stats().shed << " shed of " << sent.load()
      << " requests";
  EXPECT_EQ(s->stats().busy, busy.load());
  EXPECT_LE(s->stats().max_queued, options.per_client_queue + 1);
  std::printf(
      "storm: %llu flood requests (%llu busy, %llu shed); 20 quiet queries, slowest %lld ms\n",
      static_cast<unsigned long long>(sent.load()), static_cast<unsigned long long>(busy.load()),
      static_cast<unsigned long long>(s->stats().shed), static_cast<long long>(worst.count()));
}

TEST_F(InventoryServiceTest, HeartbeatCarriesTheCounters) {
  InventoryServiceOptions options = Options("inv-beat", "-h");
  options.status_period = milliseconds(50);
  std::unique_ptr<InventoryService> s = MakeService(options);
  ASSERT_NE(s, nullptr);
  transport::SubscriberOptions so;
  so.partition = TestPartition();
  auto status = Subscriber<transport::StatusMsg>::Create(participant_, so);
  ASSERT_TRUE(status.ok());
  s->Start();
  Publisher<TagMapEntryMsg> mapper = MakeMapPublisher();
  for (const TagMapEntryMsg& e : Shelves(7)) ASSERT_TRUE(mapper.Write(e).ok());
  bool seen = false;
  ASSERT_TRUE(Eventually(
      [&] {
        StatusOr<std::vector<transport::StatusMsg>> got = status->Take();
        if (!got.ok()) return false;
        for (const transport::StatusMsg& m : *got) {
          const auto tags = std::find_if(m.counters.begin(), m.counters.end(),
                                         [](const auto& c) { return c.first == "tags"; });
          if (m.node == "inv-beat" && m.kind == transport::NodeKind::kInventory &&
              m.state == transport::NodeState::kRunning && tags != m.counters.end() &&
              tags->second == 7) {
            seen = true;
          }
        }
        return seen;
      },
      kTimeout));
}

TEST(InventoryServiceOptionsTest, BadOptionsFailAtStartUp) {
  InventoryServiceOptions o;
  o.name = "bad name";
  EXPECT_THAT(o.Validate().message(), HasSubstr("service name 'bad name'"));
  o = {};
  o.cell_size_m = 0.0;
  EXPECT_THAT(o.Validate().message(), HasSubstr("cell size 0 m"));
  o = {};
  o.per_client_queue = 0;
  EXPECT_FALSE(o.Validate().ok());
  o = {};
  o.limits.default_limit = 20000;
  EXPECT_FALSE(o.Validate().ok());
  EXPECT_TRUE(InventoryServiceOptions{}.Validate().ok());
}

}  // namespace
}  // namespace tagfleet::inventory
