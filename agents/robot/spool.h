#ifndef TAGFLEET_AGENTS_ROBOT_SPOOL_H_
#define TAGFLEET_AGENTS_ROBOT_SPOOL_H_

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "agents/robot/outbox.h"
#include "common/status.h"
#include "slam/core/tag_dictionary.h"

namespace tagfleet::agent {

struct SpoolOptions {
  std::filesystem::path dir;
  std::string robot;
  // A segment that has grown past this is closed and a new one started; closed segments whose
  // messages are all acknowledged are deleted, so the spool holds what is unacknowledged plus
  // at most one segment.
  uint64_t segment_bytes = 4u << 20;
};

// What a spool held when it was opened.
struct SpoolRecovery {
  uint64_t last_seq = 0;   // the next message gets last_seq + 1
  uint64_t watermark = 0;  // highest acknowledgement recorded (or implied by trimmed segments)
  std::vector<OutboxMessage> unacknowledged;  // seq > watermark, in seq order
  size_t segments = 0;
  uint64_t torn_bytes = 0;  // cut off the newest segment's end
  // Stamps of the newest odometry sample and inquiry ever spooled (acknowledged or not).
  std::optional<double> last_odometry_s, last_inquiry_s;
};

// The agent's durable outbox on the robot (docs/live-robots.md, "The spool"): an append-only log
// of CRC-framed segments (spool_record.h) in one directory per robot. Every message is appended
// and fsync'd (one fdatasync per batch: group commit) before the agent may send it, so what a
// robot produced survives an agent crash or reboot, and seqs continue after the last one instead
// of restarting at 1 (where the mapper would drop them as already acknowledged).
// Not thread-safe.
class Spool {
 public:
  // Opens (or creates) the spool. A torn tail of the newest segment, what a crash during a write
  // leaves, is cut off with a warning; any other damage is kDataLoss naming the file and
  // offset. A spool of another robot is kFailedPrecondition. EPCs of the recovered inquiries are
  // interned into `tags`.
  [[nodiscard]] static StatusOr<std::unique_ptr<Spool>> Open(const SpoolOptions& options,
                                                             slam::TagDictionary& tags,
                                                             SpoolRecovery* recovery);
  ~Spool();
  Spool(const Spool&) = delete;
  Spool& operator=(const Spool&) = delete;

  // Buffers one message (its seq must be last_seq() + 1). Durable after the next Sync.
  void Append(const OutboxMessage& message, const slam::TagDictionary& tags);
  // Writes and fdatasyncs what Append buffered. On failure the file is cut back to what was
  // durable, the buffer is kept and the next Sync tries again.
  [[nodiscard]] Status Sync();
  bool needs_sync() const { return appended_seq_ > durable_seq_; }

  // The mapper made every seq <= watermark durable: records it (written with the next batch)
  // and deletes closed segments that hold nothing above it.
  [[nodiscard]] Status Acknowledge(uint64_t watermark);

  uint64_t durable_seq() const { return durable_seq_; }
  uint64_t last_seq() const { return appended_seq_; }
  size_t segments() const { return segments_.size(); }
  uint64_t bytes() const;
  uint64_t syncs() const { return syncs_; }
  const std::filesystem::path& dir() const { return options_.dir; }

  // "spool-00000000000000000001.log": the segment whose first message has seq `first_seq`.
  static std::string SegmentName(uint64_t first_seq);

 private:
  struct Segment {
    uint64_t first_seq = 0;
    std::filesystem::path path;
    uint64_t bytes = 0;
  };

  explicit Spool(SpoolOptions options) : options_(std::move(options)) {}
  [[nodiscard]] Status StartSegment(uint64_t first_seq);
  [[nodiscard]] Status Trim();

  SpoolOptions options_;
  std::vector<Segment> segments_;  // by first_seq; the last one is being appended to
  int fd_ = -1;                    // the last segment
  std::string pending_;            // frames not yet written
  uint64_t appended_seq_ = 0;
  uint64_t durable_seq_ = 0;
  uint64_t watermark_ = 0;
  uint64_t syncs_ = 0;
  std::optional<double> last_odometry_s_, last_inquiry_s_;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_SPOOL_H_
