#include "transport/wire_limits.h"

#include "slam/core/epc.h"
#include "tagfleet.h"

namespace tagfleet::transport {
namespace {

static_assert(kMaxIdLength == tagfleet_wire_ID_MAX_LENGTH);
static_assert(kEpcHexDigits == tagfleet_wire_EPC_HEX_DIGITS);
static_assert(kMaxAntennaNameLength == tagfleet_wire_ANTENNA_NAME_MAX_LENGTH);
static_assert(kMaxMessageLength == tagfleet_wire_MESSAGE_MAX_LENGTH);
static_assert(kMaxCounterNameLength == tagfleet_wire_COUNTER_NAME_MAX_LENGTH);
static_assert(kMaxAntennas == tagfleet_wire_MAX_ANTENNAS);
static_assert(kMaxReadsPerAntenna == tagfleet_wire_MAX_READS_PER_ANTENNA);
static_assert(kMaxTrajectoryNodes == tagfleet_wire_MAX_TRAJECTORY_NODES);
static_assert(kMaxQueryResults == tagfleet_wire_MAX_QUERY_RESULTS);
static_assert(kMaxCounters == tagfleet_wire_MAX_COUNTERS);

// Every identifier field of the wire (string<N>: char[N + 1]) has the bound of its kind.
static_assert(sizeof(tagfleet_wire_Inquiry::robot) - 1 == MaxIdLength(IdKind::kRobot));
static_assert(sizeof(tagfleet_wire_Odometry::robot) - 1 == MaxIdLength(IdKind::kRobot));
static_assert(sizeof(tagfleet_wire_AntennaReads::name) - 1 == MaxIdLength(IdKind::kAntenna));
static_assert(sizeof(tagfleet_wire_InventoryRequest::client_id) - 1 ==
              MaxIdLength(IdKind::kClient));
static_assert(sizeof(tagfleet_wire_NodeStatus::node) - 1 == MaxIdLength(IdKind::kNode));
static_assert(sizeof(tagfleet_wire_Counter::name) - 1 == MaxIdLength(IdKind::kCounter));
static_assert(sizeof(tagfleet_wire_TagMapEntry::last_robot) - 1 == MaxIdLength(IdKind::kRobot));

}  // namespace
}  // namespace tagfleet::transport
