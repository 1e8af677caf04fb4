# Test plugins for the loader: one good, one with a wrong ABI stamp, one without the entry point, one that
# duplicates a name of the good one. Built in their own folder so `granum plugins` never sees them.
set(GRANUM_PLUGIN_NO_INSTALL ON)
set(test_plugin_dir "${CMAKE_BINARY_DIR}/test_plugins")
foreach(p good bad_abi no_entry duplicate empty)
  add_library(granum_test_${p} MODULE ${p}.cpp)
  target_link_libraries(granum_test_${p} PRIVATE granum)
  set_target_properties(granum_test_${p} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                        LIBRARY_OUTPUT_DIRECTORY "${test_plugin_dir}/$<IF:$<STREQUAL:${p},good>,good,bad>")
  target_link_options(granum_test_${p} PRIVATE -Wl,--no-undefined)
  if(GRANUM_FUZZ)  # clang sanitizer build: the runtimes live in the executable (see tests/fuzz/CMakeLists.txt)
    target_link_options(granum_test_${p} PRIVATE -Wl,-z,undefs)
  endif()
endforeach()
set(GRANUM_TEST_PLUGIN_DIR "${test_plugin_dir}" PARENT_SCOPE)
