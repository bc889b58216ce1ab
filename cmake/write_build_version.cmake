# Writes OUTPUT with the git describe of SOURCE_DIR; rewrites it only when the text changes so an
# unchanged tree does not relink.
execute_process(
  COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SOURCE_DIR}
  OUTPUT_VARIABLE describe
  RESULT_VARIABLE status
  OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET)
if(NOT status EQUAL 0 OR describe STREQUAL "")
  set(describe "unknown (not built from a git checkout)")
endif()
set(text "// Generated at build time by cmake/write_build_version.cmake: do not edit.\n#include \"core/build_version.hpp\"\nnamespace ugm {\nconst char* build_version() { return \"${describe}\"; }\n}  // namespace ugm\n")
if(EXISTS ${OUTPUT})
  file(READ ${OUTPUT} previous)
else()
  set(previous "")
endif()
if(NOT previous STREQUAL text)
  file(WRITE ${OUTPUT} "${text}")
endif()
