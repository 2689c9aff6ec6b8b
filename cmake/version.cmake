# Writes OUT (a header) with the `git describe` of SRC; rewritten only when it changes, so a
# build after a commit bakes the new version in without rebuilding anything else.
execute_process(COMMAND git describe --always --dirty --tags WORKING_DIRECTORY ${SRC}
                OUTPUT_VARIABLE v OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR v STREQUAL "")
  set(v "unknown")
endif()
set(text "#pragma once\n// Generated at build time by cmake/version.cmake. Do not edit.\nnamespace sg {\ninline constexpr const char* kVersion = \"${VERSION} (${v})\";\n}\n")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
else()
  set(old "")
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
