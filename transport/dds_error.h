#ifndef TAGFLEET_TRANSPORT_DDS_ERROR_H_
#define TAGFLEET_TRANSPORT_DDS_ERROR_H_

#include <string_view>

#include "common/status.h"
#include "transport/entity_handle.h"

namespace tagfleet::transport {

// Turns a negative Cyclone return code into a Status that says whether retrying can help:
// timeouts and exhausted resources are kUnavailable (a reliable writer blocked by a full
// reader history, for instance), bad parameters kInvalidArgument, what DDS Security's
// permissions refuse kFailedPrecondition, the rest kInternal.
// `rc` must be negative.
[[nodiscard]] Status DdsError(DdsReturnCode rc, std::string_view what);

// Status::Ok() for rc >= 0, else DdsError(rc, what).
[[nodiscard]] inline Status DdsCheck(DdsReturnCode rc, std::string_view what) {
  return rc >= 0 ? Status::Ok() : DdsError(rc, what);
}

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_DDS_ERROR_H_
