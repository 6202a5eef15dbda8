# Run at every build (cmake -P): writes OUT, a header defining PREC_CODE_VERSION as the
# `git describe --always --dirty` of SRC ("unknown" outside a checkout). The file is
# rewritten only when the version changed, so an unchanged tree recompiles nothing.
execute_process(
  COMMAND git -C "${SRC}" describe --always --dirty --abbrev=12
  OUTPUT_VARIABLE version
  OUTPUT_STRIP_TRAILING_WHITESPACE
  ERROR_QUIET
  RESULT_VARIABLE status)
if(NOT status EQUAL 0 OR version STREQUAL "")
  set(version "unknown")
endif()
set(text "#pragma once\n// Generated at build time by src/cmake/code_version.cmake.\n#define PREC_CODE_VERSION \"${version}\"\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
