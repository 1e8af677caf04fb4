# Included by scripts/fuzz.sh through -DCMAKE_PROJECT_Granum_INCLUDE=…/tests/fuzz/fuzz_hook.cmake, i.e. right after
# project(Granum): builds every target with ASan + UBSan and adds tests/fuzz at the end of the top-level directory
# (when the framework and plugin targets exist), which gives the input-reading modules the fuzzers' coverage hooks.
# Nothing in the normal build includes it.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "tests/fuzz needs clang (scripts/fuzz.sh uses clang++-14); got ${CMAKE_CXX_COMPILER_ID}")
endif()
set(GRANUM_FUZZ ON)
# The modules that get the fuzzers' coverage hooks (tests/fuzz/CMakeLists.txt): their objects go last into
# libgranum in this build (framework/CMakeLists.txt).
set(GRANUM_FUZZED_MODULES granum_core granum_io granum_geometry granum_scenario)
add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined
                    -fno-omit-frame-pointer -gline-tables-only)  # file:line in reports; faster than -g
add_link_options(-fsanitize=address,undefined)
# (add_subdirectory is not allowed in deferred calls: the target file is included instead.)
# DEFER evaluates its arguments when it runs, so the path is expanded now through EVAL.
set(granum_fuzz_targets_file "${CMAKE_CURRENT_LIST_DIR}/CMakeLists.txt")
cmake_language(EVAL CODE "cmake_language(DEFER CALL include [[${granum_fuzz_targets_file}]])")
