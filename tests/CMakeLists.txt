find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per topic, linked to the highest module it exercises (the
# modules below come with it); tests read the project's real site files.
set(test_modules
  canopy:canopy units:planner volumes:site site:site map_formats:site weather:weather forecast:cli realday:output
  flysight:flysight planner:planner verify:output golden:planner render:render cli:cli command_line:cli studies:studies corpus:cli
  property:planner pattern:output pilot:pilot robust:robust load:studies)
foreach(entry IN LISTS test_modules)
  string(REPLACE ":" ";" pair "${entry}")
  list(GET pair 0 module)
  list(GET pair 1 links)
  add_executable(test_${module} test_${module}.cpp)
  target_link_libraries(test_${module} PRIVATE dzbrief_${links} GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    DZBRIEF_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DZBRIEF_EXE="$<TARGET_FILE:dzbrief>")
  add_dependencies(test_${module} dzbrief)
  gtest_discover_tests(test_${module} WORKING_DIRECTORY ${PROJECT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endforeach()

# The site schema (sites/site.schema.json) against every shipped site and the
# listed expected failures, with Debian's python3-jsonschema; `dzbrief site
# check` must agree on each file.
file(GLOB schema_valid_sites ${PROJECT_SOURCE_DIR}/sites/*.json ${PROJECT_SOURCE_DIR}/tests/data/maps/*.json)
list(FILTER schema_valid_sites EXCLUDE REGEX "site\\.schema\\.json$")
file(GLOB schema_invalid_sites ${PROJECT_SOURCE_DIR}/tests/data/sites-invalid/*.json)
add_test(NAME SiteSchema.ShippedSitesValidateAndTheReaderAgrees
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tests/validate_sites.py --dzbrief $<TARGET_FILE:dzbrief>
                 ${PROJECT_SOURCE_DIR}/sites/site.schema.json ${schema_valid_sites} --expect-invalid ${schema_invalid_sites}
         WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
