// tagfleet-stream-robot-example: what a robot's own software does to feed a live agent
// (docs/live-robots.md). Replays one robot of a dataset folder as stream lines
// (io/robot_stream_line.h) in stamp order, in real time or faster, to tcp:HOST:PORT,
// unix:PATH or stdout ("-"). Writes block while the agent is not reading (backpressure).
// --bad-lines and --reconnect-after exercise the agent's handling of bad input and reconnects.
#include <netdb.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "io/dataset.h"
#include "io/robot_stream_line.h"

namespace {

using tagfleet::Status;
using tagfleet::StatusOr;

// An open connection to the agent (or stdout).
class Sink {
 public:
  static StatusOr<Sink> Open(const std::string& to) {
    Sink sink;
    if (to == "-") {
      sink.fd_ = STDOUT_FILENO;
      return sink;
    }
    if (to.starts_with("unix:")) {
      const std::string path = to.substr(5);
      sockaddr_un addr{};
      addr.sun_family = AF_UNIX;
      if (path.empty() || path.size() >= sizeof(addr.sun_path)) {
        return tagfleet::InvalidArgumentError("bad unix socket path \"" + path + "\"");
      }
      std::memcpy(addr.sun_path, path.c_str(), path.size() + 1);
      sink.fd_ = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
      if (sink.fd_ < 0 || ::connect(sink.fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr))) {
        return tagfleet::UnavailableError("connecting to " + to + ": " + std::strerror(errno));
      }
      return sink;
    }
    if (to.starts_with("tcp:")) {
      const std::string rest = to.substr(4);
      const size_t colon = rest.rfind(':');
      if (colon == std::string::npos)
        return tagfleet::InvalidArgumentError("expected tcp:HOST:PORT");
      std::string host = rest.substr(0, colon);
      if (host.size() > 2 && host.front() == '[') host = host.substr(1, host.size() - 2);
      addrinfo hints{};
      hints.ai_socktype = SOCK_STREAM;
      addrinfo* found = nullptr;
      if (::getaddrinfo(host.c_str(), rest.substr(colon + 1).c_str(), &hints, &found) != 0) {
        return tagfleet::InvalidArgumentError("cannot resolve " + to);
      }
      for (addrinfo* a = found; a != nullptr && sink.fd_ < 0; a = a->ai_next) {
        const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, 0);
        if (fd >= 0 && ::connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
          sink.fd_ = fd;
        } else if (fd >= 0) {
          ::close(fd);
        }
      }
      ::freeaddrinfo(found);
      if (sink.fd_ < 0) {
        return tagfleet::UnavailableError("connecting to " + to + ": " + std::strerror(errno));
      }
      return sink;
    }
    return tagfleet::InvalidArgumentError("--to \"" + to +
                                          "\": expected tcp:HOST:PORT, unix:PATH or -");
  }

  Sink() = default;
  Sink(Sink&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Sink& operator=(Sink&& o) noexcept {
    std::swap(fd_, o.fd_);
    return *this;
  }
  ~Sink() {
    if (fd_ > STDERR_FILENO) ::close(fd_);
  }

  // Blocks until all of `bytes` is written: the agent reads only while its outbox has room.
  Status Write(std::string_view bytes) {
    while (!bytes.empty()) {
      const ssize_t n = fd_ == STDOUT_FILENO
                            ? ::write(fd_, bytes.data(), bytes.size())
                            : ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        return tagfleet::UnavailableError(std::string("write: ") + std::strerror(errno) +
                                          Refusal());
      bytes.remove_prefix(static_cast<size_t>(n));
    }
    return Status::Ok();
  }

 private:
  // The agent says why when it refuses a client.
  std::string Refusal() {
    char buf[256];
    const ssize_t n = fd_ > STDERR_FILENO ? ::recv(fd_, buf, sizeof(buf) - 1, MSG_DONTWAIT) : -1;
    if (n <= 0) return "";
    buf[n] = 0;
    std::string text(buf);
    while (!text.empty() && text.back() == '\n') text.pop_back();
    return " (agent: " + text + ")";
  }

  int fd_ = -1;
};

struct Line {
  double stamp_s;
  bool inquiry;
  std::string text;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "tagfleet-stream-robot-example: replays one robot of a dataset folder as the live stream "
      "lines a tagfleet-agent with --source tcp:/unix:/stdin: reads (docs/live-robots.md).\n"
      "Exit status: 0 every line written, 1 failure (dataset, connection), 2 bad usage."};
  std::string dataset_dir, robot = "r1", to = "-";
  double rate = 1.0;
  int bad_lines = 0;
  size_t reconnect_after = 0;
  spdlog::level::level_enum log_level = spdlog::level::info;
  app.add_option("--dataset", dataset_dir, "Dataset folder (docs/dataset-format.md)")->required();
  app.add_option("--robot", robot, "Which robot of the dataset")->capture_default_str();
  app.add_option("--to", to, "tcp:HOST:PORT, unix:PATH or - (stdout)")->capture_default_str();
  app.add_option("--rate", rate,
                 "Stream seconds per wall second: 1 real time, 10 ten times faster, 0 as fast "
                 "as the agent reads")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0e6));
  app.add_option("--bad-lines", bad_lines,
                 "Also write this many deliberately bad lines, spread over the stream")
      ->check(CLI::Range(0, 1000000));
  app.add_option("--reconnect-after", reconnect_after,
                 "Disconnect after this many lines and connect again (0: never)");
  tagfleet::cli::AddLogLevelOption(app, &log_level);
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;

  StatusOr<tagfleet::io::Dataset> dataset = tagfleet::io::ReadDataset(dataset_dir);
  if (!dataset.ok()) {
    std::fprintf(stderr, "stream-robot: %s\n", dataset.status().ToString().c_str());
    return tagfleet::cli::kExitFailure;
  }
  std::vector<Line> lines;
  for (const auto& o : dataset->odometry) {
    if (o.robot == robot) {
      lines.push_back({o.stamp_s, false, tagfleet::io::FormatStreamOdometry(o.stamp_s, o.pose)});
    }
  }
  for (const tagfleet::slam::Inquiry* q : dataset->InquiriesOf(robot)) {
    lines.push_back({q->stamp_s, true,
                     tagfleet::io::FormatStreamInquiry(q->stamp_s, dataset->antenna_names,
                                                       q->fingerprint, dataset->tags)});
  }
  if (lines.empty()) {
    std::fprintf(stderr, "stream-robot: robot \"%s\" has no data in %s\n", robot.c_str(),
                 dataset_dir.c_str());
    return tagfleet::cli::kExitFailure;
  }
  // Stamp order; at equal stamps odometry first, as a robot that reads its wheels before its
  // reader reports would write them.
  std::stable_sort(lines.begin(), lines.end(), [](const Line& a, const Line& b) {
    return a.stamp_s != b.stamp_s ? a.stamp_s < b.stamp_s : (!a.inquiry && b.inquiry);
  });
  const size_t bad_every = bad_lines > 0 ? std::max<size_t>(1, lines.size() / (bad_lines + 1)) : 0;
  const char* kBad[] = {
      "{\"type\":\"odometry\",\"t\":",  // cut short
      "{\"type\":\"inquiry\",\"t\":1,\"reads\":{\"no_such_antenna\":{}}}",
      "{\"type\":\"teleport\",\"t\":1}",
      "not json at all",
  };

  StatusOr<Sink> sink = Sink::Open(to);
  if (!sink.ok()) {
    std::fprintf(stderr, "stream-robot: %s\n", sink.status().message().c_str());
    return sink.status().code() == tagfleet::StatusCode::kInvalidArgument
               ? tagfleet::cli::kExitUsage
               : tagfleet::cli::kExitFailure;
  }
  const auto start = std::chrono::steady_clock::now();
  const double t0 = lines.front().stamp_s;
  size_t written = 0, inquiries = 0, bad_written = 0, reconnects = 0;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (rate > 0.0) {
      std::this_thread::sleep_until(
          start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                      std::chrono::duration<double>((lines[i].stamp_s - t0) / rate)));
    }
    std::string out;
    if (bad_every > 0 && bad_written < static_cast<size_t>(bad_lines) && i > 0 &&
        i % bad_every == 0) {
      out += std::string(kBad[bad_written % std::size(kBad)]) + "\n";
      ++bad_written;
    }
    out += lines[i].text;
    if (Status s = sink->Write(out); !s.ok()) {
      std::fprintf(stderr, "stream-robot: after %zu line(s): %s\n", written, s.message().c_str());
      return tagfleet::cli::kExitFailure;
    }
    ++written;
    inquiries += lines[i].inquiry;
    if (reconnect_after > 0 && written == reconnect_after && to != "-") {
      *sink = Sink();  // closes
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      StatusOr<Sink> again = Sink::Open(to);
      if (!again.ok()) {
        std::fprintf(stderr, "stream-robot: reconnecting: %s\n", again.status().message().c_str());
        return tagfleet::cli::kExitFailure;
      }
      *sink = std::move(*again);
      ++reconnects;
    }
  }
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr,
               "stream-robot: wrote %zu line(s) of robot %s (%zu odometry, %zu inquiries) and "
               "%zu bad line(s) in %.1f s, %zu reconnect(s)\n",
               written, robot.c_str(), written - inquiries, inquiries, bad_written, elapsed_s,
               reconnects);
  return tagfleet::cli::kExitOk;
}
