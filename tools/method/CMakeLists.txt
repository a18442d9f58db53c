# The paper's method end to end on dataset folders: calibration training, evaluation runs, the
# parameter sweep and their outputs. No simulator dependency, so the mapper service can link it;
# the tests simulate their inputs.
tagfleet_library(tagfleet_method ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam tagfleet_io Threads::Threads
  TEST_DEPS tagfleet_sim)
