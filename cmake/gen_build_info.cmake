# Run at every build (cmake -P): writes build_info.cpp only when the commit or dirty flag changed,
# so an unchanged tree rebuilds nothing.
execute_process(COMMAND git -C "${SRC}" rev-parse HEAD OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE
                RESULT_VARIABLE rc ERROR_QUIET)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown")
  set(dirty "false")
else()
  execute_process(COMMAND git -C "${SRC}" status --porcelain --untracked-files=no OUTPUT_VARIABLE status ERROR_QUIET)
  if(status STREQUAL "")
    set(dirty "false")
  else()
    set(dirty "true")
  endif()
endif()
configure_file("${IN}" "${OUT}" @ONLY)
