# The CGAL-heavy tests of geometry/ and gallery/: a separate executable (few translation
# units, lean builds on 2 cores). Files are *.geo.cpp so the main test glob skips them.
find_package(doctest REQUIRED)
include(doctest)

file(GLOB SCANPLAN_GEOMETRY_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.geo.cpp)
add_executable(scanplan_geometry_tests main.cpp ${SCANPLAN_GEOMETRY_TEST_SOURCES})
target_link_libraries(scanplan_geometry_tests PRIVATE scanplan::geometry scanplan::gallery scanplan::io scanplan::survey_io scanplan::scan scanplan::refine doctest::doctest scanplan_warnings)
target_compile_definitions(scanplan_geometry_tests PRIVATE
  SCANPLAN_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
doctest_discover_tests(scanplan_geometry_tests ADD_LABELS 1)
