# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DSANDGLASS_BUILD_FUZZ=ON
# (scripts/fuzz.sh does it). Seed corpora are in fuzz/corpus/<target>/.
# In an ordinary test build the same targets are linked with replay_main.cpp instead of libFuzzer
# and replay their committed corpus as a test (label unit), so a target that no longer compiles
# or a corpus input that crashes fails the default suite, not only the fuzz stage of CI.
set(fuzz_targets case_file stl)
foreach(target ${fuzz_targets})
  if(SANDGLASS_BUILD_FUZZ)
    add_executable(${target}_fuzz ${target}_fuzz.cpp)
    target_link_libraries(${target}_fuzz PRIVATE sandglass::sandglass)
    target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  else()
    add_executable(${target}_replay ${target}_fuzz.cpp replay_main.cpp)
    target_link_libraries(${target}_replay PRIVATE sandglass::sandglass sandglass_warnings)
    file(GLOB corpus CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target}/*)
    add_test(NAME fuzz_replay.${target} COMMAND ${target}_replay ${corpus})
    set_tests_properties(fuzz_replay.${target} PROPERTIES LABELS unit)
  endif()
endforeach()
