#include "http/server.h"

#include <spdlog/spdlog.h>
#include <sys/socket.h>

#include <atomic>
#include <exception>
#include <memory>
#include <string>

namespace tagfleet::http {

Server::Server(ServerOptions options)
    : options_(std::move(options)), server_(std::make_unique<httplib::Server>()) {
  const int threads = options_.worker_threads > 0 ? options_.worker_threads : 1;
  server_->new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  server_->set_payload_max_length(options_.max_body_bytes);
  server_->set_read_timeout(options_.read_timeout);
  server_->set_write_timeout(options_.write_timeout);
  server_->set_keep_alive_timeout(options_.keep_alive_timeout.count());
  server_->set_keep_alive_max_count(options_.keep_alive_max_requests);
  server_->set_tcp_nodelay(true);
  // cpp-httplib compresses text and JSON replies with Brotli at its highest quality whenever the
  // client accepts it, as every browser does: 7.6 s for the live map's 10 000 tags against
  // 0.15 s uncompressed. The nodes answer on a LAN, where the bytes cost less than that CPU, so
  // replies go uncompressed (an AccessPolicy's pre-routing hook does the same).
  server_->set_pre_routing_handler([](const httplib::Request& req, httplib::Response&) {
    DisableCompression(req);
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // httplib's default also sets SO_REUSEPORT, with which a second node on the same port binds
  // too and silently takes part of the first one's connections. SO_REUSEADDR alone still allows
  // a restart while old connections linger in TIME_WAIT.
  server_->set_socket_options([](socket_t sock) {
    const int yes = 1;
    setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
  });
  // Only statuses no handler answered get the generic body (a handler's own error stays).
  server_->set_error_handler([](const httplib::Request& req, httplib::Response& res) {
    if (!res.body.empty()) return;
    const std::string message = res.status == 404   ? "no route for " + req.method + " " + req.path
                                : res.status == 413 ? "request body too large"
                                                    : std::string(ReasonOf(res.status));
    ReplyError(res, res.status, ReasonOf(res.status), message);
  });
  server_->set_exception_handler(
      [](const httplib::Request& req, httplib::Response& res, std::exception_ptr ep) {
        std::string what = "unknown exception";
        try {
          if (ep) std::rethrow_exception(ep);
        } catch (const std::exception& e) {
          what = e.what();
        } catch (...) {
        }
        spdlog::error("http: {} {} failed: {}", req.method, req.path, what);
        ReplyError(res, 500, "internal", "internal error");
      });
}

Server::~Server() { Stop(); }

Status Server::Start() {
  if (thread_.joinable()) return FailedPreconditionError("http server already started");
  const std::string& host = options_.listen.host;
  if (options_.listen.port == 0) {
    const int port = server_->bind_to_any_port(host);
    if (port <= 0) {
      return UnavailableError("http: cannot bind " + options_.listen.ToString());
    }
    port_ = static_cast<uint16_t>(port);
  } else {
    if (!server_->bind_to_port(host, options_.listen.port)) {
      return UnavailableError("http: cannot bind " + options_.listen.ToString() +
                              " (address in use or not local?)");
    }
    port_ = options_.listen.port;
  }
  thread_ = std::thread([this] {
    server_->listen_after_bind();
    loop_ended_.store(true);
  });
  spdlog::info("http: listening on {}", bound_address().ToString());
  return Status::Ok();
}

void Server::Stop() {
  if (!thread_.joinable()) return;
  // httplib's stop() does nothing until listen_after_bind has entered its loop, so a Stop right
  // after Start would leave the thread serving forever and the join below waiting for it.
  while (!server_->is_running() && !loop_ended_.load()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  server_->stop();
  thread_.join();
}

void DisableCompression(const httplib::Request& req) {
  // The Request is the library's own non-const object, handed to the hooks as const.
  const_cast<httplib::Request&>(req).headers.erase("Accept-Encoding");
}

void ReplyJson(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void ReplyError(httplib::Response& res, int status, std::string_view reason,
                std::string_view message) {
  ReplyJson(res, status, {{"status", reason}, {"message", message}});
}

std::string_view ReasonOf(int status) {
  switch (status) {
    case 400:
      return "bad_request";
    case 401:
      return "unauthenticated";
    case 403:
      return "forbidden";
    case 404:
      return "not_found";
    case 405:
      return "method_not_allowed";
    case 408:
      return "timeout";
    case 413:
      return "payload_too_large";
    case 414:
      return "uri_too_long";
    case 429:
      return "rate_limited";
    case 500:
      return "internal";
    case 503:
      return "unavailable";
    default:
      return status >= 500 ? "internal" : status >= 400 ? "bad_request" : "ok";
  }
}

}  // namespace tagfleet::http
