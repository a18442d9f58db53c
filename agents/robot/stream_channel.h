#ifndef TAGFLEET_AGENTS_ROBOT_STREAM_CHANNEL_H_
#define TAGFLEET_AGENTS_ROBOT_STREAM_CHANNEL_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "common/status.h"

namespace tagfleet::agent {

// Where a live robot stream comes from: the agent's stdin, or one client at a time on a Unix
// stream socket or a TCP port the agent listens on. Never blocks: Read takes what has arrived.
// Nothing is read while the caller does not call Read, so a full outbox stops the reading and
// the kernel's socket buffer then stops the writer (backpressure).
class StreamChannel {
 public:
  ~StreamChannel();
  StreamChannel(const StreamChannel&) = delete;
  StreamChannel& operator=(const StreamChannel&) = delete;

  [[nodiscard]] static StatusOr<std::unique_ptr<StreamChannel>> OpenStdin();
  // Listens on `path`; a stale socket file there (no one listening) is replaced.
  [[nodiscard]] static StatusOr<std::unique_ptr<StreamChannel>> ListenUnix(const std::string& path);
  // Listens on HOST:PORT; port 0 takes a free port (bound_port() tells which).
  [[nodiscard]] static StatusOr<std::unique_ptr<StreamChannel>> ListenTcp(const std::string& host,
                                                                          uint16_t port);

  struct ReadResult {
    size_t bytes = 0;           // appended to the buffer
    bool connected = false;     // a client was accepted before these bytes
    bool disconnected = false;  // the client went away after these bytes
    bool ended = false;         // stdin reached its end: nothing will ever come again
  };
  // Accepts a waiting client (refusing any beyond the first with a one-line message), then
  // appends at most `max_bytes` that have arrived to `out` (0: accept only).
  ReadResult Read(std::string& out, size_t max_bytes);

  bool client_connected() const { return client_fd_ >= 0; }
  // Port a TCP channel listens on, 0 otherwise.
  uint16_t bound_port() const { return bound_port_; }
  uint64_t refused_clients() const { return refused_; }
  // "stdin", "unix:/run/robot.sock", "tcp:127.0.0.1:7300".
  const std::string& description() const { return description_; }

 private:
  StreamChannel() = default;
  void AcceptWaiting(ReadResult& result);

  int listen_fd_ = -1;  // -1 for stdin
  int client_fd_ = -1;  // the stdin descriptor or the connected client
  bool is_stdin_ = false;
  uint16_t bound_port_ = 0;
  uint64_t refused_ = 0;
  std::string unix_path_;
  std::string description_;
};

}  // namespace tagfleet::agent

#endif  // TAGFLEET_AGENTS_ROBOT_STREAM_CHANNEL_H_
