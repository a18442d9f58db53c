#ifndef TAGFLEET_AGENTS_ROBOT_AGENT_LOOP_H_
#define TAGFLEET_AGENTS_ROBOT_AGENT_LOOP_H_

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "agents/robot/correction.h"
#include "agents/robot/event_source.h"
#include "agents/robot/outbox.h"
#include "agents/robot/pacer.h"
#include "agents/robot/spool.h"
#include "common/status.h"
#include "telemetry/node_telemetry.h"
#include "transport/domain.h"
#include "transport/participant.h"
#include "transport/publisher.h"
#include "transport/rate_limited_log.h"
#include "transport/subscriber.h"
#include "transport/waitset.h"

namespace tagfleet::agent {

struct AgentOptions {
  std::string robot;
  // Stream seconds per wall second (1 real time, 20 twenty times faster); 0 = as fast as the
  // outbox window and DDS flow control allow.
  double rate = 1.0;
  OutboxOptions outbox;
  std::chrono::milliseconds status_period{1000};
  // Give up (kTimedOut) if the stream is not fully acknowledged this long after the start;
  // zero = never.
  std::chrono::milliseconds timeout{0};
  // After everything is acknowledged, keep running this long (corrections keep arriving and
  // are logged); zero = exit at once.
  std::chrono::milliseconds linger{0};
  // At most one info line about corrections per interval (the rest go to debug).
  std::chrono::milliseconds correction_log_interval{2000};
  std::string partition;
  transport::Domain domain;
  // Make every message durable in this spool before sending it, and continue after what an
  // earlier run left there (docs/live-robots.md, "The spool"). Without one the outbox lives in
  // memory only: a restarted agent numbers from 1 again.
  std::optional<SpoolOptions> spool;
};

enum class AgentExit {
  kAllAcknowledged,  // the source ended and the mapper made every message durable
  kStopped,          // stop was requested (SIGINT/SIGTERM) before that
  kTimedOut,         // options.timeout passed first
  kFailed,           // DDS error or a message that cannot be sent
};

struct AgentReport {
  AgentExit exit = AgentExit::kFailed;
  std::string message;  // one line for the log
  // The source ended and every message is acknowledged (also after a stop during linger).
  bool complete = false;
  uint64_t last_seq = 0;
  uint64_t watermark = 0;
  Outbox::Counters counters;
  std::optional<Correction> last_correction;
  double elapsed_s = 0.0;
};

// The agent: takes events from its source at the paced rate, numbers them in its outbox,
// writes them while the mapper's readers are matched and the in-flight window has room,
// follows the mapper's acks (dropping what is durable, resending after a reconnect, a mapper
// restart or a stall), logs the correction each new corrected pose implies, and publishes a
// heartbeat on tagfleet/status. Single-threaded; Run returns when the stream is fully
// acknowledged (finite sources), on stop, on timeout or on a fatal error.
class AgentLoop {
 public:
  [[nodiscard]] static StatusOr<std::unique_ptr<AgentLoop>> Create(
      AgentOptions options, std::unique_ptr<EventSource> source);

  AgentReport Run(const std::atomic<bool>& stop);

  // The latest heartbeat, for the HTTP front end (any thread; Run publishes into it).
  const telemetry::NodeTelemetry& telemetry() const { return telemetry_; }

  // Status node name of the agent of `robot` ("agent-r1").
  static std::string NodeName(const std::string& robot);

 private:
  AgentLoop(AgentOptions options, std::unique_ptr<EventSource> source,
            std::unique_ptr<slam::TagDictionary> dictionary, std::unique_ptr<Spool> spool,
            SpoolRecovery recovery, transport::Participant p,
            transport::Publisher<transport::InquiryMsg> inquiries,
            transport::Publisher<transport::OdometryMsg> odometry,
            transport::Publisher<transport::StatusMsg> status,
            transport::Subscriber<transport::AckMsg> acks,
            transport::Subscriber<transport::TrajectoryMsg> trajectories,
            transport::WaitSet waitset);

  void HandleAcks(Outbox::Clock::time_point now);
  void HandleTrajectories(Outbox::Clock::time_point now);
  void CheckMatches(Outbox::Clock::time_point now);
  void PullDue(Outbox::Clock::time_point now);
  // Restores what the spool held and skips the part of a replay it covers.
  void RestoreFromSpool();
  // Makes what PullDue spooled durable (one fdatasync for the batch).
  void SyncSpool();
  // Seqs up to this may be sent: durable on the robot (everything, without a spool).
  uint64_t SendableSeq() const;
  // Numbers `message` in the outbox, spooling it first.
  void Take(OutboxMessage message);
  // Writes what the window allows, at most `budget` messages. False on a fatal error.
  bool SendSome(Outbox::Clock::time_point now, size_t budget);
  void PublishStatus(Outbox::Clock::time_point now, transport::NodeState state);
  std::string Progress() const;

  AgentOptions options_;
  std::unique_ptr<EventSource> source_;
  // The dictionary the publisher looks tag indices up in: the source's EPCs and those of the
  // messages restored from the spool.
  std::unique_ptr<slam::TagDictionary> dictionary_;
  std::unique_ptr<Spool> spool_;
  SpoolRecovery recovery_;
  uint64_t spool_errors_ = 0;
  uint64_t restored_ = 0;
  transport::RateLimitedLog spool_log_;
  // Declared before the entities that hang off it, destroyed after them.
  transport::Participant participant_;
  transport::Publisher<transport::InquiryMsg> inquiry_pub_;
  transport::Publisher<transport::OdometryMsg> odometry_pub_;
  transport::Publisher<transport::StatusMsg> status_pub_;
  transport::Subscriber<transport::AckMsg> ack_sub_;
  transport::Subscriber<transport::TrajectoryMsg> trajectory_sub_;
  transport::WaitSet waitset_;

  Outbox outbox_;
  Pacer pacer_;
  OdometryHistory odometry_history_;
  std::optional<Correction> correction_;
  uint64_t graph_version_ = 0;
  uint64_t trajectories_ = 0;
  Outbox::Clock::time_point last_correction_log_{};

  Outbox::Clock::time_point start_{};
  uint32_t matched_inquiry_ = 0, matched_odometry_ = 0, matched_ack_ = 0;
  bool connected_ = false;
  bool ever_connected_ = false;
  uint64_t reconnects_ = 0;
  uint64_t write_unavailable_ = 0;
  uint64_t generated_odometry_ = 0, generated_inquiries_ = 0;
  // A write failed with kUnavailable (flow control): wait a little before the next one.
  Outbox::Clock::time_point blocked_until_{};
  std::string fatal_;
  telemetry::NodeTelemetry telemetry_;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_AGENT_LOOP_H_
