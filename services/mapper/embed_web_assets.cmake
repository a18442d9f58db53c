# Turns the live map page's files into a C++ source (services/mapper/live_map_assets.h), so that
# the mapper serves exactly the checked-in files and needs nothing beside its binary.
# cmake -DOUT=file.cc -DFILES="a|b" -P embed_web_assets.cmake
string(REPLACE "|" ";" FILES "${FILES}")
set(_defs "")
set(_rows "")
set(_i 0)
foreach(_f IN LISTS FILES)
  get_filename_component(_name ${_f} NAME)
  get_filename_component(_ext ${_f} LAST_EXT)
  if(_ext STREQUAL ".html")
    set(_type "text/html; charset=utf-8")
  elseif(_ext STREQUAL ".js")
    set(_type "text/javascript; charset=utf-8")
  elseif(_ext STREQUAL ".css")
    set(_type "text/css; charset=utf-8")
  else()
    message(FATAL_ERROR "embed_web_assets: no content type for ${_f}")
  endif()
  if(_name STREQUAL "index.html")
    set(_path "/")
  else()
    set(_path "/${_name}")
  endif()
  file(READ ${_f} _hex HEX)
  string(LENGTH "${_hex}" _len)
  math(EXPR _bytes "${_len} / 2")
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," _chars "${_hex}")
  string(APPEND _defs "constexpr char kFile${_i}[] = {${_chars}};\n")
  string(APPEND _rows
    "      {\"${_path}\", \"${_type}\", std::string_view(kFile${_i}, ${_bytes})},\n")
  math(EXPR _i "${_i} + 1")
endforeach()
file(WRITE ${OUT}.tmp
"// Generated from services/mapper/web/ by services/mapper/embed_web_assets.cmake.\n"
"#include \"services/mapper/live_map_assets.h\"\n\n"
"namespace tagfleet::mapper {\nnamespace {\n\n${_defs}\n}  // namespace\n\n"
"std::span<const WebAsset> LiveMapAssets() {\n"
"  static constexpr WebAsset kAssets[] = {\n${_rows}  };\n  return kAssets;\n}\n\n"
"}  // namespace tagfleet::mapper\n")
file(COPY_FILE ${OUT}.tmp ${OUT} ONLY_IF_DIFFERENT)
file(REMOVE ${OUT}.tmp)
