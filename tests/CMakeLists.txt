find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per module; tests read the project's real site files.
set(DZBRIEF_TEST_DATA "${PROJECT_SOURCE_DIR}")
foreach(module canopy units volumes site weather forecast realday flysight planner verify golden render cli corpus property)
  add_executable(test_${module} test_${module}.cpp)
  target_link_libraries(test_${module} PRIVATE dzbrief_lib GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    DZBRIEF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DZBRIEF_EXE="$<TARGET_FILE:dzbrief>")
  add_dependencies(test_${module} dzbrief)
  gtest_discover_tests(test_${module} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endforeach()
