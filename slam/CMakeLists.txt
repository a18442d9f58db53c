# slam/ is pure algorithms: no file or network I/O, no DDS. One static library per subfolder.
set(_d ${CMAKE_CURRENT_SOURCE_DIR})
tagfleet_library(tagfleet_slam_core ${_d}/core DEPS tagfleet_common Eigen3::Eigen)
foreach(_sub graph eval similarity loop_closure tagmap pipeline)
  if(EXISTS ${_d}/${_sub}/CMakeLists.txt)
    add_subdirectory(${_sub})
  endif()
endforeach()

# Everything above, for consumers that want the whole algorithm library.
add_library(tagfleet_slam INTERFACE)
target_link_libraries(tagfleet_slam INTERFACE tagfleet_slam_core)
foreach(_sub graph eval similarity loop_closure tagmap pipeline)
  if(TARGET tagfleet_slam_${_sub})
    target_link_libraries(tagfleet_slam INTERFACE tagfleet_slam_${_sub})
  endif()
endforeach()
