# The shared fingerprint database: write-ahead log, snapshots, in-memory tables, inverted index.
tagfleet_library(tagfleet_fingerprint_db ${CMAKE_CURRENT_SOURCE_DIR}
  DEPS tagfleet_slam_core tagfleet_slam_similarity tagfleet_proto tagfleet_common spdlog::spdlog)

# Child process of the crash-recovery test: writes records and prints each durable watermark.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tools/crash_writer_main.cc)
  add_executable(fingerprint_db_crash_writer ${CMAKE_CURRENT_SOURCE_DIR}/tools/crash_writer_main.cc)
  target_link_libraries(fingerprint_db_crash_writer PRIVATE tagfleet_fingerprint_db)
  if(TARGET tagfleet_fingerprint_db_test)
    add_dependencies(tagfleet_fingerprint_db_test fingerprint_db_crash_writer)
  endif()
endif()
