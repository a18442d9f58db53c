# The tagfleet CLI: every *_command.cc registers one subcommand (see command_registry.h).
file(GLOB _cmds CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
file(GLOB _tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cc)
if(_tests)
  list(REMOVE_ITEM _cmds ${_tests})
endif()
add_executable(tagfleet ${_cmds})
target_link_libraries(tagfleet PRIVATE tagfleet_slam tagfleet_io tagfleet_sim CLI11::CLI11)
foreach(_lib tagfleet_fingerprint_db tagfleet_proto)
  if(TARGET ${_lib})
    target_link_libraries(tagfleet PRIVATE ${_lib})
  endif()
endforeach()
# The method end to end (calibrate, evaluate, sweep) as a library the mapper service can reuse.
add_subdirectory(method)
target_link_libraries(tagfleet PRIVATE tagfleet_method)
# The second mapping pass (tag positions) on dataset folders.
add_subdirectory(tagmap)
target_link_libraries(tagfleet PRIVATE tagfleet_tagmap_tools)
