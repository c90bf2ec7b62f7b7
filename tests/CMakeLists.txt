# Two test executables (lean builds on 2 cores): scanplan_tests for every
# layer without CGAL (tests/**/*.test.cpp, mirroring include/scanplan/) and
# scanplan_geometry_tests for the CGAL-heavy geometry (tests/geometry/*.geo.cpp).
# Suites named "long" are labelled long and are not run by .ci/run.
find_package(doctest REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
include(doctest)

file(GLOB_RECURSE SCANPLAN_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.test.cpp)
add_executable(scanplan_tests main.cpp ${SCANPLAN_TEST_SOURCES})
target_link_libraries(scanplan_tests PRIVATE scanplan::scanplan doctest::doctest nlohmann_json::nlohmann_json scanplan_warnings)
target_compile_definitions(scanplan_tests PRIVATE
  SCANPLAN_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  $<$<TARGET_EXISTS:scanplan_cli>:SCANPLAN_CLI="$<TARGET_FILE:scanplan_cli>">)
if(TARGET scanplan_cli)
  add_dependencies(scanplan_tests scanplan_cli)
endif()
doctest_discover_tests(scanplan_tests ADD_LABELS 1)

add_subdirectory(geometry)

# GIS tools read the CLI's plans (GDAL's ogrinfo: SRS and extent; GPX driver) and the HTML
# report is self-contained: tests/gis/gis_test.sh, in the default suite (gdal-bin, install-deps.sh).
if(TARGET scanplan_cli)
  add_test(NAME gis.plan_read_by_gdal COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gis/gis_test.sh $<TARGET_FILE:scanplan_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(gis.plan_read_by_gdal PROPERTIES LABELS gis TIMEOUT 600)
  # Headless Chromium renders the report (not blank, one route row per standpoint); skipped without chromium.
  add_test(NAME gis.report_rendered_by_chromium
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gis/report_chromium_test.sh $<TARGET_FILE:scanplan_cli> ${PROJECT_SOURCE_DIR})
  set_tests_properties(gis.report_rendered_by_chromium PROPERTIES LABELS gis TIMEOUT 600 SKIP_RETURN_CODE 77)
endif()

# libFuzzer targets for the readers (clang only; scripts/fuzz.sh builds and runs them).
option(SCANPLAN_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (needs clang)" OFF)
if(SCANPLAN_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# The layer rule (scripts/check-layers.sh): no header uses a layer or library its
# layer's CMake target does not declare (preprocessing only, so it is quick), and the
# check's own test, which shows it failing on each kind of violation. Without
# --no-compile the script also compiles every header alone (docs/architecture.md).
add_test(NAME layers.rule
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-layers.sh ${PROJECT_BINARY_DIR}/scanplan_layers.txt --no-compile)
add_test(NAME layers.check_catches_violations COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/layers/check_layers_test.sh)
set_tests_properties(layers.rule layers.check_catches_violations PROPERTIES LABELS layers)
