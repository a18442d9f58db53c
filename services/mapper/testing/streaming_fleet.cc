#include "services/mapper/testing/streaming_fleet.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace tagfleet::mapper::testing {
namespace {

constexpr double kReadRangeM = 2.5;

// Seeds of independent streams from one seed (splitmix64).
uint64_t Mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

}  // namespace

StreamingFleet::StreamingFleet(const StreamingFleetOptions& o)
    : o_(o), move_rng_(Mix(o.seed * 2 + 1)) {
  o_.aisles = std::max(2, o_.aisles);
  o_.initial_aisles = std::clamp(o_.initial_aisles, 2, o_.aisles);
  dt_ = 1.0 / o_.inquiry_hz;
  steps_ = o_.robots > 0 ? static_cast<size_t>(std::max(0.0, o_.duration_s * o_.inquiry_hz)) : 0;

  // Tags: both shelves of every aisle, and the outer walls of the two cross aisles.
  const double margin = kReadRangeM + 1.0;
  grid_x0_ = AisleX(0) - o_.aisle_pitch_m - margin;
  grid_y0_ = BottomY() - o_.shelf_offset_m - margin;
  grid_w_ = static_cast<size_t>(
      std::ceil(AisleX(o_.aisles - 1) + o_.aisle_pitch_m + margin - grid_x0_) + 1);
  grid_h_ = static_cast<size_t>(std::ceil(TopY() + o_.shelf_offset_m + margin - grid_y0_) + 1);
  cells_.resize(grid_w_ * grid_h_);
  for (int a = 0; a < o_.aisles; ++a) {
    for (double y = 0; y <= o_.aisle_length_m + 1e-9; y += o_.tag_spacing_m) {
      AddTag(AisleX(a) - o_.shelf_offset_m, y);
      AddTag(AisleX(a) + o_.shelf_offset_m, y);
    }
  }
  const double x_end = AisleX(o_.aisles - 1) + o_.aisle_pitch_m / 2;
  for (double x = AisleX(0) - o_.aisle_pitch_m / 2; x <= x_end + 1e-9; x += o_.tag_spacing_m) {
    AddTag(x, BottomY() - o_.shelf_offset_m);
    AddTag(x, TopY() + o_.shelf_offset_m);
  }
  const double moves_per_s = o_.moving_tag_share_per_h * tag_pos_.size() / 3600.0;
  next_move_s_ = moves_per_s > 0 ? std::exponential_distribution<double>(moves_per_s)(move_rng_)
                                 : std::numeric_limits<double>::infinity();

  visited_.assign(o_.aisles, 0);
  UpdateOpenAisles(0.0);
  robots_.resize(std::max(0, o_.robots));
  for (size_t i = 0; i < robots_.size(); ++i) {
    Robot& r = robots_[i];
    r.rng.seed(Mix(o_.seed * 1000003 + i + 17));
    r.aisle = static_cast<int>(i % o_.initial_aisles);
    NewLap(r);
    // Spread the robots over their first laps.
    double lap_m = 0;
    for (size_t k = 0; k + 1 < r.lap.size(); ++k)
      lap_m += std::hypot(r.lap[k + 1].x - r.lap[k].x, r.lap[k + 1].y - r.lap[k].y);
    Advance(r, std::uniform_real_distribution<double>(0.0, lap_m)(r.rng));
    r.truth = PoseOnLap(r);
    names_.push_back(fmt::format("r{}", i + 1));
    start_poses_.push_back(r.truth);
    // Distinct start times keep the global stamp order free of ties between robots.
    if (steps_ > 0) queue_.push({0.0137 * i, false, static_cast<uint32_t>(i)});
  }
}

void StreamingFleet::AddTag(double x, double y) {
  const std::string hex = fmt::format("30340000{:016X}", tag_pos_.size() + 1);
  const slam::TagIndex index = tags_.Intern(*slam::Epc::Parse(hex));
  if (index != tag_pos_.size()) return;  // Cannot happen: serials are unique.
  tag_pos_.push_back({x, y});
  PlaceInCell(index);
}

size_t StreamingFleet::CellOf(double x, double y) const {
  const auto cx = static_cast<size_t>(
      std::clamp(std::floor(x - grid_x0_), 0.0, static_cast<double>(grid_w_ - 1)));
  const auto cy = static_cast<size_t>(
      std::clamp(std::floor(y - grid_y0_), 0.0, static_cast<double>(grid_h_ - 1)));
  return cy * grid_w_ + cx;
}

void StreamingFleet::PlaceInCell(uint32_t tag) {
  cells_[CellOf(tag_pos_[tag].x, tag_pos_[tag].y)].push_back(tag);
}

void StreamingFleet::RemoveFromCell(uint32_t tag) {
  auto& cell = cells_[CellOf(tag_pos_[tag].x, tag_pos_[tag].y)];
  auto it = std::find(cell.begin(), cell.end(), tag);
  if (it != cell.end()) {
    *it = cell.back();
    cell.pop_back();
  }
}

void StreamingFleet::MoveTagsUntil(double stamp_s) {
  if (next_move_s_ > stamp_s) return;
  const double moves_per_s = o_.moving_tag_share_per_h * tag_pos_.size() / 3600.0;
  std::exponential_distribution<double> gap(moves_per_s);
  std::uniform_int_distribution<uint32_t> which(0, static_cast<uint32_t>(tag_pos_.size() - 1));
  std::uniform_int_distribution<int> aisle(0, o_.aisles - 1);
  std::uniform_real_distribution<double> along(0.0, o_.aisle_length_m);
  while (next_move_s_ <= stamp_s) {
    const uint32_t tag = which(move_rng_);
    RemoveFromCell(tag);
    const double side = (move_rng_() & 1) ? 1.0 : -1.0;
    const double x = AisleX(aisle(move_rng_)) + side * o_.shelf_offset_m;
    tag_pos_[tag] = {x, along(move_rng_)};
    PlaceInCell(tag);
    ++tag_moves_;
    next_move_s_ += gap(move_rng_);
  }
}

void StreamingFleet::UpdateOpenAisles(double t_s) {
  if (o_.explore_seconds <= 0 || t_s >= o_.explore_seconds) {
    open_aisles_ = o_.aisles;
    return;
  }
  const int more = static_cast<int>((o_.aisles - o_.initial_aisles) * (t_s / o_.explore_seconds));
  open_aisles_ = std::min(o_.aisles, o_.initial_aisles + more);
}

void StreamingFleet::NewLap(Robot& r) {
  const int n = open_aisles_;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int a;
  if (n < o_.aisles && u(r.rng) < o_.frontier_lap_share) {
    a = n - 1;  // The newest open aisle.
  } else if (u(r.rng) < 0.8) {
    a = std::clamp(r.aisle + std::uniform_int_distribution<int>(-6, 6)(r.rng), 0, n - 1);
  } else {
    a = std::uniform_int_distribution<int>(0, n - 1)(r.rng);
  }
  const int width = std::uniform_int_distribution<int>(1, 3)(r.rng);
  int b = (r.rng() & 1) ? a + width : a - width;
  if (b < 0 || b >= n) b = 2 * a - b;  // The other side.
  b = std::clamp(b, 0, n - 1);
  if (b == a) b = a > 0 ? a - 1 : a + 1;
  const double x_from = AisleX(r.aisle);
  r.lap = {{x_from, BottomY()},
           {AisleX(a), BottomY()},
           {AisleX(a), TopY()},
           {AisleX(b), TopY()},
           {AisleX(b), BottomY()}};
  r.segment = 0;
  r.along_m = 0;
  r.aisle = b;
  visited_[a] = visited_[b] = 1;
}

slam::Pose2 StreamingFleet::PoseOnLap(const Robot& r) const {
  const Point& p = r.lap[r.segment];
  const Point& q = r.lap[r.segment + 1];
  const double len = std::hypot(q.x - p.x, q.y - p.y);
  const double ux = len > 0 ? (q.x - p.x) / len : 1.0, uy = len > 0 ? (q.y - p.y) / len : 0.0;
  return slam::Pose2(p.x + ux * r.along_m, p.y + uy * r.along_m, std::atan2(uy, ux));
}

void StreamingFleet::Advance(Robot& r, double distance_m) {
  r.along_m += distance_m;
  while (true) {
    const Point& p = r.lap[r.segment];
    const Point& q = r.lap[r.segment + 1];
    const double len = std::hypot(q.x - p.x, q.y - p.y);
    if (r.along_m < len) return;
    r.along_m -= len;
    if (++r.segment + 1 >= r.lap.size()) {
      const double rest = r.along_m;
      NewLap(r);
      r.along_m = rest;
    }
  }
}

RobotMessage StreamingFleet::Odometry(uint32_t index) {
  Robot& r = robots_[index];
  const double t = 0.0137 * index + r.step * dt_;
  if (r.step > 0) {
    const slam::Pose2 prev = r.truth;
    Advance(r, o_.speed_mps * dt_);
    r.truth = PoseOnLap(r);
    const slam::Pose2 inc = prev.Between(r.truth);
    const double dist = std::hypot(inc.x_m, inc.y_m);
    std::normal_distribution<double> unit(0.0, 1.0);
    const double scale = 1.0 + o_.odometry_scale_noise * unit(r.rng);
    const double drift = o_.odometry_heading_drift_rad_per_m * dist * (1.0 + 0.5 * unit(r.rng));
    r.odom = r.odom * slam::Pose2(inc.x_m * scale, inc.y_m * scale, inc.theta_rad + drift);
  }
  return {++r.seq, slam::OdometrySample{names_[index], t, r.odom}};
}

RobotMessage StreamingFleet::Inquiry(uint32_t index) {
  Robot& r = robots_[index];
  slam::Inquiry inquiry;
  inquiry.robot = names_[index];
  inquiry.stamp_s = 0.0137 * index + r.step * dt_;
  inquiry.fingerprint.antennas.resize(2);
  const slam::Pose2& p = r.truth;
  const double c = std::cos(p.theta_rad), sn = std::sin(p.theta_rad);
  const size_t lo = CellOf(p.x_m - kReadRangeM, p.y_m - kReadRangeM);
  const size_t hi = CellOf(p.x_m + kReadRangeM, p.y_m + kReadRangeM);
  for (size_t cy = lo / grid_w_; cy <= hi / grid_w_; ++cy) {
    for (size_t cx = lo % grid_w_; cx <= hi % grid_w_; ++cx) {
      for (uint32_t tag : cells_[cy * grid_w_ + cx]) {
        const double dx = tag_pos_[tag].x - p.x_m, dy = tag_pos_[tag].y - p.y_m;
        const double d2 = dx * dx + dy * dy;
        if (d2 > kReadRangeM * kReadRangeM) continue;
        const double lateral = -sn * dx + c * dy;  // > 0: left of the robot.
        const double lambda = 6.0 * std::exp(-d2 / (1.4 * 1.4));
        std::poisson_distribution<int> count(lambda);
        const int n = count(r.rng);
        if (n <= 0) continue;
        inquiry.fingerprint.antennas[lateral > 0 ? 0 : 1].push_back(
            {tag, static_cast<uint32_t>(std::min(n, 1000))});
      }
    }
  }
  for (auto& a : inquiry.fingerprint.antennas) slam::Canonicalize(a);
  return {++r.seq, std::move(inquiry)};
}

std::optional<RobotMessage> StreamingFleet::Next() {
  if (queue_.empty()) return std::nullopt;
  const Event e = queue_.top();
  queue_.pop();
  MoveTagsUntil(e.stamp);
  UpdateOpenAisles(e.stamp);
  ++emitted_;
  if (!e.inquiry) {
    RobotMessage m = Odometry(e.robot);
    queue_.push({e.stamp, true, e.robot});
    return m;
  }
  RobotMessage m = Inquiry(e.robot);
  Robot& r = robots_[e.robot];
  if (++r.step < steps_) queue_.push({0.0137 * e.robot + r.step * dt_, false, e.robot});
  return m;
}

int StreamingFleet::visited_aisles() const {
  return static_cast<int>(std::count(visited_.begin(), visited_.end(), 1));
}

}  // namespace tagfleet::mapper::testing
