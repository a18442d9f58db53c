#include "transport/rejection.h"

namespace tagfleet::transport {

const char* RejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kBadId:
      return "bad_id";
    case RejectReason::kBadText:
      return "bad_text";
    case RejectReason::kNonFinite:
      return "non_finite";
    case RejectReason::kOutOfRange:
      return "out_of_range";
    case RejectReason::kBadCount:
      return "bad_count";
    case RejectReason::kOversizedList:
      return "oversized_list";
    case RejectReason::kMalformedEpc:
      return "malformed_epc";
    case RejectReason::kUnknownAntenna:
      return "unknown_antenna";
    case RejectReason::kDuplicateEntry:
      return "duplicate_entry";
    case RejectReason::kStaleSeq:
      return "stale_seq";
    case RejectReason::kStampBackwards:
      return "stamp_backwards";
    case RejectReason::kRobotMismatch:
      return "robot_mismatch";
    case RejectReason::kOverLimit:
      return "over_limit";
  }
  return "unknown";
}

}  // namespace tagfleet::transport
