// tagfleet-bad-publisher: a test tool that writes malformed inquiry and odometry samples
// straight onto the wire (generated IDL types, no Publisher-side checks), for
// tests/fleet_bad_input_test.sh. Test-only, and in transport/ because it needs the generated
// wire types: its whole point is to send what Publisher<Msg> refuses to.
//
// Kinds (each sent --count times):
//   nan_pose         odometry of --robot with x = NaN                    -> non_finite
//   oversized_list   inquiry of --robot with --oversized-reads reads     -> oversized_list
//                    on one antenna (above the receiver's limit, within the wire bound)
//   bad_robot_id     odometry and inquiry of robot "bad robot!"          -> bad_id
//   unknown_antenna  inquiry of --robot from antenna "roof"              -> unknown_antenna
//   malformed_epc    inquiry of --robot with EPC "NOT-AN-EPC"            -> malformed_epc
//   bad_count        inquiry of --robot with a detection count of 0      -> bad_count
//   seq_backwards    valid odometry of --seq-robot: seqs 10, 11, ... (count of them), then
//                    9, 8, ... going back (the mapper must hold or drop these without harm to
//                    anyone else)
//   valid            valid odometry and inquiries of --robot, seqs 1, 2, ... (with --bind-to:
//                    well-formed samples that name another robot than the writer's ->
//                    robot_mismatch)
//   fresh_epcs       valid inquiries of --robot, seqs 1, 2, ..., each with --fresh-epcs EPCs
//                    no sample has carried before (a flood of new tags -> over_limit beyond
//                    the mapper's --new-tags-burst)
//   heartbeat        a valid heartbeat of the agent of --robot (AgentNodeName), state RUNNING
//                    (with --bind-to: from another robot's partition -> robot_mismatch at
//                    every status reader)
//
// The writers of a robot's samples and heartbeats are in that robot's partition
// (transport/robot_partition.h), as an agent's are, unless --bind-to R puts every writer in robot
// R's: a robot writing as another one. Exit status: 0 all written, 1 a DDS failure or a refused
// write, 3 a writer was refused by DDS Security (its permissions do not grant that robot's
// partition).
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "common/cli.h"
#include "tagfleet.h"
#include "transport/participant.h"
#include "transport/robot_partition.h"
#include "transport/topics.h"
#include "transport/typed_writer.h"

namespace {

using tagfleet::Status;
using tagfleet::transport::Participant;
using tagfleet::transport::TypedWriter;

template <size_t N>
void SetString(char (&field)[N], const std::string& text) {
  std::snprintf(field, N, "%s", text.c_str());
}

// One robot partition's writers.
struct Writers {
  TypedWriter<tagfleet_wire_Inquiry> inquiries;
  TypedWriter<tagfleet_wire_Odometry> odometry;
};

struct Sender {
  const Participant& participant;
  std::string partition;
  std::string bind_to;  // empty: each robot's own partition
  std::chrono::milliseconds wait_readers;
  std::map<std::string, Writers> writers;  // by robot partition
  std::map<std::string, TypedWriter<tagfleet_wire_NodeStatus>> status_writers;  // the same
  std::map<std::string, int> sent;
  std::map<std::string, int> refused;
  Status failure;  // the first writer that could not be created or matched

  // The writers for samples of `robot`, created (and matched to a reader) on first use.
  Writers* For(const std::string& robot) {
    namespace tt = tagfleet::transport;
    const std::string name = tt::RobotPartition(partition, bind_to.empty() ? robot : bind_to);
    if (auto it = writers.find(name); it != writers.end()) return &it->second;
    auto inquiries = TypedWriter<tagfleet_wire_Inquiry>::Create(
        participant, tagfleet_wire_Inquiry_desc, tt::kInquiryTopic, tt::InquiryQos(), name);
    if (!inquiries.ok()) return Fail(inquiries.status());
    auto odometry = TypedWriter<tagfleet_wire_Odometry>::Create(
        participant, tagfleet_wire_Odometry_desc, tt::kOdometryTopic, tt::OdometryQos(), name);
    if (!odometry.ok()) return Fail(odometry.status());
    if (Status s = inquiries->WaitForReaders(1, wait_readers); !s.ok()) return Fail(s);
    if (Status s = odometry->WaitForReaders(1, wait_readers); !s.ok()) return Fail(s);
    return &writers.emplace(name, Writers{std::move(*inquiries), std::move(*odometry)})
                .first->second;
  }
  void Heartbeat(const std::string& kind, const std::string& robot) {
    namespace tt = tagfleet::transport;
    const std::string name = tt::RobotPartition(partition, bind_to.empty() ? robot : bind_to);
    auto it = status_writers.find(name);
    if (it == status_writers.end()) {
      auto w = TypedWriter<tagfleet_wire_NodeStatus>::Create(
          participant, tagfleet_wire_NodeStatus_desc, tt::kStatusTopic, tt::StatusQos(), name);
      if (!w.ok()) {
        Fail(w.status());
        return;
      }
      if (Status s = w->WaitForReaders(1, wait_readers); !s.ok()) {
        Fail(s);
        return;
      }
      it = status_writers.emplace(name, std::move(*w)).first;
    }
    tagfleet_wire_NodeStatus s{};
    SetString(s.node, tt::AgentNodeName(robot));
    s.kind = tagfleet_wire_NODE_AGENT;
    s.state = tagfleet_wire_STATE_RUNNING;
    s.stamp_s =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    SetString(s.detail, "written by tagfleet-bad-publisher");
    Count(kind, Retried([&] { return it->second.Write(s); }));
  }

  Writers* Fail(const Status& s) {
    if (failure.ok()) failure = s;
    spdlog::error("writers: {}", s.ToString());
    return nullptr;
  }

  // A reliable writer blocks while a reader's history is full and gives up after its blocking
  // time: flow control, not a refusal, when the reader is only slow (a loaded machine).
  template <typename WriteFn>
  static Status Retried(const WriteFn& write) {
    Status s = write();
    for (int i = 0; i < 100 && s.code() == tagfleet::StatusCode::kUnavailable; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      s = write();
    }
    return s;
  }

  void Count(const std::string& kind, const Status& s) {
    if (s.ok()) {
      ++sent[kind];
    } else {
      ++refused[kind];
      spdlog::warn("{}: write refused: {}", kind, s.ToString());
    }
  }

  void Odometry(const std::string& kind, const std::string& robot, uint64_t seq, double stamp,
                double x) {
    tagfleet_wire_Odometry s{};
    SetString(s.robot, robot);
    s.seq = seq;
    s.stamp_s = stamp;
    s.x_m = x;
    Writers* w = For(robot);
    if (w == nullptr) return;
    Count(kind, Retried([&] { return w->odometry.Write(s); }));
  }

  // One inquiry with antennas `names`, each with `reads` (epc, count) entries.
  void Inquiry(const std::string& kind, const std::string& robot, uint64_t seq, double stamp,
               const std::vector<std::string>& names,
               const std::vector<std::pair<std::string, uint32_t>>& reads) {
    std::vector<tagfleet_wire_TagRead> wire_reads(reads.size());
    for (size_t i = 0; i < reads.size(); ++i) {
      SetString(wire_reads[i].epc, reads[i].first);
      wire_reads[i].count = reads[i].second;
    }
    std::vector<tagfleet_wire_AntennaReads> antennas(names.size());
    for (size_t a = 0; a < names.size(); ++a) {
      SetString(antennas[a].name, names[a]);
      const auto n = static_cast<uint32_t>(wire_reads.size());
      antennas[a].reads = {n, n, wire_reads.data(), false};
    }
    tagfleet_wire_Inquiry s{};
    SetString(s.robot, robot);
    s.seq = seq;
    s.stamp_s = stamp;
    const auto n = static_cast<uint32_t>(antennas.size());
    s.antennas = {n, n, antennas.data(), false};
    Writers* w = For(robot);
    if (w == nullptr) return;
    Count(kind, Retried([&] { return w->inquiries.Write(s); }));
  }
};

std::string Epc(uint32_t i) {
  char text[25];
  std::snprintf(text, sizeof text, "E2000000%016X", i);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Writes malformed inquiry/odometry samples (and forged heartbeats) for tests."};
  const std::vector<std::string> all_kinds = {
      "nan_pose",  "oversized_list", "bad_robot_id", "unknown_antenna", "malformed_epc",
      "bad_count", "seq_backwards",  "valid",        "fresh_epcs",      "heartbeat"};
  // "valid", "fresh_epcs" and "heartbeat" only when asked for: the bad-input test sends garbage.
  std::vector<std::string> kinds(all_kinds.begin(), all_kinds.end() - 3);
  std::string robot = "r1", seq_robot = "backwards1", partition, bind_to;
  int count = 3, domain = -1;
  uint32_t oversized_reads = tagfleet_wire_MAX_READS_PER_ANTENNA;
  uint32_t fresh_epcs = 100;
  double wait_readers_s = 20.0;
  // Checked while parsing, so that an unknown kind is a usage error before any DDS entity exists.
  app.add_option("--kinds", kinds, "Comma-separated kinds")
      ->delimiter(',')
      ->check(CLI::IsMember(all_kinds))
      ->capture_default_str();
  app.add_option("--robot", robot, "Robot id on the samples validation rejects")
      ->capture_default_str();
  app.add_option("--seq-robot", seq_robot, "Robot id of the seq_backwards stream")
      ->capture_default_str();
  app.add_option("--count", count, "Samples per kind")->capture_default_str();
  app.add_option("--oversized-reads", oversized_reads, "Reads in the oversized_list inquiry")
      ->capture_default_str()
      ->check(CLI::Range(1u, static_cast<uint32_t>(tagfleet_wire_MAX_READS_PER_ANTENNA)));
  app.add_option("--fresh-epcs", fresh_epcs, "New EPCs in each fresh_epcs inquiry")
      ->capture_default_str()
      ->check(CLI::Range(1u, static_cast<uint32_t>(tagfleet_wire_MAX_READS_PER_ANTENNA)));
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default)");
  app.add_option("--partition", partition, "DDS partition");
  app.add_option("--bind-to", bind_to,
                 "Write every sample from robot R's partition (default: each sample's robot's)");
  app.add_option("--wait-readers-s", wait_readers_s, "Wait this long for the mapper's readers")
      ->capture_default_str();
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;
  spdlog::set_pattern("[%H:%M:%S.%e] [bad-publisher] [%^%l%$] %v");

  auto participant = Participant::Create(tagfleet::transport::Domain::FromFlag(domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "bad-publisher: %s\n", participant.status().ToString().c_str());
    return 1;
  }
  const auto wait = std::chrono::milliseconds(static_cast<int64_t>(wait_readers_s * 1000));
  Sender out{*participant, partition, bind_to, wait, {}, {}, {}, {}, tagfleet::Status::Ok()};

  // Seqs far above anything the good robot sends, so that nothing here could be mistaken for
  // one of its messages even if a check were missing.
  uint64_t seq = 1000000;
  for (const std::string& kind : kinds) {
    if (kind == "heartbeat") {
      // One instance (the node), keep-last 1: one heartbeat is what a reader can see.
      out.Heartbeat(kind, robot);
      continue;
    }
    if (kind == "seq_backwards") {
      // count forwards from 10, then below the first: the receiver sees seq going backwards.
      for (int k = 0; k < count; ++k) out.Odometry(kind, seq_robot, 10 + k, 1.0 + k, 0.0);
      for (int k = 1; k <= count; ++k) out.Odometry(kind, seq_robot, 10 - k, 1.0 + count + k, 0.0);
      continue;
    }
    for (int i = 0; i < count; ++i) {
      const double stamp = 1.0 + i;
      if (kind == "nan_pose") {
        out.Odometry(kind, robot, ++seq, stamp, std::nan(""));
      } else if (kind == "oversized_list") {
        std::vector<std::pair<std::string, uint32_t>> reads;
        for (uint32_t r = 0; r < oversized_reads; ++r) reads.push_back({Epc(r), 1});
        out.Inquiry(kind, robot, ++seq, stamp, {"left"}, reads);
      } else if (kind == "bad_robot_id") {
        out.Odometry(kind, "bad robot!", ++seq, stamp, 0.0);
        out.Inquiry(kind, "bad robot!", ++seq, stamp, {"left"}, {{Epc(1), 1}});
      } else if (kind == "unknown_antenna") {
        out.Inquiry(kind, robot, ++seq, stamp, {"roof"}, {{Epc(1), 1}});
      } else if (kind == "malformed_epc") {
        out.Inquiry(kind, robot, ++seq, stamp, {"left"}, {{"NOT-AN-EPC", 1}});
      } else if (kind == "bad_count") {
        out.Inquiry(kind, robot, ++seq, stamp, {"left"}, {{Epc(1), 0}});
      } else if (kind == "valid") {
        // The robot's own seqs from 1, so that a mapper that takes them applies them.
        out.Odometry(kind, robot, static_cast<uint64_t>(2 * i + 1), stamp, 0.0);
        out.Inquiry(kind, robot, static_cast<uint64_t>(2 * i + 2), stamp, {"left"}, {{Epc(1), 1}});
      } else if (kind == "fresh_epcs") {
        // Numbers from 2^28 on: above any the other kinds use.
        std::vector<std::pair<std::string, uint32_t>> reads;
        for (uint32_t r = 0; r < fresh_epcs; ++r)
          reads.push_back({Epc((1u << 28) + static_cast<uint32_t>(i) * fresh_epcs + r), 1});
        out.Inquiry(kind, robot, static_cast<uint64_t>(i + 1), stamp, {"left"}, reads);
      } else {
        std::fprintf(stderr, "bad-publisher: unknown kind \"%s\"\n", kind.c_str());
        return tagfleet::cli::kExitUsage;  // Not reached: --kinds is checked while parsing.
      }
    }
  }
  // Give reliable delivery time to finish before the writers go.
  std::this_thread::sleep_for(std::chrono::seconds(1));
  std::printf("{");
  bool first = true;
  for (const auto& [kind, n] : out.sent) {
    std::printf("%s\"%s\": %d", first ? "" : ", ", kind.c_str(), n);
    first = false;
  }
  std::printf("}\n");
  for (const auto& [kind, n] : out.refused) {
    std::fprintf(stderr, "bad-publisher: %d %s sample(s) refused by the local writer\n", n,
                 kind.c_str());
  }
  if (!out.failure.ok()) {
    std::fprintf(stderr, "bad-publisher: %s\n", out.failure.ToString().c_str());
    const bool refused = out.failure.message().find("Not Allowed By Security") != std::string::npos;
    return refused ? 3 : 1;
  }
  return out.refused.empty() ? 0 : 1;
}
