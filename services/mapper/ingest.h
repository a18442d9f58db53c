#ifndef TAGFLEET_SERVICES_MAPPER_INGEST_H_
#define TAGFLEET_SERVICES_MAPPER_INGEST_H_

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "slam/core/fingerprint.h"
#include "slam/core/odometry.h"

// The mapper's per-robot ordering of received messages (docs/mapper.md, "Ingest"). Every robot
// numbers all its messages, odometry and inquiries, in one seq space from 1 in publish order. A
// message is applied only in seq order, so the store holds a contiguous prefix per robot and the
// pipeline sees each robot's stream exactly as published, whatever the interleaving of the two
// topics and whatever the agents resend.
namespace tagfleet::mapper {

// One robot message as received. An inquiry's tag indices are those of the dictionary of the
// receiver that produced it (the inquiry subscriber's); the mapper translates them when it
// applies the message.
struct RobotMessage {
  uint64_t seq = 0;
  std::variant<slam::OdometrySample, slam::Inquiry> body;

  bool is_inquiry() const { return std::holds_alternative<slam::Inquiry>(body); }
  const std::string& robot() const {
    return is_inquiry() ? std::get<slam::Inquiry>(body).robot
                        : std::get<slam::OdometrySample>(body).robot;
  }
  double stamp_s() const {
    return is_inquiry() ? std::get<slam::Inquiry>(body).stamp_s
                        : std::get<slam::OdometrySample>(body).stamp_s;
  }
};

enum class OfferOutcome {
  kReady,        // seq is the robot's next expected one: Next() returns it.
  kHeld,         // seq lies ahead: held until the gap before it fills.
  kDuplicate,    // seq was applied already, or is held already: ignored.
  kDroppedFull,  // The robot's reorder buffer was full (messages or bytes) and this was its
                 // newest message: dropped (the agent resends it, since it is not acknowledged).
  kRobotLimit,   // A new robot beyond max_robots: dropped.
};

struct IngestCounters {
  uint64_t offered = 0;
  uint64_t applied = 0;
  uint64_t duplicates = 0;
  uint64_t held = 0;                // Offers that had to wait for a gap.
  uint64_t reordered = 0;           // Applied messages that had been held.
  uint64_t dropped_full = 0;        // Held messages at max_held_per_robot.
  uint64_t dropped_held_bytes = 0;  // Held bytes at max_held_bytes_per_robot.
  uint64_t robot_limit = 0;
};

// The memory a message takes while it waits, roughly: its reads dominate.
size_t ApproxBytes(const RobotMessage& message);

class IngestSequencer {
 public:
  struct Options {
    // Messages held ahead of a gap, per robot. The two topics of one robot may be delivered
    // skewed by up to a DDS reader history; beyond this the newest held message is dropped.
    size_t max_held_per_robot = 2048;
    // The bytes (ApproxBytes) a robot's waiting messages may take: an inquiry can carry up to
    // 16 x 4096 reads, so the message bound alone would let one robot hold a gigabyte.
    size_t max_held_bytes_per_robot = size_t{32} << 20;
    size_t max_robots = 4096;
  };

  IngestSequencer() : IngestSequencer(Options{}) {}
  explicit IngestSequencer(Options options) : options_(options) {}

  // After a restart: everything of `robot` up to `last_applied` is in the store.
  void Seed(const std::string& robot, uint64_t last_applied);

  OfferOutcome Offer(RobotMessage message);

  // The robot's message with the next expected seq, if it has arrived; nullptr otherwise.
  const RobotMessage* Next(std::string_view robot) const;
  // Removes Next() (which must exist) once it is applied, and moves on to the following seq.
  void Advance(std::string_view robot);

  // The seq the robot's next applied message must have (1 for a robot never seen).
  uint64_t next_expected(std::string_view robot) const;
  size_t held(std::string_view robot) const;        // Held ahead of the next expected seq.
  size_t held_bytes(std::string_view robot) const;  // Of every message waiting, ready or held.
  size_t total_held() const;
  size_t num_robots() const { return robots_.size(); }
  std::vector<std::string> robots() const;
  const IngestCounters& counters() const { return counters_; }
  const Options& options() const { return options_; }

 private:
  struct Robot {
    uint64_t next = 1;
    std::map<uint64_t, RobotMessage> waiting;  // Keys >= next.
    std::vector<uint64_t> was_held;            // Seqs (sorted) that waited for a gap.
    size_t bytes = 0;                          // ApproxBytes of `waiting`.
  };
  // Removes `it` from r.waiting, and from r.was_held if it waited for a gap.
  void Erase(Robot& r, std::map<uint64_t, RobotMessage>::iterator it);
  Options options_;
  std::map<std::string, Robot, std::less<>> robots_;
  IngestCounters counters_;
  size_t total_held_ = 0;
};

}  // namespace tagfleet::mapper

#endif  // TAGFLEET_SERVICES_MAPPER_INGEST_H_
