#ifndef TAGFLEET_SERVICES_MAPPER_TESTING_FLEET_CLIENT_H_
#define TAGFLEET_SERVICES_MAPPER_TESTING_FLEET_CLIENT_H_

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/status.h"
#include "services/mapper/ingest.h"
#include "slam/core/tag_dictionary.h"
#include "transport/participant.h"
#include "transport/publisher.h"
#include "transport/subscriber.h"

// The agents' side of the protocol in one object, for the mapper's tests and benchmark: publishes
// robot messages and collects acks and trajectories. Not an agent (no outbox or resend logic).
namespace tagfleet::mapper::testing {

class FleetClient {
 public:
  // `tags` resolves inquiry tag indices and must outlive the client.
  [[nodiscard]] static StatusOr<std::unique_ptr<FleetClient>> Create(
      int domain, const std::string& partition, const slam::TagDictionary* tags,
      std::vector<std::string> antennas = {"left", "right"});

  // The first message of a robot creates its writers (in its own partition, as its agent would)
  // and waits until they match the mapper's readers.
  [[nodiscard]] Status Publish(const RobotMessage& message);
  // Waits until the mapper's acks and trajectories are matched (the mapper runs).
  [[nodiscard]] Status WaitForMapper(std::chrono::milliseconds timeout);

  // Takes whatever acks and trajectories arrived.
  void Poll();
  struct Ack {
    uint64_t incarnation = 0;
    uint64_t watermark = 0;
  };
  std::optional<Ack> ack(const std::string& robot) const;
  // Polls until robot's ack reaches `watermark` (with `incarnation` if non-zero).
  bool WaitForAck(const std::string& robot, uint64_t watermark, uint64_t incarnation,
                  std::chrono::milliseconds timeout);
  const std::map<std::string, transport::TrajectoryMsg>& trajectories() const { return latest_; }
  // Every trajectory sample received, in order (for latency measurement).
  std::vector<std::pair<std::chrono::steady_clock::time_point, transport::TrajectoryMsg>>&
  trajectory_log() {
    return log_;
  }
  bool keep_log = false;

  transport::Participant& participant() { return *participant_; }

 private:
  FleetClient() = default;
  // One robot's writers.
  struct RobotWriters {
    transport::Publisher<transport::OdometryMsg> odometry;
    transport::Publisher<transport::InquiryMsg> inquiries;
  };
  [[nodiscard]] StatusOr<RobotWriters*> WritersOf(const std::string& robot);

  std::optional<transport::Participant> participant_;
  std::string partition_;
  const slam::TagDictionary* tags_ = nullptr;
  std::map<std::string, RobotWriters> writers_;
  std::optional<transport::Subscriber<transport::AckMsg>> acks_;
  std::optional<transport::Subscriber<transport::TrajectoryMsg>> trajectory_;
  std::vector<std::string> antennas_;
  std::map<std::string, Ack> acked_;
  std::map<std::string, transport::TrajectoryMsg> latest_;
  std::vector<std::pair<std::chrono::steady_clock::time_point, transport::TrajectoryMsg>> log_;
};

}  // namespace tagfleet::mapper::testing

#endif  // TAGFLEET_SERVICES_MAPPER_TESTING_FLEET_CLIENT_H_
