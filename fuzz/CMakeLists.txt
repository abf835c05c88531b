# libFuzzer targets (clang only): configure with
#   CXX=clang++ cmake -S . -B build-fuzz -DDZBRIEF_FUZZ=ON
# Each target links only the modules it exercises, built with ASan, UBSan and
# fuzzer coverage.
set(FUZZ_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g -O1)
add_library(dzbrief_fuzz_lib STATIC
  ${PROJECT_SOURCE_DIR}/src/core/diagnostics.cpp
  ${PROJECT_SOURCE_DIR}/src/core/file_io.cpp
  ${PROJECT_SOURCE_DIR}/src/core/json_reader.cpp
  ${PROJECT_SOURCE_DIR}/src/core/time.cpp
  ${PROJECT_SOURCE_DIR}/src/canopy/wind.cpp
  ${PROJECT_SOURCE_DIR}/src/canopy/canopy_model.cpp
  ${PROJECT_SOURCE_DIR}/src/canopy/flight.cpp
  ${PROJECT_SOURCE_DIR}/src/weather/wind_sources.cpp
  ${PROJECT_SOURCE_DIR}/src/flysight/track.cpp
  ${PROJECT_SOURCE_DIR}/src/site/volumes.cpp
  ${PROJECT_SOURCE_DIR}/src/site/geo_frame.cpp
  ${PROJECT_SOURCE_DIR}/src/site/site_map.cpp
  ${PROJECT_SOURCE_DIR}/src/site/buffer.cpp
  ${PROJECT_SOURCE_DIR}/src/site/site.cpp)
target_include_directories(dzbrief_fuzz_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_compile_options(dzbrief_fuzz_lib PUBLIC ${FUZZ_FLAGS})
target_link_libraries(dzbrief_fuzz_lib PUBLIC CGAL::CGAL GDAL::GDAL Eigen3::Eigen nlohmann_json::nlohmann_json
                      date::date-tz fmt::fmt)
foreach(target site winds flysight)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE dzbrief_fuzz_lib)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
