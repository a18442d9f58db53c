# The inventory service (docs/inventory.md): library tagfleet_inventory (tag store, spatial
# index, query engine, fair request queue, the DDS service loop, a client, tag map CSV), the
# tagfleet-inventory executable, its unit tests, and test-only programs (testing/).
set(_d ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB _srcs CONFIGURE_DEPENDS ${_d}/*.cc)
file(GLOB _tests CONFIGURE_DEPENDS ${_d}/*_test.cc)
list(REMOVE_ITEM _srcs ${_d}/main.cc ${_tests})

# The OpenAPI document of the HTTP API is compiled in (openapi_document.cc), so that the served
# document is the checked-in file; editing the file re-runs CMake.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_d}/openapi.json)
file(READ ${_d}/openapi.json TAGFLEET_OPENAPI_JSON)
string(FIND "${TAGFLEET_OPENAPI_JSON}" ")tagfleet_openapi" _delimiter_at)
if(NOT _delimiter_at EQUAL -1)
  message(FATAL_ERROR "openapi.json contains the raw-string delimiter of openapi_document.cc.in")
endif()
configure_file(${_d}/openapi_document.cc.in ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc @ONLY)

add_library(tagfleet_inventory STATIC ${_srcs} ${CMAKE_CURRENT_BINARY_DIR}/openapi_document.cc)
target_include_directories(tagfleet_inventory PUBLIC ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
target_link_libraries(tagfleet_inventory PUBLIC tagfleet_transport tagfleet_telemetry tagfleet_io
  tagfleet_slam_core tagfleet_http tagfleet_common nlohmann_json::nlohmann_json spdlog::spdlog
  fmt::fmt Threads::Threads)

add_executable(tagfleet-inventory ${_d}/main.cc)
target_link_libraries(tagfleet-inventory PRIVATE tagfleet_inventory CLI11::CLI11)

if(_tests)
  add_executable(tagfleet_inventory_test ${_tests})
  target_link_libraries(tagfleet_inventory_test PRIVATE tagfleet_inventory
    tagfleet_transport_testing GTest::gmock
    GTest::gtest_main)
  gtest_discover_tests(tagfleet_inventory_test DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "TAGFLEET_SOURCE_DIR=${PROJECT_SOURCE_DIR};TAGFLEET_BIN_DIR=${CMAKE_BINARY_DIR}/bin;CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
endif()

# Test helpers for tests/inventory_*.sh: testing/foo_bar.cc becomes tagfleet-foo-bar.
file(GLOB _testing CONFIGURE_DEPENDS ${_d}/testing/*.cc)
foreach(_t ${_testing})
  get_filename_component(_name ${_t} NAME_WE)
  string(REPLACE "_" "-" _exe "tagfleet-${_name}")
  add_executable(${_exe} ${_t})
  target_link_libraries(${_exe} PRIVATE tagfleet_inventory CLI11::CLI11)
endforeach()

# `tagfleet query` (tools/query_command.cc) is a client of this service.
if(TARGET tagfleet)
  target_link_libraries(tagfleet PRIVATE tagfleet_inventory)
  target_compile_definitions(tagfleet PRIVATE TAGFLEET_HAVE_INVENTORY=1)
endif()

# The demo's inventory questions (tools/demo_inventory.cc) need this library; tested here.
if(EXISTS ${PROJECT_SOURCE_DIR}/tools/demo_inventory_test.cc)
  add_executable(tagfleet_demo_inventory_test ${PROJECT_SOURCE_DIR}/tools/demo_inventory_test.cc
    ${PROJECT_SOURCE_DIR}/tools/demo_inventory.cc)
  target_compile_definitions(tagfleet_demo_inventory_test PRIVATE TAGFLEET_HAVE_INVENTORY=1)
  target_link_libraries(tagfleet_demo_inventory_test PRIVATE tagfleet_inventory tagfleet_io
    tagfleet_method
    GTest::gtest_main)
  gtest_discover_tests(tagfleet_demo_inventory_test DISCOVERY_TIMEOUT 60)
endif()

# bench/inventory_http_server.cc serves this library's HTTP API for bench/inventory_http_load.sh
# (defined here because bench/ is configured before services/).
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/inventory_http_server.cc)
  add_executable(inventory_http_server ${PROJECT_SOURCE_DIR}/bench/inventory_http_server.cc)
  target_link_libraries(inventory_http_server PRIVATE tagfleet_inventory CLI11::CLI11)
endif()
