#ifndef TAGFLEET_HTTP_LISTEN_ADDRESS_H_
#define TAGFLEET_HTTP_LISTEN_ADDRESS_H_

#include <cstdint>
#include <string>
#include <string_view>

#include "common/status.h"

namespace tagfleet::http {

// The one syntax of every --http-listen flag: HOST:PORT, HOST an IPv4 address or a name
// ("127.0.0.1", "localhost", "0.0.0.0"), or [IPv6]:PORT ("[::1]:8080"). Port 0 asks the kernel
// for a free port (tests), which the server reports once bound.
struct ListenAddress {
  std::string host;
  uint16_t port = 0;

  std::string ToString() const;
};

StatusOr<ListenAddress> ParseListenAddress(std::string_view text);

// True if only this machine can connect: 127.0.0.0/8, ::1 or localhost.
bool IsLoopback(const ListenAddress& address);

}  // namespace tagfleet::http

#endif  // TAGFLEET_HTTP_LISTEN_ADDRESS_H_
