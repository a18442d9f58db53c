#include "agents/robot/agent_loop.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <limits>
#include <thread>
#include <utility>

#include "common/identifier.h"
#include "transport/robot_partition.h"
#include "transport/status_counters.h"
#include "transport/wire_limits.h"

namespace tagfleet::agent {
namespace {

using Clock = Outbox::Clock;
using std::chrono::milliseconds;

// Longest sleep of one loop turn: matched-status changes are polled, so this bounds how late a
// reconnect is noticed.
constexpr milliseconds kMaxWait{50};
// With a live source, input is polled: this bounds how long a line waits before it is spooled.
constexpr milliseconds kMaxLiveWait{5};
// After a write failed with kUnavailable (the mapper's reader history is full), wait this long
// before the next attempt; each failed attempt already blocked for the topic's max blocking time.
constexpr milliseconds kBlockedBackoff{20};
// Messages written per loop turn before acks are looked at again.
constexpr size_t kSendBudget = 256;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

double WallClockSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string AgentLoop::NodeName(const std::string& robot) {
  return transport::AgentNodeName(robot);
}

StatusOr<std::unique_ptr<AgentLoop>> AgentLoop::Create(AgentOptions options,
                                                       std::unique_ptr<EventSource> source) {
  if (!IsValidId(options.robot, IdKind::kRobot)) {
    return InvalidArgumentError("--robot \"" + options.robot +
                                "\": robot ids are 1-64 characters of A-Z a-z 0-9 _ . -");
  }
  if (options.rate < 0.0) return InvalidArgumentError("--rate must be >= 0");
  if (options.outbox.capacity == 0 || options.outbox.max_in_flight == 0) {
    return InvalidArgumentError("outbox capacity and window must be positive");
  }
  // A live robot reports as things happen: nothing to pace.
  if (source->live()) options.rate = 0.0;
  auto dictionary = std::make_unique<slam::TagDictionary>();
  std::unique_ptr<Spool> spool;
  SpoolRecovery recovery;
  if (options.spool.has_value()) {
    options.spool->robot = options.robot;
    StatusOr<std::unique_ptr<Spool>> opened = Spool::Open(*options.spool, *dictionary, &recovery);
    if (!opened.ok()) return opened.status().WithContext("opening the spool");
    spool = std::move(*opened);
  }
  StatusOr<transport::Participant> participant = transport::Participant::Create(options.domain);
  if (!participant.ok()) return participant.status().WithContext("creating the DDS participant");

  transport::PublisherOptions pub_options;
  pub_options.partition = options.partition;
  pub_options.robot = options.robot;
  pub_options.dictionary = dictionary.get();
  auto inquiries = transport::Publisher<transport::InquiryMsg>::Create(*participant, pub_options);
  if (!inquiries.ok()) return inquiries.status().WithContext("inquiry writer");
  auto odometry = transport::Publisher<transport::OdometryMsg>::Create(*participant, pub_options);
  if (!odometry.ok()) return odometry.status().WithContext("odometry writer");
  // In the robot's partition too (pub_options.robot): readers take an agent's heartbeat only
  // from there (transport/robot_partition.h).
  auto status = transport::Publisher<transport::StatusMsg>::Create(*participant, pub_options);
  if (!status.ok()) return status.status().WithContext("status writer");

  transport::SubscriberOptions sub_options;
  sub_options.partition = options.partition;
  auto acks = transport::Subscriber<transport::AckMsg>::Create(*participant, sub_options);
  if (!acks.ok()) return acks.status().WithContext("ack reader");
  auto trajectories =
      transport::Subscriber<transport::TrajectoryMsg>::Create(*participant, sub_options);
  if (!trajectories.ok()) return trajectories.status().WithContext("trajectory reader");

  auto waitset = transport::WaitSet::Create(*participant);
  if (!waitset.ok()) return waitset.status().WithContext("waitset");
  TAGFLEET_RETURN_IF_ERROR(waitset->Attach(acks->read_condition()));
  TAGFLEET_RETURN_IF_ERROR(waitset->Attach(trajectories->read_condition()));

  return std::unique_ptr<AgentLoop>(new AgentLoop(
      std::move(options), std::move(source), std::move(dictionary), std::move(spool),
      std::move(recovery), std::move(*participant), std::move(*inquiries), std::move(*odometry),
      std::move(*status), std::move(*acks), std::move(*trajectories), std::move(*waitset)));
}

AgentLoop::AgentLoop(AgentOptions options, std::unique_ptr<EventSource> source,
                     std::unique_ptr<slam::TagDictionary> dictionary, std::unique_ptr<Spool> spool,
                     SpoolRecovery recovery, transport::Participant p,
                     transport::Publisher<transport::InquiryMsg> inquiries,
                     transport::Publisher<transport::OdometryMsg> odometry,
                     transport::Publisher<transport::StatusMsg> status,
                     transport::Subscriber<transport::AckMsg> acks,
                     transport::Subscriber<transport::TrajectoryMsg> trajectories,
                     transport::WaitSet waitset)
    : options_(std::move(options)),
      source_(std::move(source)),
      dictionary_(std::move(dictionary)),
      spool_(std::move(spool)),
      recovery_(std::move(recovery)),
      participant_(std::move(p)),
      inquiry_pub_(std::move(inquiries)),
      odometry_pub_(std::move(odometry)),
      status_pub_(std::move(status)),
      ack_sub_(std::move(acks)),
      trajectory_sub_(std::move(trajectories)),
      waitset_(std::move(waitset)),
      outbox_(options_.outbox),
      pacer_(options_.rate),
      telemetry_(NodeName(options_.robot), transport::NodeKind::kAgent) {}

std::string AgentLoop::Progress() const {
  const uint64_t total = source_->total_odometry() + source_->total_inquiries();
  std::string text =
      fmt::format("sent {}/{} acked {}", outbox_.max_sent_seq(), total, outbox_.watermark());
  if (correction_.has_value()) text += "; correction " + FormatCorrection(*correction_, true);
  return text;
}

void AgentLoop::HandleAcks(Clock::time_point now) {
  StatusOr<std::vector<transport::AckMsg>> acks = ack_sub_.Take();
  if (!acks.ok()) {
    spdlog::warn("taking acks: {}", acks.status().ToString());
    return;
  }
  const uint64_t watermark_before = outbox_.watermark();
  for (const transport::AckMsg& ack : *acks) {
    if (ack.robot != options_.robot) continue;
    const uint64_t previous_incarnation = outbox_.incarnation();
    const uint64_t previous_watermark = outbox_.watermark();
    const uint64_t w = std::min(ack.inquiry_watermark, ack.odometry_watermark);
    switch (outbox_.OnAck(ack.incarnation, w, now)) {
      case Outbox::AckResult::kIgnored:
      case Outbox::AckResult::kUnchanged:
        break;
      case Outbox::AckResult::kAdvanced:
        if (previous_incarnation == 0) {
          spdlog::info("mapper {:016x} acknowledges up to seq {}", ack.incarnation, w);
        }
        break;
      case Outbox::AckResult::kNewIncarnation:
        graph_version_ = 0;
        spdlog::warn(
            "mapper restarted (incarnation {:016x}, was {:016x}); it holds up to seq {}: "
            "resending {} message(s) from seq {}",
            ack.incarnation, previous_incarnation, w, outbox_.size(), outbox_.watermark() + 1);
        break;
      case Outbox::AckResult::kWatermarkBackwards:
        graph_version_ = 0;
        spdlog::error(
            "mapper restarted (incarnation {:016x}) with watermark {} below the {} it had "
            "acknowledged: seqs {}..{} were lost by the mapper and are no longer held here",
            ack.incarnation, w, previous_watermark, w + 1, previous_watermark);
        break;
    }
  }
  if (spool_ && outbox_.watermark() > watermark_before) {
    if (const Status st = spool_->Acknowledge(outbox_.watermark()); !st.ok()) {
      ++spool_errors_;
      spool_log_.Log(2, spdlog::level::err, "spool: {}", st.ToString());
    }
  }
}

void AgentLoop::HandleTrajectories(Clock::time_point now) {
  StatusOr<std::vector<transport::TrajectoryMsg>> msgs = trajectory_sub_.Take(16);
  if (!msgs.ok()) {
    spdlog::warn("taking trajectories: {}", msgs.status().ToString());
    return;
  }
  for (const transport::TrajectoryMsg& t : *msgs) {
    if (t.robot != options_.robot || t.graph_version < graph_version_) continue;
    graph_version_ = t.graph_version;
    ++trajectories_;
    const std::optional<Correction> c = ComputeCorrection(t, odometry_history_);
    if (!c.has_value()) continue;
    correction_ = c;
    const bool info = now - last_correction_log_ >= options_.correction_log_interval;
    if (info) last_correction_log_ = now;
    spdlog::log(info ? spdlog::level::info : spdlog::level::debug,
                "correction at t={:.2f} s (graph v{}, {} nodes): {} (|d|={:.3f} m)", c->stamp_s,
                c->graph_version, t.nodes.size(), FormatCorrection(*c), c->distance_m());
  }
}

void AgentLoop::CheckMatches(Clock::time_point now) {
  const StatusOr<uint32_t> mi = inquiry_pub_.MatchedSubscribers();
  const StatusOr<uint32_t> mo = odometry_pub_.MatchedSubscribers();
  const StatusOr<uint32_t> ma = ack_sub_.MatchedPublishers();
  if (!mi.ok() || !mo.ok() || !ma.ok()) return;
  // A reader that appears (a restarted mapper, or the same one after a link outage) has not
  // seen what was written before it matched: everything unacknowledged goes again.
  const bool appeared = *mi > matched_inquiry_ || *mo > matched_odometry_ || *ma > matched_ack_;
  const bool connected = *mi > 0 && *mo > 0;
  if (connected && !connected_) {
    spdlog::info("{} the mapper's readers (inquiry {}, odometry {}, ack writers {})",
                 ever_connected_ ? "reconnected to" : "matched", *mi, *mo, *ma);
    if (ever_connected_) ++reconnects_;
    ever_connected_ = true;
  } else if (!connected && connected_) {
    spdlog::warn("lost the mapper's readers (inquiry {}, odometry {}): holding {} message(s)", *mi,
                 *mo, outbox_.size());
  }
  if (appeared && outbox_.in_flight() > 0) {
    spdlog::info("new mapper endpoint matched: resending {} unacknowledged message(s) from seq {}",
                 outbox_.in_flight(), outbox_.watermark() + 1);
    outbox_.Rewind(RewindCause::kReconnect, now);
  }
  matched_inquiry_ = *mi;
  matched_odometry_ = *mo;
  matched_ack_ = *ma;
  connected_ = connected;
}

void AgentLoop::RestoreFromSpool() {
  if (!spool_) return;
  const size_t restored = recovery_.unacknowledged.size();
  for (const OutboxMessage& m : recovery_.unacknowledged) {
    if (const auto* o = std::get_if<transport::OdometryMsg>(&m)) {
      odometry_history_.Add(o->stamp_s, o->pose);
    }
  }
  outbox_.Restore(std::move(recovery_.unacknowledged), recovery_.last_seq);
  recovery_.unacknowledged = {};
  recovery_.unacknowledged.shrink_to_fit();
  source_->ResumeAfter(recovery_.last_odometry_s, recovery_.last_inquiry_s);
  size_t skipped = 0;
  if (!source_->live()) {
    // A replay produces the same stream every run: the spool (or the mapper) has its first
    // last_seq messages already.
    while (skipped < recovery_.last_seq && source_->Peek() != nullptr) {
      source_->Pop();
      ++skipped;
    }
  }
  spdlog::info(
      "spool {}: {} segment(s), last seq {}, acknowledged up to {}: resending {} message(s), "
      "numbering from {}{}",
      spool_->dir().string(), recovery_.segments, recovery_.last_seq, recovery_.watermark, restored,
      recovery_.last_seq + 1,
      skipped > 0 ? fmt::format("; {} replayed message(s) skipped", skipped) : std::string());
  restored_ = restored;
}

void AgentLoop::SyncSpool() {
  if (!spool_ || !spool_->needs_sync()) return;
  if (const Status s = spool_->Sync(); !s.ok()) {
    ++spool_errors_;
    spool_log_.Log(1, spdlog::level::err, "spool: {} (nothing newer is sent until it works)",
                   s.ToString());
  }
}

uint64_t AgentLoop::SendableSeq() const {
  return spool_ ? spool_->durable_seq() : std::numeric_limits<uint64_t>::max();
}

void AgentLoop::PullDue(Clock::time_point now) {
  // The stream clock starts when the mapper is first there. A live robot does not wait: what it
  // reports meanwhile is kept (and spooled) up to the outbox capacity.
  if (!ever_connected_ && !source_->live()) return;
  while (!outbox_.full()) {
    const AgentEvent* ev = source_->Peek();
    if (ev == nullptr) return;
    if (!pacer_.started()) pacer_.Start(now, ev->release_s);
    if (!pacer_.Due(ev->release_s, now)) return;
    std::visit(Overloaded{
                   [&](const OdometryEvent& o) {
                     odometry_history_.Add(o.stamp_s, o.pose);
                     Take(transport::OdometryMsg{options_.robot, 0, o.stamp_s, o.pose});
                     ++generated_odometry_;
                   },
                   [&](const InquiryEvent& q) {
                     transport::InquiryMsg msg;
                     msg.antenna_names = source_->antenna_names();
                     msg.inquiry = q.inquiry;
                     msg.inquiry.robot = options_.robot;
                     const slam::TagDictionary& from = source_->dictionary();
                     for (slam::SparseCounts& counts : msg.inquiry.fingerprint.antennas) {
                       for (slam::TagCount& c : counts)
                         c.tag = dictionary_->Intern(from.epc(c.tag));
                       slam::Canonicalize(counts);
                     }
                     Take(std::move(msg));
                     ++generated_inquiries_;
                   },
               },
               ev->payload);
    source_->Pop();
  }
}

void AgentLoop::Take(OutboxMessage message) {
  const uint64_t seq = outbox_.last_seq() + 1;
  if (spool_ && seq > outbox_.watermark()) {
    std::visit([seq](auto& msg) { msg.seq = seq; }, message);
    spool_->Append(message, *dictionary_);
  }
  outbox_.Add(std::move(message));
}

bool AgentLoop::SendSome(Clock::time_point now, size_t budget) {
  if (!connected_ || now < blocked_until_) return true;
  for (size_t i = 0; i < budget; ++i) {
    const OutboxMessage* m = outbox_.NextToSend();
    if (m == nullptr || SeqOf(*m) > SendableSeq()) break;
    const Status s = std::visit(
        Overloaded{[&](const transport::OdometryMsg& o) { return odometry_pub_.Write(o); },
                   [&](const transport::InquiryMsg& q) { return inquiry_pub_.Write(q); }},
        *m);
    if (s.ok()) {
      outbox_.MarkSent(now);
      continue;
    }
    if (s.code() == StatusCode::kUnavailable) {
      // Flow control: the mapper's reader history is full. Keep the message and retry.
      ++write_unavailable_;
      blocked_until_ = Clock::now() + kBlockedBackoff;
      return true;
    }
    fatal_ = fmt::format("cannot send seq {} ({}): {}", SeqOf(*m),
                         std::holds_alternative<transport::InquiryMsg>(*m) ? "inquiry" : "odometry",
                         s.ToString());
    return false;
  }
  return true;
}

void AgentLoop::PublishStatus(Clock::time_point now, transport::NodeState state) {
  using namespace transport;
  const Outbox::Counters& c = outbox_.counters();
  transport::StatusMsg msg;
  msg.node = NodeName(options_.robot);
  msg.kind = transport::NodeKind::kAgent;
  msg.state = state;
  msg.stamp_s = WallClockSeconds();
  msg.detail = Progress();
  if (msg.detail.size() > kMaxMessageLength) msg.detail.resize(kMaxMessageLength);
  AddCounter(msg, counters::kTotalMessages, source_->total_odometry() + source_->total_inquiries());
  AddCounter(msg, counters::kTotalInquiries, source_->total_inquiries());
  AddCounter(msg, counters::kGeneratedOdometry, generated_odometry_);
  AddCounter(msg, counters::kGeneratedInquiries, generated_inquiries_);
  AddCounter(msg, counters::kLastSeq, outbox_.last_seq());
  AddCounter(msg, counters::kSentSeq, outbox_.max_sent_seq());
  AddCounter(msg, counters::kAckedSeq, outbox_.watermark());
  AddCounter(msg, counters::kOutbox, outbox_.size());
  AddCounter(msg, counters::kInFlight, outbox_.in_flight());
  AddCounter(msg, counters::kFirstSends, c.first_sends);
  AddCounter(msg, counters::kResends, c.resends);
  AddCounter(msg, counters::kRewindsReconnect, c.rewinds_reconnect);
  AddCounter(msg, counters::kRewindsIncarnation, c.rewinds_incarnation);
  AddCounter(msg, counters::kRewindsStall, c.rewinds_stall);
  AddCounter(msg, counters::kAlreadyAcknowledged, c.already_acknowledged);
  AddCounter(msg, counters::kReconnects, reconnects_);
  AddCounter(msg, counters::kWriteUnavailable, write_unavailable_);
  AddCounter(msg, counters::kTrajectories, trajectories_);
  AddCounter(msg, counters::kAgentGraphVersion, graph_version_);
  AddCounter(msg, counters::kConnected, connected_ ? 1u : 0u);
  if (spool_) {
    AddCounter(msg, counters::kSpoolRestored, restored_);
    AddCounter(msg, counters::kSpoolDurableSeq, spool_->durable_seq());
    AddCounter(msg, counters::kSpoolSyncs, spool_->syncs());
    AddCounter(msg, counters::kSpoolSegments, spool_->segments());
    AddCounter(msg, counters::kSpoolBytes, spool_->bytes());
    AddCounter(msg, counters::kSpoolErrors, spool_errors_);
  }
  source_->AddCounters(msg);
  if (correction_.has_value()) {
    AddCounter(msg, counters::kCorrectionMm,
               static_cast<uint64_t>(correction_->distance_m() * 1000.0 + 0.5));
  }
  // Before the DDS write, so that /healthz and /readyz follow the state even if DDS refuses it.
  telemetry_.Publish(msg);
  if (const Status s = status_pub_.Write(msg); !s.ok()) {
    spdlog::debug("status heartbeat: {}", s.ToString());
  }
  (void)now;
}

AgentReport AgentLoop::Run(const std::atomic<bool>& stop) {
  start_ = Clock::now();
  spdlog::info("agent {}: {} ({} odometry, {} inquiries), rate {}", options_.robot,
               source_->description(), source_->total_odometry(), source_->total_inquiries(),
               options_.rate > 0.0 ? fmt::format("{}x", options_.rate) : std::string("unpaced"));
  RestoreFromSpool();
  Clock::time_point next_status = start_;
  Clock::time_point next_progress_log = start_ + std::chrono::seconds(10);
  std::optional<Clock::time_point> done_at;
  AgentReport report;
  PublishStatus(start_, transport::NodeState::kStarting);

  while (true) {
    const Clock::time_point now = Clock::now();
    if (stop.load()) {
      report.exit = AgentExit::kStopped;
      report.message = "stopped: " + Progress();
      break;
    }
    if (options_.timeout.count() > 0 && now - start_ >= options_.timeout && !done_at) {
      const uint64_t total = source_->total_odometry() + source_->total_inquiries();
      report.exit = AgentExit::kTimedOut;
      report.message = fmt::format(
          "timeout after {:.1f} s: {} of {} message(s) not acknowledged (watermark {}, last "
          "sent seq {}, mapper readers {})",
          Seconds(now - start_), total - std::min(total, outbox_.watermark()), total,
          outbox_.watermark(), outbox_.max_sent_seq(), connected_ ? "matched" : "NOT matched");
      break;
    }
    HandleAcks(now);
    HandleTrajectories(now);
    CheckMatches(now);
    if (outbox_.CheckStall(now)) {
      spdlog::info("watermark stuck at {} for {} ms with {} message(s) unacknowledged: resending",
                   outbox_.watermark(), options_.outbox.stall_timeout.count(), outbox_.size());
    }
    const bool read_input = source_->Poll();
    PullDue(now);
    SyncSpool();
    if (!SendSome(now, kSendBudget)) {
      report.exit = AgentExit::kFailed;
      report.message = fatal_;
      break;
    }
    if (now >= next_status) {
      PublishStatus(now,
                    connected_ ? transport::NodeState::kRunning : transport::NodeState::kDegraded);
      next_status = now + options_.status_period;
    }
    if (now >= next_progress_log) {
      spdlog::info("{}: {}", options_.robot, Progress());
      next_progress_log = now + std::chrono::seconds(10);
    }
    const bool finished = source_->ended() && outbox_.empty() && ever_connected_;
    if (finished && !done_at) {
      done_at = now;
      spdlog::info("all {} message(s) acknowledged by mapper {:016x} after {:.1f} s",
                   outbox_.last_seq(), outbox_.incarnation(), Seconds(now - start_));
    }
    if (done_at && now - *done_at >= options_.linger) {
      report.exit = AgentExit::kAllAcknowledged;
      const Outbox::Counters& c = outbox_.counters();
      report.message = fmt::format(
          "done: {} message(s) ({} odometry, {} inquiries) acknowledged in {:.1f} s; {} "
          "resent ({} reconnect, {} mapper-restart, {} stall rewinds)",
          outbox_.last_seq(), generated_odometry_, generated_inquiries_, Seconds(*done_at - start_),
          c.resends, c.rewinds_reconnect, c.rewinds_incarnation, c.rewinds_stall);
      break;
    }

    // Sleep until something can happen: data (acks, trajectories) wakes the waitset early.
    const OutboxMessage* next = outbox_.NextToSend();
    const bool can_send =
        connected_ && next != nullptr && SeqOf(*next) <= SendableSeq() && now >= blocked_until_;
    if (can_send || (read_input && !outbox_.full())) continue;
    Clock::time_point wake =
        std::min(now + (source_->live() ? kMaxLiveWait : kMaxWait), next_status);
    if (now < blocked_until_) wake = std::min(wake, blocked_until_);
    if (const AgentEvent* ev = source_->Peek();
        ev != nullptr && pacer_.started() && !outbox_.full()) {
      wake = std::min(wake, pacer_.DueAt(ev->release_s));
    }
    const auto wait = std::chrono::duration_cast<milliseconds>(wake - Clock::now());
    if (wait.count() > 0) {
      StatusOr<bool> woke = waitset_.Wait(wait);
      if (!woke.ok()) {
        spdlog::warn("waitset: {}", woke.status().ToString());
        std::this_thread::sleep_for(wait);
      }
    }
  }
  report.complete = (source_->ended() || (source_->live() && report.exit == AgentExit::kStopped)) &&
                    outbox_.empty() && ever_connected_;
  report.last_seq = outbox_.last_seq();
  report.watermark = outbox_.watermark();
  report.counters = outbox_.counters();
  report.last_correction = correction_;
  report.elapsed_s = Seconds(Clock::now() - start_);
  PublishStatus(Clock::now(), transport::NodeState::kStopping);
  return report;
}

}  // namespace tagfleet::agent
