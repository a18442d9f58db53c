#include "agents/robot/live_source.h"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "agents/robot/source_spec.h"

namespace tagfleet::agent {
namespace {

LiveSourceOptions Options() {
  LiveSourceOptions o;
  o.robot = "r1";
  o.antenna_names = {"left", "right"};
  o.max_skew_s = 1.0;
  return o;
}

std::string Odo(double t) {
  return "{\"type\":\"odometry\",\"t\":" + std::to_string(t) + ",\"x\":" + std::to_string(t) +
         ",\"y\":0,\"theta\":0}";
}
std::string Inq(double t, const std::string& antenna = "left") {
  return "{\"type\":\"inquiry\",\"t\":" + std::to_string(t) + ",\"reads\":{\"" + antenna +
         "\":{\"E20000000000000000000001\":2}}}";
}

// (is_inquiry, stamp) of everything the source released, in order.
std::vector<std::pair<bool, double>> Drain(LiveSource& source) {
  std::vector<std::pair<bool, double>> out;
  while (const AgentEvent* ev = source.Peek()) {
    out.emplace_back(ev->is_inquiry(), ev->stamp_s());
    source.Pop();
  }
  return out;
}

TEST(LiveSourceTest, ReleasesEachInquiryAfterTheOdometryThatCoversIt) {
  LiveSource source(nullptr, Options());
  source.HandleLine(Odo(1.0));
  source.HandleLine(Inq(1.2));  // waits for odometry at or after 1.2
  source.HandleLine(Inq(1.4));
  EXPECT_EQ(Drain(source), (std::vector<std::pair<bool, double>>{{false, 1.0}}));
  source.HandleLine(Odo(1.3));  // covers 1.2 only
  source.HandleLine(Odo(1.5));  // covers 1.4
  source.HandleLine(Inq(1.5));  // covered at once by the odometry at the same stamp
  EXPECT_EQ(Drain(source), (std::vector<std::pair<bool, double>>{
                               {false, 1.3}, {true, 1.2}, {false, 1.5}, {true, 1.4}, {true, 1.5}}));
  EXPECT_EQ(source.total_odometry(), 3u);
  EXPECT_EQ(source.total_inquiries(), 3u);
  EXPECT_EQ(source.counters().bad_lines, 0u);
  EXPECT_EQ(source.counters().lines, 6u);
}

TEST(LiveSourceTest, CountsAndSkipsBadLines) {
  LiveSource source(nullptr, Options());
  source.HandleLine("# a comment");
  source.HandleLine("   ");
  source.HandleLine(Inq(0.5));  // before any odometry
  source.HandleLine(Odo(1.0));
  source.HandleLine(Odo(0.9));         // odometry backwards
  source.HandleLine(Inq(1.0, "top"));  // unknown antenna
  source.HandleLine("{\"type\":");     // syntax
  source.HandleLine(Inq(1.0));
  source.HandleLine(Inq(1.0));         // inquiry stamp repeats
  source.HandleLine(Odo(2.0) + "\r");  // CRLF is fine
  EXPECT_EQ(source.counters().lines, 8u);
  EXPECT_EQ(source.counters().bad_lines, 5u);
  EXPECT_EQ(Drain(source),
            (std::vector<std::pair<bool, double>>{{false, 1.0}, {true, 1.0}, {false, 2.0}}));
  // The dictionary holds the EPC the inquiry named.
  EXPECT_EQ(source.dictionary().size(), 1u);
}

TEST(LiveSourceTest, SkewedInquiriesAreCountedAndDropped) {
  LiveSource source(nullptr, Options());
  source.HandleLine(Odo(1.0));
  source.HandleLine(Odo(10.0));
  source.HandleLine(Inq(5.0));   // 5 s behind the odometry clock
  source.HandleLine(Inq(12.5));  // 2.5 s ahead
  source.HandleLine(Inq(10.5));  // within 1 s: waits for its odometry
  source.HandleLine(Odo(11.0));
  EXPECT_EQ(source.counters().skewed, 2u);
  EXPECT_EQ(source.counters().bad_lines, 0u);
  EXPECT_EQ(Drain(source), (std::vector<std::pair<bool, double>>{
                               {false, 1.0}, {false, 10.0}, {false, 11.0}, {true, 10.5}}));
}

TEST(LiveSourceTest, EndDropsUncoveredInquiries) {
  LiveSource source(nullptr, Options());
  source.HandleLine(Odo(1.0));
  source.HandleLine(Inq(1.5));
  source.Finish();
  EXPECT_EQ(source.counters().uncovered, 1u);
  EXPECT_EQ(Drain(source).size(), 1u);
  EXPECT_TRUE(source.ended());
}

// Over a real socket: one client at a time, a second refused with a message; a client that
// reconnects continues; an incomplete line at a disconnect is a bad line; reading pauses when
// the agent does not take events (backpressure).
TEST(LiveSourceTest, TcpClientsReconnectsRefusalAndBackpressure) {
  auto spec = ParseSourceSpec("tcp:127.0.0.1:0");
  ASSERT_TRUE(spec.ok());
  LiveSourceOptions options = Options();
  options.max_queued = 4;
  auto opened = OpenSource(*spec, "r1", options);
  ASSERT_TRUE(opened.ok()) << opened.status().ToString();
  auto* source = dynamic_cast<LiveSource*>(opened->get());
  ASSERT_NE(source, nullptr);
  const uint16_t port = source->channel()->bound_port();
  ASSERT_GT(port, 0);

  auto connect = [port] {
    const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(port);
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    return fd;
  };
  auto poll_until = [&](auto done) {
    for (int i = 0; i < 200 && !done(); ++i) {
      source->Poll();
      if (!done()) usleep(5000);
    }
  };
  const int first = connect();
  std::string text;
  for (int i = 1; i <= 10; ++i) text += Odo(i) + "\n";
  ASSERT_EQ(::write(first, text.data(), text.size()), static_cast<ssize_t>(text.size()));
  poll_until([&] { return source->counters().connections == 1 && source->Peek() != nullptr; });
  const int second = connect();
  poll_until([&] { return source->channel()->refused_clients() == 1; });
  char reply[200] = {};
  ASSERT_GT(::read(second, reply, sizeof(reply) - 1), 0);
  EXPECT_NE(std::string(reply).find("one at a time"), std::string::npos);
  ::close(second);

  // Four events queued and not taken: reading stopped.
  poll_until([&] { return source->counters().backpressure_pauses > 0; });
  EXPECT_EQ(source->counters().backpressure_pauses, 1u);
  size_t taken = 0;
  poll_until([&] {
    while (source->Peek() != nullptr) {
      source->Pop();
      ++taken;
    }
    return taken == 10;
  });
  EXPECT_EQ(taken, 10u);

  const std::string partial = Odo(11) + "\n{\"type\":\"odo";
  ASSERT_EQ(::write(first, partial.data(), partial.size()), static_cast<ssize_t>(partial.size()));
  ::close(first);
  poll_until([&] { return source->counters().disconnects == 1; });
  EXPECT_EQ(source->counters().bad_lines, 1u);  // the cut-off line

  const int again = connect();
  const std::string more = Odo(12) + "\n" + Odo(11.5) + "\n";  // 11.5 goes backwards
  ASSERT_EQ(::write(again, more.data(), more.size()), static_cast<ssize_t>(more.size()));
  poll_until([&] { return source->counters().lines == 14; });
  EXPECT_EQ(source->counters().connections, 2u);
  EXPECT_EQ(source->counters().bad_lines, 2u);
  EXPECT_EQ(source->total_odometry(), 12u);
  EXPECT_FALSE(source->ended());  // a socket source never ends
  ::close(again);
}

TEST(LiveSourceTest, UnixSocketReplacesAStaleSocketFile) {
  const std::string path = "/tmp/tagfleet-live-test-" + std::to_string(::getpid()) + ".sock";
  auto spec = ParseSourceSpec("unix:" + path);
  ASSERT_TRUE(spec.ok());
  for (int round = 0; round < 2; ++round) {  // the second finds the first one's file gone
    auto opened = OpenSource(*spec, "r1", Options());
    ASSERT_TRUE(opened.ok()) << opened.status().ToString();
    auto* source = dynamic_cast<LiveSource*>(opened->get());
    // While it listens, a second agent on the same path is refused.
    EXPECT_EQ(OpenSource(*spec, "r1", Options()).status().code(), StatusCode::kFailedPrecondition);
    const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::snprintf(addr.sun_path, sizeof(addr.sun_path), "%s", path.c_str());
    ASSERT_EQ(::connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    const std::string text = Odo(1) + "\n" + Inq(1) + "\n";
    ASSERT_EQ(::write(fd, text.data(), text.size()), static_cast<ssize_t>(text.size()));
    for (int i = 0; i < 200 && source->total_inquiries() < 1; ++i) {
      source->Poll();
      usleep(2000);
    }
    EXPECT_EQ(source->total_odometry(), 1u);
    EXPECT_EQ(source->total_inquiries(), 1u);
    ::close(fd);
  }
  // A regular file is never replaced.
  { std::ofstream(path) << "keep"; }
  EXPECT_EQ(OpenSource(*spec, "r1", Options()).status().code(), StatusCode::kFailedPrecondition);
  ::unlink(path.c_str());
}

TEST(LiveSourceTest, ResumesAfterTheSpooledStamps) {
  LiveSource source(nullptr, Options());
  source.ResumeAfter(5.0, 4.5);
  source.HandleLine(Odo(4.0));  // the client resends from further back: skipped, not bad
  source.HandleLine(Inq(4.5));
  source.HandleLine(Inq(4.8));  // new, covered by the spooled odometry at 5.0
  source.HandleLine(Odo(5.5));
  EXPECT_EQ(source.counters().resent, 2u);
  EXPECT_EQ(source.counters().bad_lines, 0u);
  EXPECT_EQ(Drain(source), (std::vector<std::pair<bool, double>>{{true, 4.8}, {false, 5.5}}));
  source.HandleLine(Odo(5.2));  // once newer lines came, going back is a bad line
  EXPECT_EQ(source.counters().bad_lines, 1u);
}

}  // namespace
}  // namespace tagfleet::agent
