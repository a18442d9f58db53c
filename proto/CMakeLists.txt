# Protobuf schemas (calibration files, write-ahead log and snapshot records): proto/*.proto
# compile into tagfleet_proto; include them as "proto/<name>.pb.h" and import each other as "<name>.proto".
file(GLOB _protos CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.proto)
if(NOT _protos)
  return()
endif()
add_library(tagfleet_proto STATIC)
target_sources(tagfleet_proto PRIVATE ${_protos})
target_include_directories(tagfleet_proto PUBLIC ${PROJECT_BINARY_DIR})
target_link_libraries(tagfleet_proto PUBLIC protobuf::libprotobuf)
# -Wextra warns inside generated code; it is not ours to fix.
target_compile_options(tagfleet_proto PRIVATE -Wno-extra -Wno-pedantic)
protobuf_generate(TARGET tagfleet_proto LANGUAGE cpp
  IMPORT_DIRS ${CMAKE_CURRENT_SOURCE_DIR}
  PROTOC_OUT_DIR ${PROJECT_BINARY_DIR}/proto)
