#ifndef TAGFLEET_AGENTS_ROBOT_SPOOL_RECORD_H_
#define TAGFLEET_AGENTS_ROBOT_SPOOL_RECORD_H_

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

#include "agents/robot/outbox.h"
#include "common/status.h"
#include "slam/core/tag_dictionary.h"

// Byte layout of the agent's spool (docs/live-robots.md, "The spool"). Little-endian.
//
// Frame: uint32 payload length (1..kMaxSpoolPayloadBytes), uint32 CRC-32C of the length bytes
// and the payload, then the payload. Its first byte says what it is:
//   'H' segment header (always the first frame): uint32 format version, uint64 first seq of the
//       segment, float64 stamps of the newest odometry and inquiry before it (NaN: none),
//       uint16 length + bytes of the robot id
//   'O' odometry: uint64 seq, float64 stamp_s, x_m, y_m, theta_rad
//   'I' inquiry: uint64 seq, float64 stamp_s, uint16 antennas; per antenna uint16 length + name,
//       uint32 reads, per read 12 EPC bytes + uint32 count
//   'A' acknowledgement: uint64 watermark the mapper acknowledged
// EPCs are stored as EPCs, not dictionary indices, so a spool means the same after a restart.
namespace tagfleet::agent {

inline constexpr uint32_t kSpoolFormatVersion = 1;
inline constexpr size_t kSpoolFrameHeaderBytes = 8;
inline constexpr uint32_t kMaxSpoolPayloadBytes = 16u << 20;

struct SpoolHeader {
  uint32_t version = kSpoolFormatVersion;
  uint64_t first_seq = 1;
  // Carried from segment to segment so that they survive trimming: a live source continues
  // after them (docs/live-robots.md, "Restarts").
  std::optional<double> last_odometry_s, last_inquiry_s;
  std::string robot;
};
struct SpoolAck {
  uint64_t watermark = 0;
};
using SpoolRecord = std::variant<SpoolHeader, OutboxMessage, SpoolAck>;

// Appends the frame of one record to `out`. Inquiry tag indices are looked up in `tags`.
void AppendSpoolHeader(const SpoolHeader& header, std::string& out);
void AppendSpoolMessage(const OutboxMessage& message, const slam::TagDictionary& tags,
                        std::string& out);
void AppendSpoolAck(uint64_t watermark, std::string& out);

// Decodes one payload (a frame that passed its checksum). Messages get `robot` and EPCs are
// interned into `tags`. kDataLoss if the payload does not decode.
[[nodiscard]] StatusOr<SpoolRecord> DecodeSpoolPayload(std::string_view payload,
                                                       const std::string& robot,
                                                       slam::TagDictionary& tags);

// What is found at one offset of a segment.
enum class SpoolFrameStatus { kOk, kTruncated, kBadLength, kBadChecksum };
struct SpoolFrame {
  SpoolFrameStatus status = SpoolFrameStatus::kOk;
  std::string_view payload;  // kOk
  size_t frame_bytes = 0;    // kOk and kBadChecksum: header + declared payload
};
SpoolFrame ParseSpoolFrame(std::string_view data);

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_SPOOL_RECORD_H_
