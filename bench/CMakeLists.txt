find_package(benchmark REQUIRED)
add_executable(dzbrief_micro micro.cpp)
target_link_libraries(dzbrief_micro PRIVATE dzbrief_planner benchmark::benchmark benchmark::benchmark_main)
target_compile_definitions(dzbrief_micro PRIVATE DZBRIEF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
