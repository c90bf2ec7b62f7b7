# scanplan: header-only C++20 library for planning terrestrial laser-scanning
# surveys, with its own LP / branch-and-cut engine. One INTERFACE target per layer.
cmake_minimum_required(VERSION 3.20)
project(scanplan VERSION 0.1.0 LANGUAGES CXX)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(SCANPLAN_TOP_LEVEL ON)
else()
  set(SCANPLAN_TOP_LEVEL OFF)
endif()
option(SCANPLAN_BUILD_TESTS "Build the unit tests" ${SCANPLAN_TOP_LEVEL})
option(SCANPLAN_BUILD_CLI "Build the scanplan command-line program" ${SCANPLAN_TOP_LEVEL})
option(SCANPLAN_BUILD_EXAMPLES "Build the examples" ${SCANPLAN_TOP_LEVEL})
option(SCANPLAN_BUILD_BENCH "Build the benchmarks" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(Boost 1.74 REQUIRED) # Boost.Graph (header-only parts) for graph/

# scanplan_add_layer(<name> DEPENDS <targets...>): an INTERFACE target
# scanplan::<name> over include/, exported under that name.
function(scanplan_add_layer name)
  cmake_parse_arguments(ARG "" "" "DEPENDS" ${ARGN})
  add_library(scanplan_${name} INTERFACE)
  add_library(scanplan::${name} ALIAS scanplan_${name})
  set_target_properties(scanplan_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(scanplan_${name} INTERFACE
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(scanplan_${name} INTERFACE cxx_std_20)
  if(ARG_DEPENDS)
    target_link_libraries(scanplan_${name} INTERFACE ${ARG_DEPENDS})
  endif()
  set_property(GLOBAL APPEND PROPERTY SCANPLAN_LAYERS scanplan_${name})
  # The layer rule for scripts/check-layers.sh: "<layer> <scanplan layers> | <libraries>".
  set(_layers "")
  set(_libraries "")
  foreach(dep IN LISTS ARG_DEPENDS)
    if(dep MATCHES "^scanplan_(.+)$")
      list(APPEND _layers ${CMAKE_MATCH_1})
    elseif(dep MATCHES "^Eigen3::")
      list(APPEND _libraries Eigen)
    elseif(dep MATCHES "^ZLIB::")
      list(APPEND _libraries zlib)
    elseif(dep MATCHES "^Boost::")
      list(APPEND _libraries Boost)
    elseif(dep MATCHES "^CGAL::")
      list(APPEND _libraries CGAL)
    elseif(dep MATCHES "^nlohmann_json::")
      list(APPEND _libraries nlohmann_json)
    elseif(dep MATCHES "^NLopt::")
      list(APPEND _libraries NLopt)
    else()
      message(FATAL_ERROR "scanplan_add_layer(${name}): no layer-check name for dependency ${dep}")
    endif()
  endforeach()
  list(JOIN _layers " " _layers)
  list(JOIN _libraries " " _libraries)
  set_property(GLOBAL APPEND_STRING PROPERTY SCANPLAN_LAYER_RULES "${name} ${_layers} | ${_libraries}\n")
endfunction()

scanplan_add_layer(core)
scanplan_add_layer(lp DEPENDS scanplan_core Eigen3::Eigen)
scanplan_add_layer(mip DEPENDS scanplan_lp)
scanplan_add_layer(model DEPENDS scanplan_mip)
scanplan_add_layer(io DEPENDS scanplan_model ZLIB::ZLIB)
scanplan_add_layer(graph DEPENDS scanplan_model Boost::headers)
include(cmake/scanplan_geometry.cmake) # scanplan::geometry: CGAL, the scene reader
# scan/ plans over geometry::scene_geometry, which is plain data (no CGAL needed).
scanplan_add_layer(scan DEPENDS scanplan_graph)
# survey_io/: the survey's files (scenes, footprints, plans), read and written over geometry and scan.
scanplan_add_layer(survey_io DEPENDS scanplan_io scanplan_scan scanplan_geometry nlohmann_json::nlohmann_json)
# gallery/: the art-gallery model (exact visibility from geometry; a model/ instantiation).
scanplan_add_layer(gallery DEPENDS scanplan_geometry scanplan_model)
include(cmake/scanplan_refine.cmake) # scanplan::refine: off-grid refinement (NLopt)
scanplan_add_layer(scanplan DEPENDS scanplan_io scanplan_survey_io scanplan_graph scanplan_geometry scanplan_scan scanplan_gallery scanplan_refine)

get_property(_rules GLOBAL PROPERTY SCANPLAN_LAYER_RULES)
file(WRITE ${PROJECT_BINARY_DIR}/scanplan_layers.txt "${_rules}")

# --- install and find_package(scanplan) -------------------------------------
include(CMakePackageConfigHelpers)
get_property(_layers GLOBAL PROPERTY SCANPLAN_LAYERS)
install(TARGETS ${_layers} EXPORT scanplanTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT scanplanTargets NAMESPACE scanplan:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanplan)
configure_package_config_file(cmake/scanplanConfig.cmake.in
  ${PROJECT_BINARY_DIR}/scanplanConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanplan)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/scanplanConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/scanplanConfig.cmake ${PROJECT_BINARY_DIR}/scanplanConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/scanplan)

# Warnings for the project's own programs (not propagated to users).
add_library(scanplan_warnings INTERFACE)
target_compile_options(scanplan_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(SCANPLAN_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(SCANPLAN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(SCANPLAN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(SCANPLAN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
