# What the offline commands (tools/) and the mapper service share: the method configuration and
# its flags, the pipeline fed from a dataset and its solve, calibration training, tag mapping over
# (inquiries, trajectories), the site plan reader, evaluation and its outputs, the parameter sweep
# and fleet-run summaries. No simulator dependency, no transport; the tests simulate their inputs.
tagfleet_library(tagfleet_method ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam tagfleet_io CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads
  TEST_DEPS tagfleet_sim)
