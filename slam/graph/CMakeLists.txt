# Multi-robot pose graph and its Ceres optimiser.
tagfleet_library(tagfleet_slam_graph ${CMAKE_CURRENT_SOURCE_DIR} DEPS tagfleet_slam_core Ceres::ceres)
