#ifndef TAGFLEET_TRANSPORT_DOMAIN_H_
#define TAGFLEET_TRANSPORT_DOMAIN_H_

#include <cstdint>

// A DDS domain without the DDS headers: Cyclone's default domain (its configuration decides) or
// an explicit id. Every program's --domain flag takes -1 (or any negative id) for the default.
namespace tagfleet::transport {

class Domain {
 public:
  static constexpr int kMaxId = 232;  // DDS domain ids lie in 0..232.

  Domain() = default;  // Cyclone's default domain.
  // `id` < 0: the default domain; otherwise that domain (0..kMaxId; Participant::Create refuses
  // others).
  static constexpr Domain FromFlag(int id) { return Domain(id < 0 ? -1 : id); }

  constexpr bool is_default() const { return id_ < 0; }
  // The explicit id; only when !is_default().
  constexpr uint32_t id() const { return static_cast<uint32_t>(id_); }
  constexpr bool operator==(const Domain&) const = default;

 private:
  constexpr explicit Domain(int id) : id_(id) {}
  int id_ = -1;
};

}  // namespace tagfleet::transport

#endif  // TAGFLEET_TRANSPORT_DOMAIN_H_
