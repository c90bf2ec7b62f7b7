# Examples: each is compiled and run as a test, and quoted in docs/.
file(GLOB SCANPLAN_EXAMPLES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(src ${SCANPLAN_EXAMPLES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(example_${name} ${src})
  target_link_libraries(example_${name} PRIVATE scanplan::scanplan scanplan_warnings)
  target_compile_definitions(example_${name} PRIVATE SCANPLAN_EXAMPLE_DATA="${PROJECT_SOURCE_DIR}/tests/data"
    SCANPLAN_EXAMPLE_SCENES="${PROJECT_SOURCE_DIR}/examples/scenes")
  if(SCANPLAN_BUILD_TESTS)
    add_test(NAME example.${name} COMMAND example_${name})
    set_tests_properties(example.${name} PROPERTIES LABELS example)
  endif()
endforeach()
