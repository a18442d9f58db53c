# The mapper SIGKILLed mid-run and restarted: nothing acknowledged is lost (docs/mapper.md).
# Linked against the mapper's test support in services/CMakeLists.txt, which is added later.
if(CycloneDDS_FOUND)
  add_executable(mapper_kill_test mapper_kill_test.cc)
  target_link_libraries(mapper_kill_test PRIVATE GTest::gtest_main)
  gtest_discover_tests(mapper_kill_test DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "CYCLONEDDS_URI=file://${PROJECT_SOURCE_DIR}/deploy/cyclonedds/loopback.xml")
endif()
