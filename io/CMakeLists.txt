# File formats: dataset folders, g2o/TORO pose graphs, SVG pictures.
tagfleet_library(tagfleet_io ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam_core nlohmann_json::nlohmann_json)
