# The modules, lowest first. Each links only the modules below it (see
# cmake/DzbriefModule.cmake: an include of a module not listed in DEPENDS
# does not compile):
#
#   core -> canopy -> pattern, site, weather -> planner, verify, flysight, load
#        -> pilot -> robust -> output, render -> studies -> cli
include(DzbriefModule)

dzbrief_module(core DIR ${CMAKE_CURRENT_SOURCE_DIR}/core
  SOURCES core/diagnostics.cpp core/file_io.cpp core/json_reader.cpp core/time.cpp core/output_folder.cpp core/progress.cpp core/parallel.cpp core/unit_words.cpp
  LIBS nlohmann_json::nlohmann_json date::date-tz fmt::fmt Threads::Threads)
target_compile_definitions(dzbrief_core PUBLIC DZBRIEF_VERSION="${PROJECT_VERSION}")

dzbrief_module(canopy DIR ${CMAKE_CURRENT_SOURCE_DIR}/canopy
  SOURCES canopy/wind.cpp canopy/canopy_model.cpp canopy/flight.cpp
  DEPENDS core)

# A flown trajectory in a pilot's terms (turns and legs), for sheets and files.
dzbrief_module(pattern DIR ${CMAKE_CURRENT_SOURCE_DIR}/pattern
  SOURCES pattern/pattern.cpp
  DEPENDS canopy core)

dzbrief_module(site DIR ${CMAKE_CURRENT_SOURCE_DIR}/site
  SOURCES site/volumes.cpp site/geo_frame.cpp site/site_map.cpp site/buffer.cpp site/site.cpp site/constraints.cpp site/traffic.cpp
  DEPENDS canopy core
  LIBS CGAL::CGAL GDAL::GDAL)

dzbrief_module(weather DIR ${CMAKE_CURRENT_SOURCE_DIR}/weather
  SOURCES weather/wind_sources.cpp weather/forecast_fetch.cpp
  DEPENDS canopy core
  LIBS CURL::libcurl)

dzbrief_module(planner DIR ${CMAKE_CURRENT_SOURCE_DIR}/planner
  SOURCES planner/flight_check.cpp planner/plan_request.cpp planner/sst_planner.cpp planner/verifier.cpp planner/smoother.cpp
          planner/gates.cpp planner/arc_starts.cpp planner/landing_planner.cpp planner/holding_area.cpp
  DEPENDS site canopy core
  LIBS ${OMPL_LIBRARIES} Eigen3::Eigen Threads::Threads)
target_include_directories(dzbrief_planner SYSTEM PUBLIC ${OMPL_INCLUDE_DIRS})

# Shares nothing with the planner on purpose (see verify/independent_check.h).
dzbrief_module(verify DIR ${CMAKE_CURRENT_SOURCE_DIR}/verify
  SOURCES verify/independent_check.cpp verify/separation_check.cpp
  DEPENDS site canopy core
  LIBS GDAL::GDAL)

# A pilot who follows a plan's track, and the wind envelope it flies.
dzbrief_module(pilot DIR ${CMAKE_CURRENT_SOURCE_DIR}/pilot
  SOURCES pilot/pilot_model.cpp pilot/wind_envelope.cpp
  DEPENDS planner verify site canopy core)

# Plans that stay safe in a box of winds around the forecast, flown by the pilot model.
dzbrief_module(robust DIR ${CMAKE_CURRENT_SOURCE_DIR}/robust
  SOURCES robust/robust_planner.cpp
  DEPENDS pilot planner verify site canopy core)

# A load file: the jumpers, their canopies and the jump run.
dzbrief_module(load DIR ${CMAKE_CURRENT_SOURCE_DIR}/load
  SOURCES load/load_file.cpp
  DEPENDS site canopy core)

dzbrief_module(flysight DIR ${CMAKE_CURRENT_SOURCE_DIR}/flysight
  SOURCES flysight/track.cpp
  DEPENDS site canopy core
  LIBS Eigen3::Eigen)

dzbrief_module(output DIR ${CMAKE_CURRENT_SOURCE_DIR}/output
  SOURCES output/plan_files.cpp
  DEPENDS robust pilot pattern planner verify weather core
  LIBS PkgConfig::GLIB)

dzbrief_module(render DIR ${PROJECT_SOURCE_DIR}/render
  SOURCES ${PROJECT_SOURCE_DIR}/render/canvas.cpp ${PROJECT_SOURCE_DIR}/render/site_layer.cpp
          ${PROJECT_SOURCE_DIR}/render/briefing_sheet.cpp ${PROJECT_SOURCE_DIR}/render/plot.cpp
          ${PROJECT_SOURCE_DIR}/render/charts.cpp ${PROJECT_SOURCE_DIR}/render/load_sheet.cpp
  DEPENDS robust pilot pattern planner verify weather site core
  LIBS PkgConfig::PANGOCAIRO ZLIB::ZLIB)

dzbrief_module(studies DIR ${CMAKE_CURRENT_SOURCE_DIR}/studies
  SOURCES studies/checked_plan.cpp studies/briefing.cpp studies/runtime_study.cpp studies/flight_comparison.cpp
          studies/map_scaling.cpp studies/plan_quality.cpp studies/robust_study.cpp
          studies/load_planning.cpp studies/load_files.cpp studies/load_study.cpp
  DEPENDS load render output robust flysight pilot pattern planner verify weather site core)

dzbrief_module(cli DIR ${CMAKE_CURRENT_SOURCE_DIR}/cli
  SOURCES cli/args.cpp cli/command_line.cpp cli/request_flags.cpp cli/plan_command.cpp cli/brief_command.cpp cli/site_command.cpp cli/bench_command.cpp
          cli/compare_command.cpp cli/forecast_command.cpp cli/verify_command.cpp cli/load_command.cpp
  DEPENDS studies load render output robust flysight pilot pattern planner verify weather site core
  LIBS CLI11::CLI11)

add_executable(dzbrief cli/main.cpp)
target_link_libraries(dzbrief PRIVATE dzbrief_cli)
# ./build/dzbrief, as the README says.
set_target_properties(dzbrief PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
