// The service's change log fed over DDS: changes written on tagfleet/tag_change by the test (as
// the mapper would), the writer's history re-delivered and re-published, a late replica, and the
// changes query answered over request/reply.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <vector>

#include "services/inventory/inventory_client.h"
#include "services/inventory/inventory_service.h"
#include "transport/test_support.h"

namespace tagfleet::inventory {
namespace {

using slam::TagChangeKind;
using std::chrono::milliseconds;
using transport::InventoryReplyMsg;
using transport::InventoryRequestMsg;
using transport::Publisher;
using transport::QueryKind;
using transport::ReplyStatus;
using transport::TagChangeMsg;
using transport::testing::Eventually;
using transport::testing::MakeParticipant;
using transport::testing::TestDomain;
using transport::testing::TestPartition;

constexpr milliseconds kTimeout{10000};

TagChangeMsg Change(uint64_t seq) {
  TagChangeMsg c;
  c.seq = seq;
  c.epc = *slam::Epc::Parse(fmt::format("E2801160600002{:010X}", 100 + seq));
  c.kind = slam::kTagChangeKinds[seq % 3];
  c.detected_s = 500.0 + 10.0 * static_cast<double>(seq);
  c.change_s = c.detected_s - 20.0;
  if (slam::HasOldPosition(c.kind)) {
    c.old_x_m = 1.0 * static_cast<double>(seq);
    c.old_y_m = 2.0;
  }
  if (slam::HasNewPosition(c.kind)) {
    c.new_x_m = 3.0;
    c.new_y_m = 0.5 * static_cast<double>(seq);
  }
  c.map_version = 4;
  return c;
}

std::vector<uint64_t> Seqs(const InventoryReplyMsg& r) {
  std::vector<uint64_t> out;
  for (const TagChangeMsg& c : r.changes) out.push_back(c.seq);
  return out;
}

InventoryRequestMsg Changes(double since_s, uint32_t kind_mask = 0) {
  InventoryRequestMsg q;
  q.kind = QueryKind::kChanges;
  q.since_s = since_s;
  q.change_kind_mask = kind_mask;
  q.limit = 100;
  return q;
}

class InventoryChangesTest : public ::testing::Test {
 protected:
  InventoryChangesTest() : participant_(MakeParticipant()) {}

  std::unique_ptr<InventoryService> MakeService(const std::string& name,
                                                const std::string& query_suffix) {
    InventoryServiceOptions o;
    o.name = name;
    o.domain = TestDomain();
    o.partition = TestPartition();
    o.query_partition = TestPartition() + query_suffix;
    o.status_period = milliseconds(0);
    o.map_settle = milliseconds(100);
    StatusOr<std::unique_ptr<InventoryService>> s = InventoryService::Create(std::move(o));
    EXPECT_TRUE(s.ok()) << s.status().ToString();
    if (!s.ok()) return nullptr;
    (*s)->Start();
    return std::move(*s);
  }
  InventoryClient MakeClient(const std::string& query_suffix) {
    InventoryClientOptions o;
    o.partition = TestPartition() + query_suffix;
    StatusOr<InventoryClient> c = InventoryClient::Create(participant_, o);
    EXPECT_TRUE(c.ok()) << c.status().ToString();
    return std::move(*c);
  }
  std::unique_ptr<Publisher<TagChangeMsg>> MakeChangePublisher() {
    transport::PublisherOptions o;
    o.partition = TestPartition();
    auto p = Publisher<TagChangeMsg>::Create(participant_, o);
    EXPECT_TRUE(p.ok()) << p.status().ToString();
    return p.ok() ? std::make_unique<Publisher<TagChangeMsg>>(std::move(*p)) : nullptr;
  }

  transport::Participant participant_;
};

TEST_F(InventoryChangesTest, NoChangesYetIsAnEmptyAnswer) {
  std::unique_ptr<InventoryService> service = MakeService("inv-none", "-q");
  ASSERT_NE(service, nullptr);
  InventoryClient client = MakeClient("-q");
  StatusOr<InventoryReplyMsg> r = client.Query(Changes(0.0), kTimeout);
  ASSERT_TRUE(r.ok()) << r.status().ToString();
  EXPECT_EQ(r->status, ReplyStatus::kOk) << r->message;
  EXPECT_TRUE(r->changes.empty());
  EXPECT_TRUE(r->results.empty());
  EXPECT_EQ(service->stats().queries_changes, 1u);
}

TEST_F(InventoryChangesTest, ReceivesDeduplicatesAndAnswersWithFilters) {
  std::unique_ptr<InventoryService> early = MakeService("inv-early", "-a");
  ASSERT_NE(early, nullptr);
  std::unique_ptr<Publisher<TagChangeMsg>> mapper = MakeChangePublisher();
  ASSERT_NE(mapper, nullptr);
  ASSERT_TRUE(mapper->WaitForSubscribers(1, kTimeout).ok());
  for (uint64_t s = 1; s <= 12; ++s) ASSERT_TRUE(mapper->Write(Change(s)).ok());
  ASSERT_TRUE(Eventually([&] { return early->stats().tag_changes == 12; }, kTimeout));

  // The same changes again (a restarted mapper republishing its log), one re-estimated.
  for (uint64_t s = 1; s <= 12; ++s) {
    TagChangeMsg c = Change(s);
    if (s == 5) c.map_version = 9;
    ASSERT_TRUE(mapper->Write(c).ok());
  }
  ASSERT_TRUE(Eventually([&] { return early->stats().tag_change_duplicates == 12; }, kTimeout));
  InventoryStats stats = early->stats();
  EXPECT_EQ(stats.tag_changes, 12u);
  EXPECT_EQ(stats.tag_changes_received, 12u);
  EXPECT_EQ(stats.tag_changes_dropped, 0u);

  InventoryClient to_early = MakeClient("-a");
  StatusOr<InventoryReplyMsg> all = to_early.Query(Changes(0.0), kTimeout);
  ASSERT_TRUE(all.ok()) << all.status().ToString();
  ASSERT_EQ(all->status, ReplyStatus::kOk) << all->message;
  ASSERT_EQ(all->changes.size(), 12u);
  for (uint64_t s = 1; s <= 12; ++s) {
    TagChangeMsg expected = Change(s);
    if (s == 5) expected.map_version = 9;
    EXPECT_EQ(all->changes[s - 1], expected) << s;
  }
  // seq s detected at 500 + 10 s, of kind s % 3 (missing: 2, 5, 8, 11).
  StatusOr<InventoryReplyMsg> since = to_early.Query(
      Changes(580.0, transport::TagChangeKindBit(TagChangeKind::kMissing)), kTimeout);
  ASSERT_TRUE(since.ok());
  EXPECT_EQ(Seqs(*since), (std::vector<uint64_t>{8, 11}));
  StatusOr<InventoryReplyMsg> bad = to_early.Query(Changes(-5.0), kTimeout);
  // The transport drops a negative since unanswered; the client validates before it sends.
  EXPECT_FALSE(bad.ok() && bad->status == ReplyStatus::kOk);

  // A replica started after every change was written: the writer's history brings them.
  std::unique_ptr<InventoryService> late = MakeService("inv-late", "-b");
  ASSERT_NE(late, nullptr);
  ASSERT_TRUE(Eventually([&] { return late->stats().tag_changes == 12; }, kTimeout))
      << late->stats().tag_changes;
  InventoryClient to_late = MakeClient("-b");
  StatusOr<InventoryReplyMsg> late_all = to_late.Query(Changes(0.0), kTimeout);
  ASSERT_TRUE(late_all.ok()) << late_all.status().ToString();
  ASSERT_EQ(late_all->status, ReplyStatus::kOk) << late_all->message;
  EXPECT_EQ(late_all->changes, all->changes);
  EXPECT_GE(early->stats().queries_changes, 2u);
}

}  // namespace
}  // namespace tagfleet::inventory
