#include "transport/dds_error.h"

#include <dds/dds.h>

#include <string>
#include <type_traits>

namespace tagfleet::transport {

static_assert(std::is_same_v<dds_return_t, DdsReturnCode>);

Status DdsError(DdsReturnCode rc, std::string_view what) {
  std::string message = std::string(what) + ": " + dds_strretcode(rc);
  switch (rc) {
    case DDS_RETCODE_TIMEOUT:
    case DDS_RETCODE_OUT_OF_RESOURCES:
    case DDS_RETCODE_TRY_AGAIN:
      return UnavailableError(std::move(message));
    case DDS_RETCODE_BAD_PARAMETER:
    case DDS_RETCODE_INCONSISTENT_POLICY:
    case DDS_RETCODE_IMMUTABLE_POLICY:
      return InvalidArgumentError(std::move(message));
    case DDS_RETCODE_ALREADY_DELETED:
    case DDS_RETCODE_PRECONDITION_NOT_MET:
    case DDS_RETCODE_NOT_ENABLED:
    case DDS_RETCODE_ILLEGAL_OPERATION:
    case DDS_RETCODE_NOT_ALLOWED_BY_SECURITY:  // the permissions do not grant it
      return FailedPreconditionError(std::move(message));
    default:
      return InternalError(std::move(message));
  }
}

}  // namespace tagfleet::transport
