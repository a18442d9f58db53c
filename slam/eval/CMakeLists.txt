# Trajectory alignment and error metrics.
tagfleet_library(tagfleet_slam_eval ${CMAKE_CURRENT_SOURCE_DIR} DEPS tagfleet_slam_core)
