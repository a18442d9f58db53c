# Loop-closure model: calibrated covariance per similarity bin (IV-D), odometry motion model.
tagfleet_library(tagfleet_slam_loop_closure ${CMAKE_CURRENT_SOURCE_DIR} DEPS tagfleet_slam_core)
