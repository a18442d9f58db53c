#include "agents/robot/stream_channel.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <spdlog/spdlog.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace tagfleet::agent {
namespace {

constexpr char kBusyMessage[] =
    "tagfleet-agent: another client is streaming to this robot; one at a time\n";

Status Errno(const std::string& what) {
  return UnavailableError(what + ": " + std::strerror(errno));
}

bool SetNonBlocking(int fd) {
  const int flags = ::fcntl(fd, F_GETFL, 0);
  return flags >= 0 && ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

}  // namespace

StreamChannel::~StreamChannel() {
  if (client_fd_ >= 0 && !is_stdin_) ::close(client_fd_);
  if (listen_fd_ >= 0) ::close(listen_fd_);
  if (!unix_path_.empty()) ::unlink(unix_path_.c_str());
}

StatusOr<std::unique_ptr<StreamChannel>> StreamChannel::OpenStdin() {
  std::unique_ptr<StreamChannel> c(new StreamChannel());
  c->is_stdin_ = true;
  c->client_fd_ = STDIN_FILENO;
  c->description_ = "stdin";
  if (!SetNonBlocking(STDIN_FILENO)) return Errno("stdin");
  return c;
}

StatusOr<std::unique_ptr<StreamChannel>> StreamChannel::ListenUnix(const std::string& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof(addr.sun_path)) {
    return InvalidArgumentError("unix socket path \"" + path + "\" is empty or longer than " +
                                std::to_string(sizeof(addr.sun_path) - 1) + " bytes");
  }
  std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
  std::unique_ptr<StreamChannel> c(new StreamChannel());
  c->description_ = "unix:" + path;
  c->listen_fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (c->listen_fd_ < 0) return Errno("socket");
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0) {
    if (!S_ISSOCK(st.st_mode)) {
      return FailedPreconditionError(path + " exists and is not a socket");
    }
    // Someone listening there is another agent: do not take its socket away.
    const int probe = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
    const bool live =
        probe >= 0 && ::connect(probe, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    if (probe >= 0) ::close(probe);
    if (live) return FailedPreconditionError(path + ": another process listens there");
    ::unlink(path.c_str());
  }
  if (::bind(c->listen_fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) != 0) {
    return Errno("bind " + path);
  }
  c->unix_path_ = path;
  if (::listen(c->listen_fd_, 4) != 0) return Errno("listen " + path);
  return c;
}

StatusOr<std::unique_ptr<StreamChannel>> StreamChannel::ListenTcp(const std::string& host,
                                                                  uint16_t port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port_text = std::to_string(port);
  if (const int rc = ::getaddrinfo(host.c_str(), port_text.c_str(), &hints, &found); rc != 0) {
    return InvalidArgumentError("tcp host \"" + host + "\": " + ::gai_strerror(rc));
  }
  std::unique_ptr<StreamChannel> c(new StreamChannel());
  Status last = UnavailableError("no address for " + host);
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd < 0) continue;
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof(one));
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 4) != 0) {
      last = Errno("listening on " + host + ":" + port_text);
      ::close(fd);
      continue;
    }
    c->listen_fd_ = fd;
    break;
  }
  ::freeaddrinfo(found);
  if (c->listen_fd_ < 0) return last;
  sockaddr_storage bound{};
  socklen_t len = sizeof(bound);
  if (::getsockname(c->listen_fd_, reinterpret_cast<sockaddr*>(&bound), &len) == 0) {
    c->bound_port_ =
        ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                          : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
  }
  const bool v6 = host.find(':') != std::string::npos;
  c->description_ = "tcp:" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(c->bound_port_);
  return c;
}

void StreamChannel::AcceptWaiting(ReadResult& result) {
  if (listen_fd_ < 0) return;
  while (true) {
    const int fd = ::accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd < 0) return;  // EAGAIN: nobody waiting (other errors: try again next turn)
    if (client_fd_ >= 0) {
      (void)!::send(fd, kBusyMessage, sizeof(kBusyMessage) - 1, MSG_NOSIGNAL);
      ::close(fd);
      ++refused_;
      spdlog::warn("{}: refused a second client (one at a time)", description_);
      continue;
    }
    client_fd_ = fd;
    result.connected = true;
    // Others waiting are judged after this one has been read: it may be gone already (a
    // second agent probing whether the socket is in use connects and leaves at once).
    return;
  }
}

StreamChannel::ReadResult StreamChannel::Read(std::string& out, size_t max_bytes) {
  ReadResult result;
  if (client_fd_ < 0) AcceptWaiting(result);
  if (client_fd_ < 0) return result;
  if (max_bytes > 0) {
    const size_t old = out.size();
    out.resize(old + max_bytes);
    ssize_t n;
    do {
      n = ::read(client_fd_, out.data() + old, max_bytes);
    } while (n < 0 && errno == EINTR);
    out.resize(old + static_cast<size_t>(std::max<ssize_t>(n, 0)));
    if (n > 0) {
      result.bytes = static_cast<size_t>(n);
    } else if (n == 0 || (errno != EAGAIN && errno != EWOULDBLOCK)) {
      // End of stream (or a reset connection). A client waiting behind this one is taken at
      // the next call, not refused.
      if (is_stdin_) {
        result.ended = true;
      } else {
        ::close(client_fd_);
        client_fd_ = -1;
        result.disconnected = true;
      }
      return result;
    }
  }
  // Refuse whoever connects while this client streams, at once rather than leaving them
  // hanging in the backlog.
  AcceptWaiting(result);
  return result;
}

}  // namespace tagfleet::agent
