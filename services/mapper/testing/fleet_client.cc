#include "services/mapper/testing/fleet_client.h"

namespace tagfleet::mapper::testing {

StatusOr<std::unique_ptr<FleetClient>> FleetClient::Create(int domain, const std::string& partition,
                                                           const slam::TagDictionary* tags,
                                                           std::vector<std::string> antennas) {
  std::unique_ptr<FleetClient> c(new FleetClient());
  c->antennas_ = std::move(antennas);
  TAGFLEET_ASSIGN_OR_RETURN(auto p,
                            transport::Participant::Create(transport::Domain::FromFlag(domain)));
  c->participant_.emplace(std::move(p));
  c->partition_ = partition;
  c->tags_ = tags;
  transport::SubscriberOptions sub;
  sub.partition = partition;
  TAGFLEET_ASSIGN_OR_RETURN(
      auto acks, transport::Subscriber<transport::AckMsg>::Create(*c->participant_, sub));
  c->acks_.emplace(std::move(acks));
  TAGFLEET_ASSIGN_OR_RETURN(
      auto traj, transport::Subscriber<transport::TrajectoryMsg>::Create(*c->participant_, sub));
  c->trajectory_.emplace(std::move(traj));
  return c;
}

Status FleetClient::WaitForMapper(std::chrono::milliseconds timeout) {
  TAGFLEET_RETURN_IF_ERROR(acks_->WaitForPublishers(1, timeout));
  return trajectory_->WaitForPublishers(1, timeout);
}

StatusOr<FleetClient::RobotWriters*> FleetClient::WritersOf(const std::string& robot) {
  if (auto it = writers_.find(robot); it != writers_.end()) return &it->second;
  transport::PublisherOptions pub;
  pub.partition = partition_;
  pub.robot = robot;
  TAGFLEET_ASSIGN_OR_RETURN(
      auto odometry, transport::Publisher<transport::OdometryMsg>::Create(*participant_, pub));
  pub.dictionary = tags_;
  TAGFLEET_ASSIGN_OR_RETURN(
      auto inquiries, transport::Publisher<transport::InquiryMsg>::Create(*participant_, pub));
  // Volatile topics: what is written before the mapper's readers match would be lost.
  constexpr std::chrono::seconds kMatch{10};
  TAGFLEET_RETURN_IF_ERROR(odometry.WaitForSubscribers(1, kMatch));
  TAGFLEET_RETURN_IF_ERROR(inquiries.WaitForSubscribers(1, kMatch));
  return &writers_.emplace(robot, RobotWriters{std::move(odometry), std::move(inquiries)})
              .first->second;
}

Status FleetClient::Publish(const RobotMessage& m) {
  TAGFLEET_ASSIGN_OR_RETURN(RobotWriters * w, WritersOf(m.robot()));
  for (int attempt = 0;; ++attempt) {
    Status s;
    if (m.is_inquiry()) {
      transport::InquiryMsg msg;
      msg.seq = m.seq;
      msg.antenna_names = antennas_;
      msg.inquiry = std::get<slam::Inquiry>(m.body);
      s = w->inquiries.Write(msg);
    } else {
      const auto& o = std::get<slam::OdometrySample>(m.body);
      s = w->odometry.Write(transport::OdometryMsg{o.robot, m.seq, o.stamp_s, o.pose});
    }
    // A full keep-all reader (a busy mapper) pushes back; wait and retry.
    if (s.code() != StatusCode::kUnavailable || attempt >= 100) return s;
  }
}

void FleetClient::Poll() {
  while (true) {
    auto acks = acks_->Take();
    if (!acks.ok() || acks->empty()) break;
    for (const auto& a : *acks) acked_[a.robot] = Ack{a.incarnation, a.inquiry_watermark};
  }
  while (true) {
    auto traj = trajectory_->Take();
    if (!traj.ok() || traj->empty()) break;
    const auto now = std::chrono::steady_clock::now();
    for (auto& t : *traj) {
      if (keep_log) log_.emplace_back(now, t);
      latest_[t.robot] = std::move(t);
    }
  }
}

std::optional<FleetClient::Ack> FleetClient::ack(const std::string& robot) const {
  auto it = acked_.find(robot);
  if (it == acked_.end()) return std::nullopt;
  return it->second;
}

bool FleetClient::WaitForAck(const std::string& robot, uint64_t watermark, uint64_t incarnation,
                             std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (true) {
    Poll();
    const auto a = ack(robot);
    if (a && a->watermark >= watermark && (incarnation == 0 || a->incarnation == incarnation))
      return true;
    if (std::chrono::steady_clock::now() >= deadline) return false;
    (void)acks_->WaitForData(std::chrono::milliseconds(20));
  }
}

}  // namespace tagfleet::mapper::testing
