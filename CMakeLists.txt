cmake_minimum_required(VERSION 3.16)
project(dzbrief VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(DZBRIEF_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DZBRIEF_BUILD_BENCH "Build the Google Benchmark micro-benchmarks" ON)
option(DZBRIEF_FUZZ "Build only the libFuzzer targets (needs clang)" OFF)

find_package(ompl REQUIRED)
find_package(CGAL REQUIRED)
find_package(GDAL REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_package(date REQUIRED)
find_package(fmt REQUIRED)
find_package(CURL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PANGOCAIRO REQUIRED IMPORTED_TARGET pangocairo cairo-pdf)

if(DZBRIEF_FUZZ)
  add_subdirectory(fuzz)
  return()
endif()

add_library(dzbrief_lib STATIC
  src/core/diagnostics.cpp
  src/core/file_io.cpp
  src/core/json_reader.cpp
  src/core/time.cpp
  src/core/output_folder.cpp
  src/canopy/wind.cpp
  src/canopy/canopy_model.cpp
  src/canopy/flight.cpp
  src/weather/wind_sources.cpp
  src/weather/forecast_fetch.cpp
  src/flysight/track.cpp
  src/site/volumes.cpp
  src/site/geo_frame.cpp
  src/site/site_map.cpp
  src/site/buffer.cpp
  src/site/site.cpp
  src/site/constraints.cpp
  src/planner/flight_check.cpp
  src/planner/sst_planner.cpp
  src/planner/verifier.cpp
  src/planner/smoother.cpp
  src/planner/gates.cpp
  src/planner/landing_planner.cpp
  src/verify/independent_check.cpp
  src/output/plan_files.cpp
  src/cli/args.cpp
  src/render/canvas.cpp
  src/render/site_layer.cpp
  src/render/briefing_sheet.cpp
  src/cli/plan_command.cpp
  src/cli/brief_command.cpp
  src/cli/site_command.cpp
  src/cli/bench_command.cpp
  src/studies/map_scaling.cpp
  src/cli/compare_command.cpp
  src/cli/forecast_command.cpp
  src/cli/verify_command.cpp
)
target_include_directories(dzbrief_lib PUBLIC src ${OMPL_INCLUDE_DIRS})
target_compile_definitions(dzbrief_lib PUBLIC DZBRIEF_VERSION="${PROJECT_VERSION}")
target_compile_options(dzbrief_lib PRIVATE -Wall -Wextra)
target_link_libraries(dzbrief_lib PUBLIC ${OMPL_LIBRARIES} CGAL::CGAL GDAL::GDAL Eigen3::Eigen
                      nlohmann_json::nlohmann_json Threads::Threads PkgConfig::PANGOCAIRO
                      date::date-tz fmt::fmt CURL::libcurl)

add_executable(dzbrief src/cli/main.cpp)
target_link_libraries(dzbrief PRIVATE dzbrief_lib)

if(DZBRIEF_BUILD_BENCH)
  add_subdirectory(bench)
endif()

if(DZBRIEF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
