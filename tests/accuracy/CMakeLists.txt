# Errors against independent references: the Arb oracle (rigorous balls), the 40-digit table of
# tests/data, the Taylor integration at twice the precision: `ctest -L accuracy`.
kirchhoff_add_test(test_elliptic LABELS accuracy SOURCES test_elliptic.cpp)
kirchhoff_add_test(test_elliptic_mpfr LABELS accuracy mpfr SOURCES test_elliptic_mpfr.cpp)
kirchhoff_add_test(test_reference_table LABELS accuracy SOURCES test_reference_table.cpp)
target_compile_definitions(test_reference_table PRIVATE KIRCHHOFF_TEST_DATA="${PROJECT_SOURCE_DIR}/tests/data")
kirchhoff_add_test(test_accuracy LABELS accuracy mpfr SOURCES test_accuracy.cpp)
kirchhoff_add_test(test_separatrix LABELS accuracy mpfr SOURCES test_separatrix.cpp)
kirchhoff_add_test(test_turning_points LABELS accuracy mpfr SOURCES test_turning_points.cpp)
