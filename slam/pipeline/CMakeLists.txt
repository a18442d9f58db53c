# The mapping pipeline shared by the offline commands and the mapper service.
tagfleet_library(tagfleet_slam_pipeline ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam_core tagfleet_slam_similarity tagfleet_slam_loop_closure tagfleet_slam_graph tagfleet_slam_tagmap)
