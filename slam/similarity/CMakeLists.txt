# Combined fingerprints and the paper's three similarity measures.
tagfleet_library(tagfleet_slam_similarity ${CMAKE_CURRENT_SOURCE_DIR} DEPS tagfleet_slam_core)
