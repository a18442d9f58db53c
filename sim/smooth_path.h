#ifndef TAGFLEET_SIM_SMOOTH_PATH_H_
#define TAGFLEET_SIM_SMOOTH_PATH_H_

#include <Eigen/Core>
#include <vector>

namespace tagfleet::sim {

// A planar curve of straight pieces and circular arcs with continuous heading, parametrised by
// arc length: what a robot that rounds aisle corners smoothly drives along.
class SmoothPath {
 public:
  struct Sample {
    Eigen::Vector2d position_m;
    double heading_rad = 0.0;
    double curvature_per_m = 0.0;
  };

  // Straight segments between consecutive points, with a circular fillet of radius
  // fillet_radius_m at every corner (smaller where a segment is too short for it). Consecutive
  // duplicate points are dropped; the path must not reverse at a corner (split it there).
  static SmoothPath FromPolyline(const std::vector<Eigen::Vector2d>& points,
                                 double fillet_radius_m);

  double length_m() const { return length_m_; }
  // Clamped to [0, length].
  Sample At(double s_m) const;
  // Arc length at which the path passes each (deduplicated) input point; at a corner, the middle
  // of the fillet.
  const std::vector<double>& point_s_m() const { return point_s_m_; }

 private:
  struct Piece {
    Eigen::Vector2d start_m;
    double heading_rad = 0.0;
    double curvature_per_m = 0.0;
    double length_m = 0.0;
  };
  static Sample Evaluate(const Piece& piece, double u_m);

  std::vector<Piece> pieces_;
  std::vector<double> piece_start_s_m_;
  std::vector<double> point_s_m_;
  double length_m_ = 0.0;
};

}  // namespace tagfleet::sim

#endif  // TAGFLEET_SIM_SMOOTH_PATH_H_
