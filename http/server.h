#ifndef TAGFLEET_HTTP_SERVER_H_
#define TAGFLEET_HTTP_SERVER_H_

#include <httplib.h>
// <httplib.h> includes <resolv.h>, whose macro _res breaks Eigen's headers (they name parameters
// _res) wherever they come later in a translation unit; httplib does not use it. So include
// httplib through this header only.
#undef _res

#include <atomic>
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <nlohmann/json.hpp>
#include <string_view>
#include <thread>

#include "common/status.h"
#include "http/listen_address.h"

namespace tagfleet::http {

// Limits that every node's HTTP front end applies; docs/http.md lists them.
struct ServerOptions {
  ListenAddress listen;
  // Request bodies above this get 413 before a handler runs.
  size_t max_body_bytes = size_t{1} << 20;
  // A client that sends (or reads) nothing for this long is disconnected: slow clients cannot
  // hold a worker.
  std::chrono::milliseconds read_timeout{5000};
  std::chrono::milliseconds write_timeout{5000};
  std::chrono::seconds keep_alive_timeout{5};
  size_t keep_alive_max_requests = 100000;
  // Connections are served by this many threads; more wait in the accept queue.
  int worker_threads = 4;
};

// One listening HTTP server on its own thread. Mount routes on routes() before Start(); the
// handlers run on the worker threads, so what they read must be thread-safe. Unmatched paths
// and handler exceptions answer with the JSON error body of ReplyError.
class Server {
 public:
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  httplib::Server& routes() { return *server_; }

  // Binds the address (port 0: any free port) and starts serving.
  [[nodiscard]] Status Start();
  // The bound port (after Start), e.g. for a test that asked for port 0.
  uint16_t port() const { return port_; }
  ListenAddress bound_address() const { return {options_.listen.host, port_}; }
  // Stops accepting, ends the open connections and joins the thread; idempotent.
  void Stop();

 private:
  ServerOptions options_;
  std::unique_ptr<httplib::Server> server_;
  std::thread thread_;
  std::atomic<bool> loop_ended_{false};
  uint16_t port_ = 0;
};

// Makes cpp-httplib answer `req` uncompressed (it would use Brotli at its top quality, which costs
// seconds for a large reply). Every pre-routing hook calls it first; http::Server's own does.
void DisableCompression(const httplib::Request& req);

// Replies `body` as application/json with HTTP status `status`.
void ReplyJson(httplib::Response& res, int status, const nlohmann::json& body);
// The JSON error body of every node: {"status": <reason>, "message": <text>}, with `reason` a
// short snake_case word ("bad_request", "not_found", ...).
void ReplyError(httplib::Response& res, int status, std::string_view reason,
                std::string_view message);
// The snake_case reason of an HTTP status code ("bad_request" for 400, ...).
std::string_view ReasonOf(int status);

}  // namespace tagfleet::http

#endif  // TAGFLEET_HTTP_SERVER_H_
