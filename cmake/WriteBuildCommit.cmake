# Run at every build (cmake -P): writes the commit the binary is built from into OUT, touching the file only when
# the text changes, so a build of an unchanged tree recompiles nothing and a new commit recompiles one small unit.
#   cmake -DSOURCE_DIR=... -DOUT=... -P WriteBuildCommit.cmake
execute_process(COMMAND git -C "${SOURCE_DIR}" describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE commit OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR commit STREQUAL "")
  set(commit "unknown")
endif()
set(text "// Generated at build time by cmake/WriteBuildCommit.cmake.\n#include \"granum/run/build_commit.hpp\"\n\nnamespace granum {\nconst char* build_commit() noexcept { return \"${commit}\"; }\n}  // namespace granum\n")
set(old "")
if(EXISTS "${OUT}")
  file(READ "${OUT}" old)
endif()
if(NOT old STREQUAL text)
  file(WRITE "${OUT}" "${text}")
endif()
