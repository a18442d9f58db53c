# The second mapping pass on dataset folders: detection-model training, tag maps along a given
# trajectory, tags_estimated.csv and tag error metrics. Shared by calibrate, evaluate, map-tags
# and the mapper service.
tagfleet_library(tagfleet_tagmap_tools ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam tagfleet_io TEST_DEPS tagfleet_sim)
