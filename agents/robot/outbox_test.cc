#include "agents/robot/outbox.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

namespace tagfleet::agent {
namespace {

using Clock = Outbox::Clock;
using std::chrono::milliseconds;

OutboxMessage Odo(double stamp) { return transport::OdometryMsg{"r1", 0, stamp, {}}; }
OutboxMessage Inq(double stamp) {
  transport::InquiryMsg m;
  m.inquiry.robot = "r1";
  m.inquiry.stamp_s = stamp;
  return m;
}

// Sends everything NextToSend offers; returns the seqs written.
std::vector<uint64_t> Drain(Outbox& box, Clock::time_point now) {
  std::vector<uint64_t> seqs;
  while (const OutboxMessage* m = box.NextToSend()) {
    seqs.push_back(SeqOf(*m));
    box.MarkSent(now);
  }
  return seqs;
}

TEST(OutboxTest, OneSeqSpaceForOdometryAndInquiriesFromOne) {
  Outbox box;
  EXPECT_EQ(box.Add(Odo(0.0)), 1u);
  EXPECT_EQ(box.Add(Odo(0.1)), 2u);
  EXPECT_EQ(box.Add(Inq(0.05)), 3u);
  EXPECT_EQ(box.Add(Odo(0.2)), 4u);
  const std::vector<uint64_t> sent = Drain(box, Clock::now());
  EXPECT_EQ(sent, (std::vector<uint64_t>{1, 2, 3, 4}));
  EXPECT_TRUE(std::holds_alternative<transport::InquiryMsg>(OutboxMessage(Inq(0))));
  EXPECT_EQ(box.counters().first_sends, 4u);
  EXPECT_EQ(box.counters().resends, 0u);
}

TEST(OutboxTest, AckDropsEverythingAtOrBelowTheWatermark) {
  Outbox box;
  const auto t = Clock::now();
  for (int i = 0; i < 10; ++i) box.Add(Odo(i));
  Drain(box, t);
  EXPECT_EQ(box.OnAck(7, 4, t), Outbox::AckResult::kAdvanced);
  EXPECT_EQ(box.size(), 6u);
  EXPECT_EQ(box.in_flight(), 6u);
  EXPECT_EQ(box.OnAck(7, 4, t), Outbox::AckResult::kUnchanged);
  EXPECT_EQ(box.OnAck(7, 3, t), Outbox::AckResult::kUnchanged);  // stale ack
  EXPECT_EQ(box.OnAck(7, 10, t), Outbox::AckResult::kAdvanced);
  EXPECT_TRUE(box.empty());
  EXPECT_EQ(box.watermark(), 10u);
}

TEST(OutboxTest, IncarnationZeroIsIgnored) {
  Outbox box;
  box.Add(Odo(0));
  EXPECT_EQ(box.OnAck(0, 1, Clock::now()), Outbox::AckResult::kIgnored);
  EXPECT_EQ(box.size(), 1u);
}

TEST(OutboxTest, NewIncarnationRewindsToTheWatermark) {
  Outbox box;
  const auto t = Clock::now();
  for (int i = 0; i < 6; ++i) box.Add(Odo(i));
  Drain(box, t);
  box.OnAck(1, 2, t);
  // The mapper restarts and recovered up to 4 from its log: resend 5 and 6.
  EXPECT_EQ(box.OnAck(2, 4, t), Outbox::AckResult::kNewIncarnation);
  EXPECT_EQ(Drain(box, t), (std::vector<uint64_t>{5, 6}));
  EXPECT_EQ(box.counters().rewinds_incarnation, 1u);
  EXPECT_EQ(box.counters().resends, 2u);
}

TEST(OutboxTest, NewIncarnationWithLowerWatermarkIsReportedAndKeepsTheHigherOne) {
  Outbox box;
  const auto t = Clock::now();
  for (int i = 0; i < 6; ++i) box.Add(Odo(i));
  Drain(box, t);
  box.OnAck(1, 5, t);
  EXPECT_EQ(box.OnAck(2, 1, t), Outbox::AckResult::kWatermarkBackwards);
  EXPECT_EQ(box.watermark(), 5u);
  EXPECT_EQ(Drain(box, t), (std::vector<uint64_t>{6}));
}

TEST(OutboxTest, ReconnectResendsInSeqOrderFromTheWatermark) {
  Outbox box;
  const auto t = Clock::now();
  for (int i = 0; i < 8; ++i) box.Add(i % 3 == 2 ? Inq(i) : Odo(i));
  EXPECT_EQ(Drain(box, t).size(), 8u);
  box.OnAck(9, 3, t);
  box.Rewind(RewindCause::kReconnect, t);
  EXPECT_EQ(Drain(box, t), (std::vector<uint64_t>{4, 5, 6, 7, 8}));
  EXPECT_EQ(box.counters().rewinds_reconnect, 1u);
}

TEST(OutboxTest, WindowBoundsMessagesInFlight) {
  Outbox box(OutboxOptions{.capacity = 100, .max_in_flight = 3});
  const auto t = Clock::now();
  for (int i = 0; i < 10; ++i) box.Add(Odo(i));
  EXPECT_EQ(Drain(box, t), (std::vector<uint64_t>{1, 2, 3}));
  EXPECT_EQ(box.NextToSend(), nullptr);
  box.OnAck(1, 2, t);
  EXPECT_EQ(Drain(box, t), (std::vector<uint64_t>{4, 5}));
  EXPECT_EQ(box.in_flight(), 3u);
}

TEST(OutboxTest, CapacityMakesTheSourceWait) {
  Outbox box(OutboxOptions{.capacity = 4, .max_in_flight = 100});
  for (int i = 0; i < 4; ++i) box.Add(Odo(i));
  EXPECT_TRUE(box.full());
  Drain(box, Clock::now());
  EXPECT_TRUE(box.full());  // sent is not acknowledged
  box.OnAck(3, 1, Clock::now());
  EXPECT_FALSE(box.full());
}

TEST(OutboxTest, StallRewindsOnlyWithMessagesInFlightAndAfterTheTimeout) {
  Outbox box(OutboxOptions{.stall_timeout = milliseconds(2000)});
  const auto t0 = Clock::now();
  EXPECT_FALSE(box.CheckStall(t0 + milliseconds(5000)));  // nothing in flight
  box.Add(Odo(0));
  box.Add(Odo(1));
  Drain(box, t0);
  EXPECT_FALSE(box.CheckStall(t0 + milliseconds(1999)));
  EXPECT_TRUE(box.CheckStall(t0 + milliseconds(2000)));
  EXPECT_EQ(box.in_flight(), 0u);
  Drain(box, t0 + milliseconds(2000));
  // The stall clock restarted at the rewind.
  EXPECT_FALSE(box.CheckStall(t0 + milliseconds(3000)));
  box.OnAck(5, 1, t0 + milliseconds(3500));  // progress restarts it too
  EXPECT_FALSE(box.CheckStall(t0 + milliseconds(5000)));
  EXPECT_TRUE(box.CheckStall(t0 + milliseconds(5500)));
  EXPECT_EQ(box.counters().rewinds_stall, 2u);
}

TEST(OutboxTest, MessagesAlreadyDurableFromAnEarlierRunAreNotKept) {
  Outbox box;
  // A restarted replay agent hears the mapper's watermark first, then regenerates its stream.
  box.OnAck(4, 3, Clock::now());
  EXPECT_EQ(box.Add(Odo(0)), 1u);
  EXPECT_EQ(box.Add(Odo(1)), 2u);
  EXPECT_EQ(box.Add(Odo(2)), 3u);
  EXPECT_TRUE(box.empty());
  EXPECT_EQ(box.Add(Odo(3)), 4u);
  EXPECT_EQ(box.size(), 1u);
  EXPECT_EQ(box.counters().already_acknowledged, 3u);
}

// Property: whatever the interleaving of adds, sends, acks (never beyond what was sent, as a
// mapper only acks what it received), rewinds and restarts, (1) the union of everything ever
// written covers every seq, (2) writes come in runs of strictly increasing seq starting right
// above the watermark after each rewind, (3) nothing <= the watermark is ever written after the
// ack that covered it, and (4) once acks reach the last seq the outbox is empty.
TEST(OutboxTest, RandomScheduleDeliversEverySeqAndNeverResendsAcknowledgedOnes) {
  for (uint32_t seed = 1; seed <= 200; ++seed) {
    std::mt19937 rng(seed);
    Outbox box(OutboxOptions{.capacity = 1 + rng() % 40, .max_in_flight = 1 + rng() % 20});
    auto t = Clock::now();
    std::set<uint64_t> written;
    uint64_t incarnation = 1;
    uint64_t last_written = 0;
    const uint64_t total = 300;
    while (box.last_seq() < total || !box.empty()) {
      t += milliseconds(10);
      switch (rng() % 6) {
        case 0:
        case 1:
          while (!box.full() && box.last_seq() < total && rng() % 3 != 0) box.Add(Odo(0));
          break;
        case 2:
          for (int k = rng() % 8; k > 0; --k) {
            const OutboxMessage* m = box.NextToSend();
            if (m == nullptr) break;
            const uint64_t seq = SeqOf(*m);
            ASSERT_GT(seq, box.watermark()) << "seed " << seed;
            if (last_written != 0 && seq != last_written + 1) {
              ASSERT_EQ(seq, box.watermark() + 1) << "seed " << seed;
            }
            last_written = seq;
            written.insert(seq);
            box.MarkSent(t);
          }
          break;
        case 3:
          if (box.max_sent_seq() > box.watermark()) {
            // A mapper acks a prefix of what it has received.
            uint64_t w = box.watermark();
            while (w < box.max_sent_seq() && written.count(w + 1) && rng() % 4 != 0) ++w;
            box.OnAck(incarnation, w, t);
          }
          break;
        case 4:
          if (rng() % 4 == 0) {
            box.Rewind(RewindCause::kReconnect, t);
          } else if (rng() % 8 == 0) {
            box.OnAck(++incarnation, box.watermark(), t);
          }
          break;
        case 5:
          box.CheckStall(t + milliseconds(2500));
          break;
      }
    }
    EXPECT_EQ(box.watermark(), total) << "seed " << seed;
    EXPECT_EQ(written.size(), total) << "seed " << seed;
  }
}

}  // namespace
}  // namespace tagfleet::agent
