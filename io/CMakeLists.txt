# File formats: dataset folders, g2o/TORO pose graphs, SVG pictures, calibration files.
tagfleet_library(tagfleet_io ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam_core tagfleet_slam_graph tagfleet_slam_loop_closure tagfleet_slam_similarity
       tagfleet_slam_tagmap tagfleet_proto
       nlohmann_json::nlohmann_json)
# The public benchmark graphs the codec tests read (tests/data/posegraph/README.md).
if(TARGET tagfleet_io_test)
  target_compile_definitions(tagfleet_io_test PRIVATE
    TAGFLEET_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endif()
