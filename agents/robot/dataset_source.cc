#include "agents/robot/dataset_source.h"

#include <algorithm>
#include <charconv>
#include <utility>

#include "sim/simulator.h"

namespace tagfleet::agent {
namespace {

std::string RobotList(const io::Dataset& dataset) {
  std::string list;
  for (const std::string& r : dataset.Robots()) list += (list.empty() ? "" : ", ") + r;
  return list.empty() ? "none" : list;
}

// "r3" -> 3; 0 for anything else.
int SimRobotNumber(const std::string& robot) {
  if (robot.size() < 2 || robot[0] != 'r') return 0;
  int n = 0;
  const auto [end, ec] = std::from_chars(robot.data() + 1, robot.data() + robot.size(), n);
  if (ec != std::errc() || end != robot.data() + robot.size() || n < 1) return 0;
  return n;
}

}  // namespace

StatusOr<std::unique_ptr<DatasetSource>> DatasetSource::Create(io::Dataset dataset,
                                                               const std::string& robot,
                                                               std::string description) {
  std::unique_ptr<DatasetSource> source(new DatasetSource());
  std::vector<const slam::StampedPose*> odometry;
  for (const auto& p : dataset.odometry) {
    if (p.robot == robot) odometry.push_back(&p);
  }
  if (odometry.empty()) {
    return NotFoundError("robot \"" + robot + "\" has no odometry in " + description +
                         " (robots: " + RobotList(dataset) + ")");
  }
  // Per robot the reader sorts by stamp; sort again so that a hand-built dataset works too.
  std::stable_sort(odometry.begin(), odometry.end(),
                   [](const auto* a, const auto* b) { return a->stamp_s < b->stamp_s; });
  const std::vector<const slam::Inquiry*> inquiries = dataset.InquiriesOf(robot);

  std::vector<AgentEvent>& events = source->events_;
  events.reserve(odometry.size() + inquiries.size());
  size_t q = 0;
  for (const slam::StampedPose* p : odometry) {
    events.push_back({p->stamp_s, OdometryEvent{p->stamp_s, p->pose}});
    while (q < inquiries.size() && inquiries[q]->stamp_s <= p->stamp_s) {
      events.push_back({p->stamp_s, InquiryEvent{*inquiries[q]}});
      ++q;
    }
  }
  // Inquiries after the last odometry sample cannot be covered; ReadDataset rejects them, and a
  // hand-built dataset still gets them published, last.
  for (; q < inquiries.size(); ++q) {
    events.push_back({inquiries[q]->stamp_s, InquiryEvent{*inquiries[q]}});
  }
  source->total_odometry_ = odometry.size();
  source->total_inquiries_ = inquiries.size();
  source->description_ = std::move(description);
  // The events hold copies; the rest of the dataset stays for the dictionary and antenna names.
  dataset.odometry.clear();
  dataset.inquiries.clear();
  dataset.ground_truth.clear();
  source->dataset_ = std::move(dataset);
  return source;
}

StatusOr<std::unique_ptr<EventSource>> OpenReplaySource(const std::filesystem::path& dataset_dir,
                                                        const std::string& robot) {
  TAGFLEET_ASSIGN_OR_RETURN(io::Dataset dataset, io::ReadDataset(dataset_dir));
  TAGFLEET_ASSIGN_OR_RETURN(
      std::unique_ptr<DatasetSource> source,
      DatasetSource::Create(std::move(dataset), robot,
                            "replay:" + dataset_dir.string() + " (robot " + robot + ")"));
  return std::unique_ptr<EventSource>(std::move(source));
}

StatusOr<std::unique_ptr<EventSource>> OpenSimSource(const std::string& scenario, uint64_t seed,
                                                     const std::string& robot) {
  const int number = SimRobotNumber(robot);
  if (number == 0) {
    return InvalidArgumentError("simulated robots are named r1, r2, ...; got \"" + robot + "\"");
  }
  sim::SimulationOptions options;
  options.scenario = scenario;
  options.seed = seed;
  // Robot r_k's data do not depend on how many robots are simulated (sim/simulator.h), so
  // simulating r1..r_k is enough and gives the same r_k as the whole fleet.
  options.robots = number;
  if (const Status s = sim::ValidateOptions(options); !s.ok()) return s;
  TAGFLEET_ASSIGN_OR_RETURN(sim::SimulationResult result, sim::Simulate(options));
  TAGFLEET_ASSIGN_OR_RETURN(std::unique_ptr<DatasetSource> source,
                            DatasetSource::Create(std::move(result.dataset), robot,
                                                  "sim:" + scenario + ":" + std::to_string(seed) +
                                                      " (robot " + robot + ")"));
  return std::unique_ptr<EventSource>(std::move(source));
}

}  // namespace tagfleet::agent
