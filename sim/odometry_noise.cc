#include "sim/odometry_noise.h"

#include <cmath>

namespace tagfleet::sim {
namespace {

// Chord of an arc of length ds turning by dtheta, in the frame at its start.
Eigen::Vector2d ArcChord(double ds, double dtheta) {
  const double half = 0.5 * dtheta;
  const double factor = std::abs(half) < 1e-9 ? 1.0 : std::sin(half) / half;
  return ds * factor * Eigen::Vector2d(std::cos(half), std::sin(half));
}

}  // namespace

OdometryBias DrawOdometryBias(const OdometryNoiseParams& params, Rng& rng) {
  OdometryBias b;
  b.left_radius_rel = Normal(rng, 0.0, params.wheel_radius_error_stddev);
  b.right_radius_rel = Normal(rng, 0.0, params.wheel_radius_error_stddev);
  b.wheelbase_rel = Normal(rng, 0.0, params.wheelbase_error_stddev);
  return b;
}

std::vector<slam::Pose2> IntegrateOdometry(const std::vector<slam::Pose2>& gt,
                                           const OdometryNoiseParams& params,
                                           const OdometryBias& bias, Rng& rng) {
  std::vector<slam::Pose2> odom;
  if (gt.empty()) return odom;
  odom.reserve(gt.size());
  odom.push_back(slam::Pose2::Identity());
  const double b_nominal = params.wheelbase_m;
  const double b_true = b_nominal * (1.0 + bias.wheelbase_rel);
  const double k = params.wheel_slip_stddev_sqrt_m;
  for (size_t i = 1; i < gt.size(); ++i) {
    const slam::Pose2 delta = gt[i - 1].Between(gt[i]);
    const double dtheta = delta.theta_rad;
    const double chord = std::hypot(delta.x_m, delta.y_m);
    if (chord < 1e-12 && std::abs(dtheta) < 1e-12) {
      odom.push_back(odom.back());  // wheels at rest: encoders do not move
      continue;
    }
    // Arc length of the step; negative if the robot moved backwards.
    const double half = 0.5 * dtheta;
    const double arc_factor = std::abs(half) < 1e-9 ? 1.0 : half / std::sin(half);
    const double ds = (delta.x_m >= 0.0 ? 1.0 : -1.0) * chord * arc_factor;
    // Direction of the step that an arc does not explain (slight sideways motion of the sampled
    // path); kept as is so that noise-free odometry reproduces the ground truth exactly.
    const double beta = chord > 1e-12 ? slam::WrapAngle(std::atan2(delta.y_m, delta.x_m) - half -
                                                        (delta.x_m >= 0.0 ? 0.0 : M_PI))
                                      : 0.0;

    const double left = ds - 0.5 * b_true * dtheta;
    const double right = ds + 0.5 * b_true * dtheta;
    double left_measured = left / (1.0 + bias.left_radius_rel);
    double right_measured = right / (1.0 + bias.right_radius_rel);
    if (k > 0.0) {
      left_measured += Normal(rng, 0.0, k * std::sqrt(std::abs(left)));
      right_measured += Normal(rng, 0.0, k * std::sqrt(std::abs(right)));
    }
    const double ds_hat = 0.5 * (left_measured + right_measured);
    const double dtheta_hat = (right_measured - left_measured) / b_nominal;
    const Eigen::Vector2d c = ArcChord(ds_hat, dtheta_hat);
    const double cb = std::cos(beta), sb = std::sin(beta);
    const slam::Pose2 step(cb * c.x() - sb * c.y(), sb * c.x() + cb * c.y(), dtheta_hat);
    odom.push_back(odom.back() * step);
  }
  return odom;
}

}  // namespace tagfleet::sim
