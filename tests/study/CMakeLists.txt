# Long studies: random problems of every kind, basin grids, precision ladders (minutes each):
# `ctest -L study`.
kirchhoff_add_test(test_robustness LABELS study SOURCES test_robustness.cpp)
if(TARGET kirchhoff_ensembles)
  kirchhoff_add_test(test_basin_grids LABELS study EXAMPLES SOURCES test_basin_grids.cpp)
  target_link_libraries(test_basin_grids PRIVATE kirchhoff_ensembles kirchhoff_formats)
endif()
if(TARGET kirchhoff_precision)
  kirchhoff_add_test(test_precision_study LABELS study mpfr SOURCES test_precision_study.cpp)
  target_link_libraries(test_precision_study PRIVATE kirchhoff_precision)
endif()
