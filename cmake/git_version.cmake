# Run at every build (the moldfill_version target): writes the generated version header with the
# commit of the source tree as it is now (suffix "-dirty" with uncommitted changes to tracked
# files). configure_file leaves the header untouched when nothing changed, so nothing rebuilds.
execute_process(COMMAND git rev-parse --short=12 HEAD WORKING_DIRECTORY ${SRC_DIR}
                OUTPUT_VARIABLE MOLDFILL_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT MOLDFILL_GIT_COMMIT)
  set(MOLDFILL_GIT_COMMIT "unknown")
else()
  execute_process(COMMAND git status --porcelain --untracked-files=no WORKING_DIRECTORY ${SRC_DIR}
                  OUTPUT_VARIABLE DIRTY OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
  if(DIRTY)
    string(APPEND MOLDFILL_GIT_COMMIT "-dirty")
  endif()
endif()
set(PROJECT_VERSION ${VERSION})
configure_file(${SRC_DIR}/src/version.h.in ${DST} @ONLY)
