# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DSANDGLASS_BUILD_FUZZ=ON
# (scripts/fuzz.sh does it). Seed corpora are in fuzz/corpus/<target>/.
foreach(target case_file stl)
  add_executable(${target}_fuzz ${target}_fuzz.cpp)
  target_link_libraries(${target}_fuzz PRIVATE sandglass::sandglass)
  target_compile_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target}_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
