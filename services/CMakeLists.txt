# Services: each a small library (unit-tested) and a thin executable over it.

# The mapper runs the method of `tagfleet evaluate` (method/: configuration, pipeline, solve, tag
# mapping), which sits below both.

# --- mapper (docs/mapper.md) ---
set(_mapper ${CMAKE_CURRENT_SOURCE_DIR}/mapper)
file(GLOB _mapper_srcs CONFIGURE_DEPENDS ${_mapper}/*.cc)
file(GLOB _mapper_tests CONFIGURE_DEPENDS ${_mapper}/*_test.cc)
list(REMOVE_ITEM _mapper_srcs ${_mapper}/main.cc ${_mapper_tests})
# The synthetic fleets' own tests (testing/*_test.cc) run in the mapper's test binary.
file(GLOB _mapper_testing_tests CONFIGURE_DEPENDS ${_mapper}/testing/*_test.cc)
# The live map page (docs/live-map.md): web/'s files become a generated source, rebuilt when
# one of them changes, so that the binary serves exactly the checked-in page.
file(GLOB _mapper_web CONFIGURE_DEPENDS ${_mapper}/web/*)
set(_mapper_web_cc ${CMAKE_CURRENT_BINARY_DIR}/live_map_assets.cc)
string(REPLACE ";" "|" _mapper_web_arg "${_mapper_web}")
add_custom_command(OUTPUT ${_mapper_web_cc}
  COMMAND ${CMAKE_COMMAND} -DOUT=${_mapper_web_cc} -DFILES=${_mapper_web_arg}
    -P ${_mapper}/embed_web_assets.cmake
  DEPENDS ${_mapper_web} ${_mapper}/embed_web_assets.cmake
  COMMENT "Embedding the live map page (services/mapper/web/)" VERBATIM)
add_library(tagfleet_mapper STATIC ${_mapper_srcs} ${_mapper_web_cc})
target_include_directories(tagfleet_mapper PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(tagfleet_mapper PUBLIC tagfleet_transport tagfleet_telemetry
  tagfleet_fingerprint_db tagfleet_slam tagfleet_io tagfleet_method tagfleet_http CLI11::CLI11
  nlohmann_json::nlohmann_json spdlog::spdlog Threads::Threads)

add_executable(tagfleet-mapper ${_mapper}/main.cc)
target_link_libraries(tagfleet-mapper PRIVATE tagfleet_mapper)

# Synthetic fleets for the mapper's tests and benchmark.
file(GLOB _mapper_testing CONFIGURE_DEPENDS ${_mapper}/testing/*.cc)
if(_mapper_testing_tests)
  list(REMOVE_ITEM _mapper_testing ${_mapper_testing_tests})
  list(APPEND _mapper_tests ${_mapper_testing_tests})
endif()
add_library(tagfleet_mapper_testing STATIC ${_mapper_testing})
target_link_libraries(tagfleet_mapper_testing PUBLIC tagfleet_mapper)

if(_mapper_tests)
  add_executable(tagfleet_mapper_test ${_mapper_tests})
  target_link_libraries(tagfleet_mapper_test PRIVATE tagfleet_mapper tagfleet_mapper_testing
    tagfleet_transport_testing
    GTest::gmock GTest::gtest_main)
  add_dependencies(tagfleet_mapper_test tagfleet-mapper)
  gtest_discover_tests(tagfleet_mapper_test DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "TAGFLEET_SOURCE_DIR=${PROJECT_SOURCE_DIR};TAGFLEET_BIN_DIR=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
endif()

# `tagfleet export` (tools/export_command.cc) rebuilds the mapper's result from its store.
if(TARGET tagfleet)
  target_link_libraries(tagfleet PRIVATE tagfleet_mapper)
  target_compile_definitions(tagfleet PRIVATE TAGFLEET_HAVE_MAPPER=1)
endif()
# The mapper benchmark (bench/mapper_bench.cc) drives the library in-process.
if(TARGET mapper_bench)
  target_link_libraries(mapper_bench PRIVATE tagfleet_mapper tagfleet_mapper_testing)
endif()
# The multi-process SIGKILL test (tests/mapper_kill/) drives the executable.
if(TARGET mapper_kill_test)
  target_link_libraries(mapper_kill_test PRIVATE tagfleet_mapper tagfleet_mapper_testing)
  add_dependencies(mapper_kill_test tagfleet-mapper)
  target_compile_definitions(mapper_kill_test PRIVATE
    TAGFLEET_MAPPER_EXE="$<TARGET_FILE:tagfleet-mapper>")
endif()

# --- inventory (docs/inventory.md): its own CMakeLists.txt ---
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/inventory/CMakeLists.txt)
  add_subdirectory(inventory)
endif()
# The live map benchmark (bench/live_map_bench.cc) serves a synthetic map with the mapper's routes.
if(TARGET live_map_bench)
  target_link_libraries(live_map_bench PRIVATE tagfleet_mapper)
endif()
