# bench/plan: the paper's Table 2 (TwoStep, OneStep, LocalSearch, LS+OneStep) and redundancy 1 vs 2.
add_executable(scanplan_bench_plan main.cpp)
target_link_libraries(scanplan_bench_plan PRIVATE scanplan::scan scanplan::geometry scanplan::io scanplan::survey_io scanplan_warnings)
target_compile_definitions(scanplan_bench_plan PRIVATE SCANPLAN_SCENES="${PROJECT_SOURCE_DIR}/tests/data/scenes")
