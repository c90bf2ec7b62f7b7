# The scanplan command-line program (planner, LP/MIP solver front end).
find_package(nlohmann_json 3 REQUIRED)
# PROJ (Debian libproj-dev) only here, at the CLI edge: --crs checks, GPX's WGS 84 (crs.cpp).
find_package(PROJ CONFIG REQUIRED)
add_executable(scanplan_cli main.cpp crs.cpp plan_outputs.cpp)
set_target_properties(scanplan_cli PROPERTIES OUTPUT_NAME scanplan RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(scanplan_cli PRIVATE scanplan::scanplan scanplan::geometry nlohmann_json::nlohmann_json PROJ::proj scanplan_warnings)
install(TARGETS scanplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The scene `scanplan plan` uses when given none (the README's first command).
target_compile_definitions(scanplan_cli PRIVATE SCANPLAN_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/examples/scenes/small_office.geojson")
