# bench/geometry: seconds per scene and per stage of the geometry pipeline.
add_executable(scanplan_bench_geometry main.cpp)
target_link_libraries(scanplan_bench_geometry PRIVATE scanplan::geometry scanplan::survey_io scanplan_warnings)
target_compile_definitions(scanplan_bench_geometry PRIVATE SCANPLAN_SCENES="${PROJECT_SOURCE_DIR}/tests/data/scenes")
