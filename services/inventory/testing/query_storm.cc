// tagfleet-query-storm: one client that floods an inventory service with requests, as fast as
// its writer takes them and without waiting for answers, for --duration-s; reads (and counts)
// whatever replies come back. A misbehaving client for the multi-process tests: the service must
// go on answering everybody else.
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <sstream>
#include <string>
#include <thread>

#include "common/cli.h"
#include "transport/messages.h"
#include "transport/participant.h"
#include "transport/publisher.h"
#include "transport/subscriber.h"

int main(int argc, char** argv) {
  using namespace tagfleet;
  CLI::App app{
      "tagfleet-query-storm: floods an inventory service with box queries from one client for "
      "--duration-s, without waiting for answers; prints 'storm: N requests sent, M replies (ok "
      "K, busy B)' at the end.\nExit status: 0 done, 1 DDS failure, 2 bad usage."};
  std::string partition;
  int domain = -1;
  double duration_s = 5.0;
  std::string box_text = "-100,-100,100,100";
  std::string client_id = "storm";
  app.add_option("--partition", partition, "DDS partition of the service's requests and replies");
  app.add_option("--domain", domain, "DDS domain id (default: Cyclone's default domain)")
      ->check(CLI::Range(0, 230));
  app.add_option("--duration-s", duration_s, "How long to flood")
      ->check(CLI::Range(0.1, 3600.0))
      ->capture_default_str();
  app.add_option("--box", box_text, "X0,Y0,X1,Y1 of every query")->capture_default_str();
  app.add_option("--client-id", client_id, "Client id of every request")->capture_default_str();
  if (const auto exit_code = tagfleet::cli::Parse(app, argc, argv)) return *exit_code;
  double box[4];
  {
    std::stringstream ss(box_text);
    char comma = ',';
    if (!(ss >> box[0] >> comma >> box[1] >> comma >> box[2] >> comma >> box[3]) || !ss.eof()) {
      std::fprintf(stderr, "tagfleet-query-storm: --box %s: expected X0,Y0,X1,Y1\n",
                   box_text.c_str());
      return 2;
    }
  }

  auto participant = transport::Participant::Create(transport::Domain::FromFlag(domain));
  if (!participant.ok()) {
    std::fprintf(stderr, "tagfleet-query-storm: %s\n", participant.status().ToString().c_str());
    return 1;
  }
  transport::PublisherOptions po;
  po.partition = partition;
  transport::SubscriberOptions so;
  so.partition = partition;
  so.only_client_id = client_id;
  auto requests = transport::Publisher<transport::InventoryRequestMsg>::Create(*participant, po);
  auto replies = transport::Subscriber<transport::InventoryReplyMsg>::Create(*participant, so);
  if (!requests.ok() || !replies.ok()) {
    std::fprintf(stderr, "tagfleet-query-storm: %s\n",
                 (!requests.ok() ? requests.status() : replies.status()).ToString().c_str());
    return 1;
  }
  if (!requests->WaitForSubscribers(1, std::chrono::seconds(10)).ok()) {
    std::fprintf(stderr, "tagfleet-query-storm: no inventory service on partition '%s'\n",
                 partition.c_str());
    return 1;
  }
  uint64_t sent = 0, received = 0, ok = 0, busy = 0;
  auto drain = [&] {
    auto got = replies->Take(1024);
    if (!got.ok()) return;
    for (const transport::InventoryReplyMsg& r : *got) {
      ++received;
      ok += r.status == transport::ReplyStatus::kOk;
      busy += r.status == transport::ReplyStatus::kUnavailable;
    }
  };
  const auto end = std::chrono::steady_clock::now() +
                   std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                       std::chrono::duration<double>(duration_s));
  while (std::chrono::steady_clock::now() < end) {
    transport::InventoryRequestMsg q;
    q.client_id = client_id;
    q.request_id = ++sent;
    q.kind = transport::QueryKind::kBox;
    q.x0_m = box[0];
    q.y0_m = box[1];
    q.x1_m = box[2];
    q.y1_m = box[3];
    q.limit = 10000;
    if (const Status s = requests->Write(q); !s.ok()) {
      std::fprintf(stderr, "tagfleet-query-storm: request %llu: %s\n",
                   static_cast<unsigned long long>(sent), s.ToString().c_str());
      return 1;
    }
    if (sent % 64 == 0) drain();
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  drain();
  std::printf("storm: %llu requests sent in %.1f s, %llu replies (ok %llu, busy %llu)\n",
              static_cast<unsigned long long>(sent), duration_s,
              static_cast<unsigned long long>(received), static_cast<unsigned long long>(ok),
              static_cast<unsigned long long>(busy));
  return 0;
}
