# tagfleet_check_explicit_extensibility(FILE): fails the configure step unless every struct,
# union, enum and bitmask defined in FILE carries @final, @appendable or @mutable. Only //
# comments are understood; the IDL files use no block comments.
function(tagfleet_check_explicit_extensibility file)
  file(READ ${file} _text)
  string(REGEX REPLACE "//[^\n]*" "" _text "${_text}")
  string(REGEX MATCHALL
    "(@[A-Za-z_]+[ \t\r\n]*)*(struct|union|enum|bitmask)[ \t\r\n]+[A-Za-z_][A-Za-z0-9_]*[ \t\r\n]*{"
    _decls "${_text}")
  if(NOT _decls)
    message(FATAL_ERROR "${file}: no type definitions found")
  endif()
  foreach(_decl IN LISTS _decls)
    if(NOT _decl MATCHES "@(final|appendable|mutable)")
      string(REGEX REPLACE "[ \t\r\n{]+" " " _decl "${_decl}")
      message(FATAL_ERROR "${file}: '${_decl}' has no explicit extensibility "
                          "(@final, @appendable or @mutable)")
    endif()
  endforeach()
endfunction()
