#ifndef TAGFLEET_AGENTS_ROBOT_LIVE_SOURCE_H_
#define TAGFLEET_AGENTS_ROBOT_LIVE_SOURCE_H_

#include <cstddef>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "agents/robot/event_source.h"
#include "agents/robot/stream_channel.h"
#include "transport/rate_limited_log.h"

namespace tagfleet::agent {

struct LiveSourceOptions {
  std::string robot;
  std::vector<std::string> antenna_names;  // sorted; an inquiry naming another is a bad line
  // An inquiry stamped further than this from the newest odometry stamp is counted as skewed
  // and dropped: its pose would be interpolated from odometry of another moment.
  double max_skew_s = 2.0;
  // Events parsed but not yet taken by the agent. Reading stops while this many wait, so the
  // outbox being full stops the reading (backpressure) instead of growing a queue here.
  size_t max_queued = 1024;
  // Inquiries waiting for the odometry sample that covers their stamp.
  size_t max_waiting_inquiries = 4096;
};

// A robot's own software streaming odometry and inquiries line by line
// (io/robot_stream_line.h, docs/live-robots.md) through a StreamChannel. Checks what the
// delivery protocol needs: stamps strictly increase per stream (odometry, inquiries), every
// inquiry lies after the first odometry sample and within max_skew_s of the newest one, and is
// released right after the first odometry sample at or after its stamp (the agent publishes that
// sample first, so the mapper can interpolate the inquiry's pose). A line that fails is counted,
// logged (rate-limited, with connection and line number and the reason) and skipped.
class LiveSource : public EventSource {
 public:
  LiveSource(std::unique_ptr<StreamChannel> channel, LiveSourceOptions options);

  const AgentEvent* Peek() const override { return queue_.empty() ? nullptr : &queue_.front(); }
  void Pop() override { queue_.pop_front(); }
  bool Poll() override;
  bool ended() const override { return channel_ended_ && queue_.empty(); }
  bool live() const override { return true; }
  void AddCounters(transport::StatusMsg& msg) const override;
  void ResumeAfter(std::optional<double> odometry_s, std::optional<double> inquiry_s) override;

  const std::vector<std::string>& antenna_names() const override { return options_.antenna_names; }
  const slam::TagDictionary& dictionary() const override { return tags_; }
  size_t total_odometry() const override { return produced_odometry_; }
  size_t total_inquiries() const override { return produced_inquiries_; }
  std::string description() const override;

  // One complete line (without its line break), as Poll hands them over; for tests.
  void HandleLine(std::string_view line);
  // The stream ended: inquiries still waiting for their odometry are dropped (counted).
  void Finish();

  struct Counters {
    uint64_t lines = 0;      // non-blank, non-comment lines
    uint64_t resent = 0;     // repeated at the start of a connection, already taken: skipped
    uint64_t bad_lines = 0;  // refused: syntax, fields, unknown antenna, stamp order
    uint64_t skewed = 0;     // inquiries too far from the odometry clock
    uint64_t uncovered = 0;  // inquiries no odometry sample ever covered
    uint64_t connections = 0;
    uint64_t disconnects = 0;
    uint64_t backpressure_pauses = 0;  // times reading stopped because the agent was full
  };
  const Counters& counters() const { return counters_; }
  const StreamChannel* channel() const { return channel_.get(); }

 private:
  void BadLine(const std::string& reason);
  void HandleBuffer(bool at_end);
  void ReleaseCovered(double odometry_stamp_s);

  std::unique_ptr<StreamChannel> channel_;
  LiveSourceOptions options_;
  slam::TagDictionary tags_;
  std::deque<AgentEvent> queue_;
  std::deque<AgentEvent> waiting_;  // inquiries after the newest odometry stamp
  std::string buffer_;              // bytes of the line being received
  bool skipping_long_line_ = false;
  bool paused_ = false;
  bool channel_ended_ = false;
  uint64_t line_number_ = 0;  // within the current connection
  // Since the client connected, no line of that stream has been newer than what the agent has:
  // a stamp at or before the last one is a resend, not a bad line.
  bool catching_up_odometry_ = true, catching_up_inquiries_ = true;
  std::optional<double> first_odometry_s_, last_odometry_s_, last_inquiry_s_;
  size_t produced_odometry_ = 0, produced_inquiries_ = 0;
  Counters counters_;
  transport::RateLimitedLog log_;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_LIVE_SOURCE_H_
