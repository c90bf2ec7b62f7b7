# Benchmarks (built with -DSCANPLAN_BUILD_BENCH=ON).
add_subdirectory(geometry)
add_subdirectory(plan)
