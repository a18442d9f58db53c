#ifndef TAGFLEET_TRANSPORT_ENTITY_HANDLE_H_
#define TAGFLEET_TRANSPORT_ENTITY_HANDLE_H_

#include <cstdint>

namespace tagfleet::transport {

// A Cyclone entity (dds_entity_t) or return code (dds_return_t) for headers that do not include
// the DDS C API; dds_entity.cc checks that the types agree.
using EntityHandle = int32_t;
using DdsReturnCode = int32_t;

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_ENTITY_HANDLE_H_
