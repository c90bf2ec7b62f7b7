# The scanplan command-line program (planner, LP/MIP solver front end).
find_package(nlohmann_json 3 REQUIRED)
# PROJ (Debian libproj-dev) only here, at the CLI edge: --crs checks, GPX's WGS 84 (crs.cpp).
# crs.cpp opens it by its soname on first use (dlopen) instead of linking it: PROJ brings
# about forty shared libraries (curl, gnutls, sqlite, tiff, ...) whose loading cost every
# command 10 ms of start-up, also those that never touch a CRS (solve, tsp).
find_package(PROJ CONFIG REQUIRED)
add_executable(scanplan_cli main.cpp crs.cpp plan_outputs.cpp)
set_target_properties(scanplan_cli PROPERTIES OUTPUT_NAME scanplan RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
target_link_libraries(scanplan_cli PRIVATE scanplan::scanplan scanplan::geometry nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS} scanplan_warnings)
target_include_directories(scanplan_cli PRIVATE $<TARGET_PROPERTY:PROJ::proj,INTERFACE_INCLUDE_DIRECTORIES>)
set_source_files_properties(crs.cpp PROPERTIES COMPILE_DEFINITIONS "SCANPLAN_PROJ_LIBRARY=\"$<TARGET_SONAME_FILE_NAME:PROJ::proj>\"")
install(TARGETS scanplan_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The scene `scanplan plan` uses when given none (the README's first command).
target_compile_definitions(scanplan_cli PRIVATE SCANPLAN_DEFAULT_SCENE="${PROJECT_SOURCE_DIR}/examples/scenes/small_office.geojson")
