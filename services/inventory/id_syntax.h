#ifndef TAGFLEET_SERVICES_INVENTORY_ID_SYNTAX_H_
#define TAGFLEET_SERVICES_INVENTORY_ID_SYNTAX_H_

#include <cctype>
#include <cstddef>
#include <string_view>

namespace tagfleet::inventory {

// The wire's id syntax (docs/wire-protocol.md): [A-Za-z0-9_.-]{1,64}. Checked here so that a bad
// name fails at start-up with a message, instead of every sample being refused by the transport
// (whose own check sits behind the generated wire types).
inline bool IsValidId(std::string_view id, size_t max_length = 64) {
  if (id.empty() || id.size() > max_length) return false;
  for (char c : id) {
    const unsigned char u = static_cast<unsigned char>(c);
    if (!std::isalnum(u) && c != '_' && c != '.' && c != '-') return false;
  }
  return true;
}

}  // namespace tagfleet::inventory

#endif  // TAGFLEET_SERVICES_INVENTORY_ID_SYNTAX_H_
