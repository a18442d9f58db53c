#include "services/mapper/ingest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

namespace tagfleet::mapper {
namespace {

RobotMessage Odo(const std::string& robot, uint64_t seq) {
  return RobotMessage{seq, slam::OdometrySample{robot, static_cast<double>(seq), {}}};
}
RobotMessage Inq(const std::string& robot, uint64_t seq) {
  slam::Inquiry q;
  q.robot = robot;
  q.stamp_s = static_cast<double>(seq);
  return RobotMessage{seq, q};
}

// Applies everything ready for `robot`, returning the seqs in application order.
std::vector<uint64_t> Drain(IngestSequencer& s, const std::string& robot) {
  std::vector<uint64_t> out;
  while (const RobotMessage* m = s.Next(robot)) {
    out.push_back(m->seq);
    s.Advance(robot);
  }
  return out;
}

TEST(IngestSequencerTest, InOrderMessagesAreReadyAtOnce) {
  IngestSequencer s;
  EXPECT_EQ(s.next_expected("r1"), 1u);
  EXPECT_EQ(s.Offer(Odo("r1", 1)), OfferOutcome::kReady);
  EXPECT_EQ(Drain(s, "r1"), (std::vector<uint64_t>{1}));
  EXPECT_EQ(s.Offer(Inq("r1", 2)), OfferOutcome::kReady);
  EXPECT_EQ(Drain(s, "r1"), (std::vector<uint64_t>{2}));
  EXPECT_EQ(s.next_expected("r1"), 3u);
  EXPECT_EQ(s.counters().applied, 2u);
  EXPECT_EQ(s.counters().held, 0u);
}

TEST(IngestSequencerTest, ReordersAcrossTopicsUntilTheGapFills) {
  IngestSequencer s;
  // The inquiry topic delivered 2 and 4 before the odometry topic delivered 1 and 3.
  EXPECT_EQ(s.Offer(Inq("r1", 2)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Offer(Inq("r1", 4)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Next("r1"), nullptr);
  EXPECT_EQ(s.held("r1"), 2u);
  EXPECT_EQ(s.Offer(Odo("r1", 1)), OfferOutcome::kReady);
  EXPECT_EQ(Drain(s, "r1"), (std::vector<uint64_t>{1, 2}));
  EXPECT_EQ(s.Offer(Odo("r1", 3)), OfferOutcome::kReady);
  EXPECT_EQ(Drain(s, "r1"), (std::vector<uint64_t>{3, 4}));
  EXPECT_EQ(s.counters().held, 2u);
  EXPECT_EQ(s.counters().reordered, 2u);
  EXPECT_EQ(s.held("r1"), 0u);
  EXPECT_EQ(s.total_held(), 0u);
}

TEST(IngestSequencerTest, DuplicatesAreIgnoredWhetherAppliedOrHeld) {
  IngestSequencer s;
  ASSERT_EQ(s.Offer(Odo("r1", 1)), OfferOutcome::kReady);
  Drain(s, "r1");
  EXPECT_EQ(s.Offer(Odo("r1", 1)), OfferOutcome::kDuplicate);  // Applied already.
  EXPECT_EQ(s.Offer(Inq("r1", 3)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Offer(Inq("r1", 3)), OfferOutcome::kDuplicate);  // Held already.
  EXPECT_EQ(s.Offer(Odo("r1", 2)), OfferOutcome::kReady);
  EXPECT_EQ(s.Offer(Odo("r1", 2)), OfferOutcome::kDuplicate);  // Ready, not yet applied.
  EXPECT_EQ(Drain(s, "r1"), (std::vector<uint64_t>{2, 3}));
  EXPECT_EQ(s.counters().duplicates, 3u);
  EXPECT_EQ(s.counters().applied, 3u);
}

TEST(IngestSequencerTest, FullBufferDropsTheNewest) {
  IngestSequencer s(IngestSequencer::Options{.max_held_per_robot = 3, .max_robots = 10});
  EXPECT_EQ(s.Offer(Inq("r1", 3)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Offer(Inq("r1", 5)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Offer(Inq("r1", 7)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Offer(Inq("r1", 9)), OfferOutcome::kDroppedFull);  // Newest: the arriving one.
  EXPECT_EQ(s.Offer(Inq("r1", 4)), OfferOutcome::kHeld);         // Evicts 7, the newest held.
  EXPECT_EQ(s.counters().dropped_full, 2u);
  EXPECT_EQ(s.held("r1"), 3u);
  EXPECT_EQ(s.Offer(Odo("r1", 1)), OfferOutcome::kReady);  // The next seq is always taken.
  EXPECT_EQ(s.Offer(Odo("r1", 2)), OfferOutcome::kHeld);   // Not yet: 1 is still unapplied.
  EXPECT_EQ(s.counters().dropped_full, 3u);                // ... so 5 made room for it.
  EXPECT_EQ(Drain(s, "r1"), (std::vector<uint64_t>{1, 2, 3, 4}));
  // 5, 7 and 9 were dropped: the agent resends them since they were never acknowledged.
  EXPECT_EQ(s.next_expected("r1"), 5u);
  EXPECT_EQ(s.Offer(Inq("r1", 5)), OfferOutcome::kReady);
}

RobotMessage BigInq(const std::string& robot, uint64_t seq, size_t reads) {
  RobotMessage m = Inq(robot, seq);
  auto& q = std::get<slam::Inquiry>(m.body);
  q.fingerprint.antennas.resize(1);
  for (size_t i = 0; i < reads; ++i)
    q.fingerprint.antennas[0].push_back(
        slam::TagCount{static_cast<slam::TagIndex>(i), static_cast<uint32_t>(1)});
  q.fingerprint.antennas[0].shrink_to_fit();
  return m;
}

TEST(IngestSequencerTest, HeldBytesAreBoundedPerRobotAndDropTheNewest) {
  const size_t one = ApproxBytes(BigInq("r1", 2, 1000));
  ASSERT_GT(one, 1000 * sizeof(slam::TagCount));
  // Room for three such inquiries of r1 (and the bound is per robot).
  IngestSequencer s(IngestSequencer::Options{
      .max_held_per_robot = 100, .max_held_bytes_per_robot = 3 * one + one / 2, .max_robots = 10});
  EXPECT_EQ(s.Offer(BigInq("r1", 3, 1000)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Offer(BigInq("r1", 5, 1000)), OfferOutcome::kHeld);
  EXPECT_EQ(s.Offer(BigInq("r1", 7, 1000)), OfferOutcome::kHeld);
  EXPECT_EQ(s.held_bytes("r1"), 3 * one);
  EXPECT_EQ(s.Offer(BigInq("r1", 9, 1000)), OfferOutcome::kDroppedFull);  // The newest.
  EXPECT_EQ(s.Offer(BigInq("r1", 4, 1000)), OfferOutcome::kHeld);         // Evicts 7.
  EXPECT_EQ(s.counters().dropped_held_bytes, 2u);
  EXPECT_EQ(s.counters().dropped_full, 0u);
  // 2 fills the gap sooner than 5, which makes room for it.
  EXPECT_EQ(s.Offer(BigInq("r2", 3, 1000)), OfferOutcome::kHeld) << "another robot's own room";
  EXPECT_EQ(s.Offer(BigInq("r1", 2, 1000)), OfferOutcome::kHeld);
  EXPECT_EQ(s.counters().dropped_held_bytes, 3u);
  EXPECT_EQ(s.Offer(Odo("r1", 1)), OfferOutcome::kReady);  // The next seq is always taken.
  EXPECT_EQ(Drain(s, "r1"), (std::vector<uint64_t>{1, 2, 3, 4}));
  EXPECT_EQ(s.held_bytes("r1"), 0u);
  EXPECT_EQ(s.held("r1"), 0u);
  EXPECT_EQ(s.total_held(), 1u);  // r2's.
}

TEST(IngestSequencerTest, RobotsAreIndependent) {
  IngestSequencer s;
  EXPECT_EQ(s.Offer(Inq("bad", 5)), OfferOutcome::kHeld);    // A robot stuck at a gap ...
  EXPECT_EQ(s.Offer(Odo("good", 1)), OfferOutcome::kReady);  // ... does not stop another.
  EXPECT_EQ(Drain(s, "good"), (std::vector<uint64_t>{1}));
  EXPECT_EQ(Drain(s, "bad"), (std::vector<uint64_t>{}));
}

TEST(IngestSequencerTest, RobotLimit) {
  IngestSequencer s(IngestSequencer::Options{.max_held_per_robot = 3, .max_robots = 2});
  EXPECT_EQ(s.Offer(Odo("a", 1)), OfferOutcome::kReady);
  EXPECT_EQ(s.Offer(Odo("b", 1)), OfferOutcome::kReady);
  EXPECT_EQ(s.Offer(Odo("c", 1)), OfferOutcome::kRobotLimit);
  EXPECT_EQ(s.counters().robot_limit, 1u);
  EXPECT_EQ(s.Offer(Odo("a", 2)), OfferOutcome::kHeld);  // Known robots keep being served.
}

TEST(IngestSequencerTest, SeedContinuesAfterTheWatermark) {
  IngestSequencer s;
  s.Seed("r1", 10);
  EXPECT_EQ(s.next_expected("r1"), 11u);
  EXPECT_EQ(s.Offer(Odo("r1", 10)), OfferOutcome::kDuplicate);
  EXPECT_EQ(s.Offer(Odo("r1", 11)), OfferOutcome::kReady);
}

// Property: whatever the interleaving, duplication and loss (with resends), every seq is applied
// exactly once and in order.
TEST(IngestSequencerTest, RandomDeliveryAppliesEverySeqOnceInOrder) {
  for (uint64_t seed = 1; seed <= 50; ++seed) {
    std::mt19937_64 rng(seed);
    IngestSequencer s(IngestSequencer::Options{.max_held_per_robot = 16, .max_robots = 8});
    const uint64_t n = 300;
    std::vector<uint64_t> applied;
    // Deliver in random chunks, shuffled locally, with duplicates; then resend from the
    // applied watermark, as the agent does, until everything is in.
    for (int round = 0; round < 200 && s.next_expected("r") <= n; ++round) {
      std::vector<uint64_t> batch;
      for (uint64_t q = s.next_expected("r"); q <= std::min(n, s.next_expected("r") + 40); ++q) {
        batch.push_back(q);
        if (rng() % 5 == 0) batch.push_back(q);
      }
      std::shuffle(batch.begin(), batch.end(), rng);
      for (uint64_t q : batch) {
        if (rng() % 7 == 0) continue;  // Lost on the wire.
        (void)s.Offer(q % 2 ? Odo("r", q) : Inq("r", q));
        for (uint64_t a : Drain(s, "r")) applied.push_back(a);
      }
    }
    ASSERT_EQ(applied.size(), n) << "seed " << seed;
    for (uint64_t i = 0; i < n; ++i) ASSERT_EQ(applied[i], i + 1) << "seed " << seed;
    EXPECT_LE(s.total_held(), 16u);
  }
}

}  // namespace
}  // namespace tagfleet::mapper
