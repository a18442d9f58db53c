#ifndef TAGFLEET_TRANSPORT_TAG_CHANGE_CONVERSIONS_H_
#define TAGFLEET_TRANSPORT_TAG_CHANGE_CONVERSIONS_H_

#include "common/status.h"
#include "tagfleet.h"
#include "transport/conversions.h"
#include "transport/messages.h"

// TagChangeMsg to and from the wire (tagfleet/tag_change, and InventoryReply.changes), with the
// contract of conversions.h: ToWire fails on what does not fit the wire, FromWire expects a
// validated sample and fails cleanly on one that is not.
namespace tagfleet::transport {

using TagChangeWire = WireHolder<tagfleet_wire_TagChange>;

// A position the kind does not carry is written as 0, whatever the message holds.
[[nodiscard]] Status TagChangeToWire(const TagChangeMsg& msg, tagfleet_wire_TagChange* out);
// A position the kind does not carry comes out 0, whatever the sample holds.
[[nodiscard]] StatusOr<TagChangeMsg> TagChangeFromWire(const tagfleet_wire_TagChange& s);

[[nodiscard]] Status ToWire(const TagChangeMsg& msg, TagChangeWire* out);
[[nodiscard]] StatusOr<TagChangeMsg> FromWire(const tagfleet_wire_TagChange& s);

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_TAG_CHANGE_CONVERSIONS_H_
