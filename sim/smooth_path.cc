#include "sim/smooth_path.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "slam/core/pose2.h"

namespace tagfleet::sim {

SmoothPath::Sample SmoothPath::Evaluate(const Piece& piece, double u) {
  Sample out;
  const double h0 = piece.heading_rad;
  const double k = piece.curvature_per_m;
  out.heading_rad = slam::WrapAngle(h0 + k * u);
  out.curvature_per_m = k;
  if (std::abs(k) < 1e-12) {
    out.position_m = piece.start_m + u * Eigen::Vector2d(std::cos(h0), std::sin(h0));
  } else {
    out.position_m = piece.start_m + Eigen::Vector2d(std::sin(h0 + k * u) - std::sin(h0),
                                                     std::cos(h0) - std::cos(h0 + k * u)) /
                                         k;
  }
  return out;
}

SmoothPath SmoothPath::FromPolyline(const std::vector<Eigen::Vector2d>& input,
                                    double fillet_radius_m) {
  SmoothPath path;
  std::vector<Eigen::Vector2d> pts;
  for (const auto& p : input) {
    if (pts.empty() || (p - pts.back()).norm() > 1e-9) pts.push_back(p);
  }
  if (pts.size() < 2) {
    Piece piece;
    if (!pts.empty()) piece.start_m = pts[0];
    path.pieces_.push_back(piece);
    path.piece_start_s_m_.push_back(0.0);
    path.point_s_m_.assign(pts.size(), 0.0);
    return path;
  }
  const size_t n = pts.size() - 1;  // segments
  std::vector<Eigen::Vector2d> dir(n);
  std::vector<double> len(n), heading(n);
  for (size_t i = 0; i < n; ++i) {
    len[i] = (pts[i + 1] - pts[i]).norm();
    dir[i] = (pts[i + 1] - pts[i]) / len[i];
    heading[i] = std::atan2(dir[i].y(), dir[i].x());
  }
  // Tangent length, radius and signed turn at each point (zero at the ends).
  std::vector<double> tangent(n + 1, 0.0), radius(n + 1, 0.0), turn(n + 1, 0.0);
  for (size_t i = 1; i < n; ++i) {
    turn[i] = slam::WrapAngle(heading[i] - heading[i - 1]);
    const double a = std::abs(turn[i]);
    assert(a < M_PI - 1e-3 && "SmoothPath cannot reverse at a corner");
    if (a < 1e-9) continue;
    const double t =
        std::min(fillet_radius_m * std::tan(0.5 * a), 0.5 * std::min(len[i - 1], len[i]));
    tangent[i] = t;
    radius[i] = t / std::tan(0.5 * a);
  }
  double s = 0.0;
  path.point_s_m_.assign(n + 1, 0.0);
  auto add = [&](const Piece& piece) {
    if (piece.length_m <= 0.0) return;
    path.pieces_.push_back(piece);
    path.piece_start_s_m_.push_back(s);
    s += piece.length_m;
  };
  for (size_t i = 0; i < n; ++i) {
    Piece line;
    line.start_m = pts[i] + tangent[i] * dir[i];
    line.heading_rad = heading[i];
    line.length_m = std::max(0.0, len[i] - tangent[i] - tangent[i + 1]);
    add(line);
    if (i + 1 < n && tangent[i + 1] > 0.0) {
      Piece arc;
      arc.start_m = pts[i + 1] - tangent[i + 1] * dir[i];
      arc.heading_rad = heading[i];
      arc.curvature_per_m = (turn[i + 1] > 0 ? 1.0 : -1.0) / radius[i + 1];
      arc.length_m = radius[i + 1] * std::abs(turn[i + 1]);
      path.point_s_m_[i + 1] = s + 0.5 * arc.length_m;
      add(arc);
    } else {
      path.point_s_m_[i + 1] = s;
    }
  }
  path.length_m_ = s;
  if (path.pieces_.empty()) {
    Piece piece;
    piece.start_m = pts[0];
    piece.heading_rad = heading[0];
    path.pieces_.push_back(piece);
    path.piece_start_s_m_.push_back(0.0);
  }
  return path;
}

SmoothPath::Sample SmoothPath::At(double s_m) const {
  const double s = std::clamp(s_m, 0.0, length_m_);
  const auto it = std::upper_bound(piece_start_s_m_.begin(), piece_start_s_m_.end(), s);
  const size_t i =
      it == piece_start_s_m_.begin() ? 0 : static_cast<size_t>(it - piece_start_s_m_.begin()) - 1;
  return Evaluate(pieces_[i], std::min(s - piece_start_s_m_[i], pieces_[i].length_m));
}

}  // namespace tagfleet::sim
