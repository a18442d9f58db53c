# Wire types: idlc turns tagfleet.idl into C types and topic descriptors (tagfleet.h, tagfleet.c).
# Only transport/ includes the generated header.
set(_idl ${CMAKE_CURRENT_SOURCE_DIR}/tagfleet.idl)

# idlc 0.10.2 cannot be told to fail on a type without an extensibility annotation (its
# "no-implicit-extensibility" switch only silences the warning), so the rule is checked here.
include(${CMAKE_CURRENT_SOURCE_DIR}/check_extensibility.cmake)
tagfleet_check_explicit_extensibility(${_idl})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_idl})

idlc_generate(TARGET tagfleet_idl_generated FILES ${_idl})

add_library(tagfleet_idl STATIC)
target_link_libraries(tagfleet_idl PRIVATE tagfleet_idl_generated PUBLIC CycloneDDS::ddsc)
# SYSTEM: the generated header is not ours to keep warning-free under -Wpedantic.
target_include_directories(tagfleet_idl SYSTEM PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
