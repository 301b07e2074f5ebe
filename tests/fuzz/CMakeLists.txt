# Fuzz targets (fuzz_targets.hpp). Their bodies are a library of their own, linked by the
# GoogleTest replay of tests/fuzz/regressions (tests/unit/test_fuzz_regressions.cpp, any compiler)
# and, with -DKIRCHHOFF_FUZZ=ON (clang), by one libFuzzer program per target:
#   build-san/tests/fuzz/fuzz_{reader,closed_form,solve} CORPUS_DIR -max_total_time=60
# scripts/check-reliability.sh builds and runs them on the seeds of make_seeds.py.
add_library(kirchhoff_fuzz_targets STATIC fuzz_targets.cpp)
target_include_directories(kirchhoff_fuzz_targets PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(kirchhoff_fuzz_targets PUBLIC kirchhoff_formats kirchhoff_ensembles)
target_compile_options(kirchhoff_fuzz_targets PRIVATE ${KIRCHHOFF_WARNINGS})

if(KIRCHHOFF_FUZZ)
  foreach(target reader closed_form solve)
    add_executable(fuzz_${target} fuzz_main.cpp)
    target_compile_definitions(fuzz_${target} PRIVATE KIRCHHOFF_FUZZ_TARGET=${target})
    target_link_libraries(fuzz_${target} PRIVATE kirchhoff_fuzz_targets)
    target_compile_options(fuzz_${target} PRIVATE ${KIRCHHOFF_WARNINGS} -fsanitize=fuzzer)
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
  endforeach()
endif()
