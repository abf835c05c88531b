# libFuzzer targets (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DDZBRIEF_FUZZ=ON
# Each target links only the module it exercises; the top level builds the
# modules with ASan, UBSan and fuzzer coverage in this configuration.
foreach(target site winds flysight load)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
target_link_libraries(fuzz_site PRIVATE dzbrief_site)
target_link_libraries(fuzz_winds PRIVATE dzbrief_weather)
target_link_libraries(fuzz_flysight PRIVATE dzbrief_flysight)
target_link_libraries(fuzz_load PRIVATE dzbrief_load)
