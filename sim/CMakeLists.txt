tagfleet_library(tagfleet_sim ${CMAKE_CURRENT_SOURCE_DIR} DEPS tagfleet_slam_core tagfleet_io
  TEST_DEPS tagfleet_slam_eval)
