# Packaging test: a consumer of an installed scanplan (scripts/packaging-test.sh
# installs it and configures this project with CMAKE_PREFIX_PATH).
cmake_minimum_required(VERSION 3.20)
project(scanplan_consumer LANGUAGES CXX)
option(CONSUMER_MIP_ONLY "Build only the program that needs scanplan::mip" OFF)

# scanplan::mip alone: only Eigen is searched. The script runs this part with
# CGAL, Boost, zlib and nlohmann_json made unfindable.
find_package(scanplan 0.1 REQUIRED COMPONENTS mip)
foreach(t CGAL::CGAL Boost::headers ZLIB::ZLIB nlohmann_json::nlohmann_json)
  if(TARGET ${t})
    message(FATAL_ERROR "find_package(scanplan COMPONENTS mip) brought in ${t}")
  endif()
endforeach()
add_executable(mip_only mip_only.cpp)
target_link_libraries(mip_only PRIVATE scanplan::mip)

if(NOT CONSUMER_MIP_ONLY)
  find_package(scanplan 0.1 REQUIRED) # every layer
  add_executable(everything everything.cpp)
  target_link_libraries(everything PRIVATE scanplan::scanplan)
endif()
