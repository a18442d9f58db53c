# Second mapping pass: RFID detection model and tag position posteriors.
tagfleet_library(tagfleet_slam_tagmap ${CMAKE_CURRENT_SOURCE_DIR} DEPS tagfleet_slam_core tagfleet_slam_graph)
