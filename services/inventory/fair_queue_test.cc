#include "services/inventory/fair_queue.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <utility>
#include <vector>

namespace tagfleet::inventory {
namespace {

using Item = std::pair<std::string, int>;

TEST(FairQueueTest, ServesClientsRoundRobinInArrivalOrderEach) {
  FairQueue<Item> q(10, 10);
  for (int i = 0; i < 3; ++i) ASSERT_EQ(q.Offer("a", {"a", i}), OfferResult::kQueued);
  ASSERT_EQ(q.Offer("b", {"b", 0}), OfferResult::kQueued);
  ASSERT_EQ(q.Offer("c", {"c", 0}), OfferResult::kQueued);
  ASSERT_EQ(q.Offer("b", {"b", 1}), OfferResult::kQueued);
  std::vector<Item> order;
  while (auto item = q.Next()) order.push_back(*item);
  const std::vector<Item> want = {{"a", 0}, {"b", 0}, {"c", 0}, {"a", 1}, {"b", 1}, {"a", 2}};
  EXPECT_EQ(order, want);
  EXPECT_TRUE(q.empty());
  EXPECT_EQ(q.num_clients(), 0u);
}

TEST(FairQueueTest, CapsEachClientAndTheNumberOfClients) {
  FairQueue<int> q(2, 2);
  EXPECT_EQ(q.Offer("a", 1), OfferResult::kQueued);
  EXPECT_EQ(q.Offer("a", 2), OfferResult::kQueued);
  EXPECT_EQ(q.Offer("a", 3), OfferResult::kClientFull);
  EXPECT_EQ(q.Offer("b", 1), OfferResult::kQueued);
  EXPECT_EQ(q.Offer("c", 1), OfferResult::kTooManyClients);
  EXPECT_EQ(q.size(), 3u);
  EXPECT_EQ(q.Next(), 1);  // a
  EXPECT_EQ(q.Next(), 1);  // b, whose queue is now empty: b leaves
  EXPECT_EQ(q.Offer("c", 7), OfferResult::kQueued);
  EXPECT_EQ(q.Offer("a", 4), OfferResult::kQueued);  // a has room again
  EXPECT_EQ(q.Next(), 2);
  EXPECT_EQ(q.Next(), 7);
  EXPECT_EQ(q.Next(), 4);
  EXPECT_EQ(q.Next(), std::nullopt);
}

// Whatever one client floods, another's item comes out within (clients waiting) turns.
TEST(FairQueueTest, AFloodingClientDelaysAnotherByAtMostOneTurnPerWaitingClient) {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 200; ++trial) {
    FairQueue<std::string> q(16, 64);
    const int clients = std::uniform_int_distribution<int>(1, 20)(rng);
    for (int burst = 0; burst < 1000; ++burst) {
      (void)q.Offer("flood", "flood");
      if (burst % 50 == 0) {
        (void)q.Offer("c" + std::to_string(burst % clients), "other");
      }
    }
    (void)q.Offer("late", "late");
    size_t turns = 0;
    const size_t waiting = q.num_clients();
    while (auto item = q.Next()) {
      ++turns;
      if (*item == "late") break;
    }
    EXPECT_LE(turns, waiting) << "trial " << trial;
    EXPECT_LE(q.size(), 16u * 64u);
  }
}

}  // namespace
}  // namespace tagfleet::inventory
