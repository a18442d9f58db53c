#include "agents/robot/live_source.h"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <cmath>
#include <utility>

#include "io/number_format.h"
#include "io/robot_stream_line.h"
#include "io/value_ranges.h"
#include "transport/status_counters.h"

namespace tagfleet::agent {
namespace {

// Bytes taken from the channel per Poll: small enough that a full outbox stops the reading
// after a few hundred lines, large enough that one turn of the agent loop keeps up with a fast
// client.
constexpr size_t kReadChunkBytes = 16 * 1024;

// RateLimitedLog keys.
enum LogKey : uint64_t { kLogBadLine = 1, kLogSkewed, kLogPaused };

}  // namespace

LiveSource::LiveSource(std::unique_ptr<StreamChannel> channel, LiveSourceOptions options)
    : channel_(std::move(channel)), options_(std::move(options)) {}

std::string LiveSource::description() const {
  return (channel_ ? channel_->description() : std::string("lines")) + " (robot " + options_.robot +
         ", live)";
}

void LiveSource::BadLine(const std::string& reason) {
  ++counters_.bad_lines;
  log_.Log(kLogBadLine, spdlog::level::warn, "{} connection {} line {}: {}; line skipped",
           channel_ ? channel_->description() : "stream", counters_.connections, line_number_,
           reason);
}

void LiveSource::ReleaseCovered(double odometry_stamp_s) {
  while (!waiting_.empty() && waiting_.front().stamp_s() <= odometry_stamp_s) {
    AgentEvent ev = std::move(waiting_.front());
    waiting_.pop_front();
    ev.release_s = odometry_stamp_s;
    queue_.push_back(std::move(ev));
    ++produced_inquiries_;
  }
}

void LiveSource::HandleLine(std::string_view line) {
  ++line_number_;
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  const size_t first = line.find_first_not_of(" \t");
  if (first == std::string_view::npos || line[first] == '#') return;
  ++counters_.lines;
  StatusOr<io::StreamRecord> record =
      io::ParseRobotStreamLine(line, options_.robot, options_.antenna_names, tags_);
  if (!record.ok()) return BadLine(record.status().message());

  if (const auto* o = std::get_if<io::StreamOdometry>(&*record)) {
    if (last_odometry_s_ && o->stamp_s <= *last_odometry_s_) {
      if (catching_up_odometry_) {
        ++counters_.resent;
        return;
      }
      return BadLine(fmt::format("odometry t {} is not after the previous odometry t {}",
                                 io::FormatDouble(o->stamp_s),
                                 io::FormatDouble(*last_odometry_s_)));
    }
    if (!first_odometry_s_) first_odometry_s_ = o->stamp_s;
    last_odometry_s_ = o->stamp_s;
    catching_up_odometry_ = false;
    queue_.push_back(AgentEvent{o->stamp_s, OdometryEvent{o->stamp_s, o->pose}});
    ++produced_odometry_;
    ReleaseCovered(o->stamp_s);
    return;
  }
  auto& q = std::get<io::StreamInquiry>(*record);
  if (last_inquiry_s_ && q.stamp_s <= *last_inquiry_s_) {
    if (catching_up_inquiries_) {
      ++counters_.resent;
      return;
    }
    return BadLine(fmt::format("inquiry t {} is not after the previous inquiry t {}",
                               io::FormatDouble(q.stamp_s), io::FormatDouble(*last_inquiry_s_)));
  }
  if (!first_odometry_s_ || q.stamp_s < *first_odometry_s_) {
    return BadLine(fmt::format(
        "inquiry t {} is before the first odometry sample{}", io::FormatDouble(q.stamp_s),
        first_odometry_s_ ? " (t " + io::FormatDouble(*first_odometry_s_) + ")"
                          : std::string(" (none yet)")));
  }
  const double skew_s = q.stamp_s - *last_odometry_s_;
  if (std::abs(skew_s) > options_.max_skew_s) {
    ++counters_.skewed;
    log_.Log(kLogSkewed, spdlog::level::warn,
             "connection {} line {}: inquiry t {} is {:+.3f} s from the newest odometry t {} "
             "(--max-skew-s {}): reader and odometry clocks disagree; inquiry dropped",
             counters_.connections, line_number_, io::FormatDouble(q.stamp_s), skew_s,
             io::FormatDouble(*last_odometry_s_), options_.max_skew_s);
    return;
  }
  // A skewed stamp does not count as the stream's newest: one wrong clock reading must not
  // turn the good inquiries after it into bad lines.
  last_inquiry_s_ = q.stamp_s;
  catching_up_inquiries_ = false;
  if (waiting_.size() >= options_.max_waiting_inquiries) {
    return BadLine(fmt::format("{} inquiries already wait for odometry after t {}", waiting_.size(),
                               io::FormatDouble(*last_odometry_s_)));
  }
  slam::Inquiry inquiry;
  inquiry.robot = options_.robot;
  inquiry.stamp_s = q.stamp_s;
  inquiry.fingerprint = std::move(q.fingerprint);
  waiting_.push_back(AgentEvent{q.stamp_s, InquiryEvent{std::move(inquiry)}});
  // Covered already by the newest odometry sample (at or after its stamp).
  ReleaseCovered(*last_odometry_s_);
}

void LiveSource::HandleBuffer(bool at_end) {
  size_t start = 0;
  while (true) {
    const size_t nl = buffer_.find('\n', start);
    if (nl == std::string::npos) break;
    if (skipping_long_line_) {
      skipping_long_line_ = false;
    } else {
      HandleLine(std::string_view(buffer_).substr(start, nl - start));
    }
    start = nl + 1;
  }
  buffer_.erase(0, start);
  if (!skipping_long_line_ && buffer_.size() > io::kMaxLineBytes) {
    ++line_number_;
    ++counters_.lines;
    BadLine(fmt::format("line longer than {} bytes", io::kMaxLineBytes));
    skipping_long_line_ = true;
  }
  if (skipping_long_line_) buffer_.clear();
  if (at_end && !buffer_.empty()) {
    // A last line without its line break: complete at the end of stdin, cut short when a
    // client went away mid-line.
    if (channel_ended_) {
      HandleLine(buffer_);
    } else {
      ++line_number_;
      ++counters_.lines;
      BadLine("incomplete line (no line break) when the client disconnected");
    }
    buffer_.clear();
  }
  if (at_end) skipping_long_line_ = false;
}

bool LiveSource::Poll() {
  if (channel_ == nullptr || channel_ended_) return false;
  // While the agent takes nothing, nothing is read: the client's writes then block once the
  // socket buffers are full. Waiting clients are still accepted or refused.
  const bool full = queue_.size() >= options_.max_queued;
  if (full && !paused_) {
    ++counters_.backpressure_pauses;
    log_.Log(kLogPaused, spdlog::level::info,
             "{}: outbox full, reading paused until the mapper acknowledges more",
             channel_->description());
  }
  paused_ = full;
  const StreamChannel::ReadResult r = channel_->Read(buffer_, full ? 0 : kReadChunkBytes);
  if (r.connected) {
    ++counters_.connections;
    line_number_ = 0;
    catching_up_odometry_ = catching_up_inquiries_ = true;
    spdlog::info("{}: client connected (connection {})", channel_->description(),
                 counters_.connections);
  }
  if (r.ended) channel_ended_ = true;
  HandleBuffer(r.disconnected || r.ended);
  if (r.disconnected) {
    ++counters_.disconnects;
    spdlog::info("{}: client disconnected after {} line(s); waiting for the next one",
                 channel_->description(), line_number_);
  }
  if (r.ended) {
    spdlog::info(
        "{}: end of input after {} line(s): {} taken, {} resent (skipped), {} bad, {} "
        "skewed",
        channel_->description(), line_number_, produced_odometry_ + produced_inquiries_,
        counters_.resent, counters_.bad_lines, counters_.skewed);
    Finish();
  }
  return r.bytes > 0 || r.connected || r.disconnected || r.ended;
}

void LiveSource::Finish() {
  channel_ended_ = true;
  if (!waiting_.empty()) {
    counters_.uncovered += waiting_.size();
    spdlog::warn("{} inquiry(ies) after the last odometry t {} dropped: no odometry covers them",
                 waiting_.size(), io::FormatDouble(last_odometry_s_.value_or(0.0)));
    waiting_.clear();
  }
}

void LiveSource::ResumeAfter(std::optional<double> odometry_s, std::optional<double> inquiry_s) {
  if (odometry_s) {
    last_odometry_s_ = odometry_s;
    // The spooled odometry began earlier; inquiries after the newest spooled one are covered.
    first_odometry_s_ = -io::kMaxAbsStampS;
  }
  if (inquiry_s) last_inquiry_s_ = inquiry_s;
}

void LiveSource::AddCounters(transport::StatusMsg& msg) const {
  using namespace transport::counters;
  transport::AddCounter(msg, kLiveLines, counters_.lines);
  transport::AddCounter(msg, kLiveResent, counters_.resent);
  transport::AddCounter(msg, kLiveBadLines, counters_.bad_lines);
  transport::AddCounter(msg, kLiveSkewed, counters_.skewed);
  transport::AddCounter(msg, kLiveUncovered, counters_.uncovered);
  transport::AddCounter(msg, kLiveConnections, counters_.connections);
  transport::AddCounter(msg, kLiveDisconnects, counters_.disconnects);
  transport::AddCounter(msg, kLiveRefused, channel_ ? channel_->refused_clients() : 0);
  transport::AddCounter(msg, kLiveBackpressurePauses, counters_.backpressure_pauses);
}

}  // namespace tagfleet::agent
