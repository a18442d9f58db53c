#ifndef TAGFLEET_TRANSPORT_WIRE_LIMITS_H_
#define TAGFLEET_TRANSPORT_WIRE_LIMITS_H_

#include <cstddef>

#include "common/identifier.h"

// The bounds of the wire types (idl/tagfleet.idl) for code that does not see the generated
// header; wire_limits.cc checks each against the IDL at compile time. Identifier lengths are
// those of common/identifier.h, which every reader of names (datasets, flags, configuration)
// applies, so a name that reads is a name the wire carries.
namespace tagfleet::transport {

inline constexpr size_t kMaxIdLength = kMaxRobotIdLength;  // robot, client and node ids
inline constexpr size_t kEpcHexDigits = 24;                // EPC-96 as hex text
inline constexpr size_t kMaxAntennaNameLength = tagfleet::kMaxAntennaNameLength;
inline constexpr size_t kMaxMessageLength = 256;  // free text: details, error messages
inline constexpr size_t kMaxCounterNameLength = tagfleet::kMaxCounterNameLength;
inline constexpr size_t kMaxAntennas = 16;  // per inquiry
inline constexpr size_t kMaxReadsPerAntenna = 4096;
inline constexpr size_t kMaxTrajectoryNodes = 100000;  // per published trajectory
inline constexpr size_t kMaxQueryResults = 10000;
inline constexpr size_t kMaxCounters = 64;  // per status heartbeat

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_WIRE_LIMITS_H_
