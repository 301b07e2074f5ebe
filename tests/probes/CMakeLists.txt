# Measurements that print and assert nothing: not tests, so not run by ctest and not built by
# default. Build one with `cmake --build build --target <name>`; each file's header says what it
# prints and how to run it.
if(TARGET kirchhoff_ensembles AND TARGET kirchhoff_formats)
  add_executable(multiple_shooting_probe EXCLUDE_FROM_ALL multiple_shooting_probe.cpp)
  set_target_properties(multiple_shooting_probe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_include_directories(multiple_shooting_probe PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(multiple_shooting_probe PRIVATE kirchhoff_ensembles kirchhoff_formats)
  target_compile_options(multiple_shooting_probe PRIVATE ${KIRCHHOFF_WARNINGS})
  target_compile_definitions(multiple_shooting_probe PRIVATE KIRCHHOFF_EXAMPLES="${PROJECT_SOURCE_DIR}/examples")
endif()
