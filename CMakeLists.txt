cmake_minimum_required(VERSION 3.25)
project(kirchhoff VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Static Kirchhoff rods in closed form (Shu & Weber), boundary-value solvers")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# The library's own code builds in GNU mode (gnu++20), where Boost.Math uses __float128 for
# Binary128. Users need not: the public headers are standard C++20 (-std=c++20 -pedantic, tested
# by the test package_pkgconfig); only <kirchhoff/binary128.hpp> asks for GNU mode.
set(CMAKE_CXX_EXTENSIONS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# A project that adds this one with add_subdirectory gets the library only.
option(KIRCHHOFF_BUILD_TESTS "Build the GoogleTest suites" ${PROJECT_IS_TOP_LEVEL})
option(KIRCHHOFF_BUILD_BENCH "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(KIRCHHOFF_BUILD_CLI "Build the kirchhoff program" ${PROJECT_IS_TOP_LEVEL})
option(KIRCHHOFF_BUILD_DOCS "The docs target: the API reference by Doxygen" ${PROJECT_IS_TOP_LEVEL})
option(KIRCHHOFF_WITH_MPI "Split ensembles (basin, scene) across MPI ranks (OpenMPI), when found" ON)

# Sanitizers over the whole build (every target, tests included), e.g.
# -DKIRCHHOFF_SANITIZE="address;undefined" (gcc or clang); scripts/check-reliability.sh uses it.
# UBSan findings abort (-fno-sanitize-recover); suppressions of third-party reports: tests/sanitizer/.
set(KIRCHHOFF_SANITIZE "" CACHE STRING "Sanitizers for every target, e.g. address;undefined")
# libFuzzer targets (tests/fuzz): clang only; every target then has coverage, ASan and UBSan.
option(KIRCHHOFF_FUZZ "Build the libFuzzer targets of tests/fuzz (clang)" OFF)
if(KIRCHHOFF_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "KIRCHHOFF_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
  endif()
  set(KIRCHHOFF_SANITIZE "fuzzer-no-link;address;undefined")
endif()
# clang (the fuzz build) has __float128 but neither GCC's <quadmath.h> on its include path nor
# Boost.Math's float128 switch (set for GCC only): both given here, so that the library is the
# same code, Binary128 included, under either compiler.
if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  execute_process(COMMAND gcc -print-file-name=include OUTPUT_VARIABLE gcc_include OUTPUT_STRIP_TRAILING_WHITESPACE)
  find_file(KIRCHHOFF_QUADMATH_H quadmath.h PATHS ${gcc_include} NO_DEFAULT_PATH REQUIRED)
  file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/quadmath-include)
  file(CREATE_LINK ${KIRCHHOFF_QUADMATH_H} ${PROJECT_BINARY_DIR}/quadmath-include/quadmath.h SYMBOLIC)
  include_directories(SYSTEM ${PROJECT_BINARY_DIR}/quadmath-include)
  add_compile_definitions(BOOST_MATH_USE_FLOAT128)
endif()
if(KIRCHHOFF_SANITIZE)
  list(JOIN KIRCHHOFF_SANITIZE "," kirchhoff_sanitizers)
  # -g1: line tables for the reports' stack traces, at little compile time.
  set(KIRCHHOFF_SANITIZE_FLAGS -fsanitize=${kirchhoff_sanitizers} -fno-omit-frame-pointer -g1)
  if("undefined" IN_LIST KIRCHHOFF_SANITIZE)
    list(APPEND KIRCHHOFF_SANITIZE_FLAGS -fno-sanitize-recover=undefined)
  endif()
  add_compile_options(${KIRCHHOFF_SANITIZE_FLAGS})
  add_link_options(-fsanitize=${kirchhoff_sanitizers})
endif()

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Ceres REQUIRED)
find_package(GSL REQUIRED)
include(kirchhoffLibraries)
kirchhoff_import_public_libraries()  # kirchhoff::mpfr, kirchhoff::gmp, kirchhoff::quadmath
# Arb: the fast MPFR path's atan2 and sin-cos (src/mpfr_fast.cpp); also the tests' oracle.
kirchhoff_import_library(arb NAMES flint-arb arb HEADER arb.h PATH_SUFFIX flint)
kirchhoff_import_library(flint NAMES flint)

# Warnings as errors in the project's own code only (gcc, the compiler of record; the clang
# fuzz build keeps the warnings but not as errors).
# -Wno-restrict: GCC 12 false positive inside Boost.Multiprecision's mpfr str() (inlined into our code).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set(KIRCHHOFF_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-psabi -Wno-restrict)
else()
  set(KIRCHHOFF_WARNINGS -Wall -Wextra -Wpedantic -Wno-psabi)
endif()

# The layers, bottom-up; each folder is one target and links only the folders above it here:
#   library  include/kirchhoff + src   kirchhoff_lib (kirchhoff::kirchhoff), kirchhoff_binary128
#   formats  formats/                  kirchhoff_formats: problem files, result JSON, PNG pictures
#   drivers  ensembles/ precision/     kirchhoff_ensembles, kirchhoff_precision,
#            bench/cases/              kirchhoff_bench_cases
#   program  cli/                      kirchhoff_cli (build/kirchhoff)
# then the tests, the fuzz targets and the benchmarks. scripts/check-layers.sh checks the order.
add_subdirectory(src)
if(KIRCHHOFF_BUILD_CLI)
  add_subdirectory(formats)
  add_subdirectory(ensembles)
  add_subdirectory(precision)
endif()
if(KIRCHHOFF_BUILD_CLI OR KIRCHHOFF_BUILD_BENCH)
  add_subdirectory(bench/cases)
endif()
if(KIRCHHOFF_BUILD_CLI)
  add_subdirectory(cli)
endif()
if(KIRCHHOFF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KIRCHHOFF_BUILD_CLI AND (KIRCHHOFF_BUILD_TESTS OR KIRCHHOFF_FUZZ))
  add_subdirectory(tests/fuzz)
endif()
if(KIRCHHOFF_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# The API reference of include/kirchhoff (not detail/): `cmake --build build --target docs`
# writes build/docs/html, then checks that the API's types are documented member by member
# (docs/Doxyfile-api.in). Doxygen's warnings are errors; the ctest test `docs` runs the target.
if(KIRCHHOFF_BUILD_DOCS)
  find_package(Doxygen REQUIRED)
  foreach(doxyfile Doxyfile Doxyfile-api)
    configure_file(docs/${doxyfile}.in ${CMAKE_CURRENT_BINARY_DIR}/${doxyfile} @ONLY)
  endforeach()
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/docs/api-check)
  add_custom_target(docs
    COMMAND Doxygen::doxygen ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile
    COMMAND Doxygen::doxygen ${CMAKE_CURRENT_BINARY_DIR}/Doxyfile-api
    COMMENT "API reference (Doxygen)" VERBATIM)
  if(KIRCHHOFF_BUILD_TESTS)
    add_test(NAME docs COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target docs)
    set_tests_properties(docs PROPERTIES LABELS unit)
  endif()
endif()

# The installed package: find_package(kirchhoff 0.1) gives kirchhoff::kirchhoff and
# kirchhoff::binary128; pkg-config gives kirchhoff and kirchhoff-binary128 (relocatable).
include(CMakePackageConfigHelpers)
install(DIRECTORY include/kirchhoff DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT kirchhoffTargets NAMESPACE kirchhoff:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kirchhoff)
configure_package_config_file(cmake/kirchhoffConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/kirchhoffConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kirchhoff)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/kirchhoffConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/kirchhoffConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/kirchhoffConfigVersion.cmake
              cmake/kirchhoffLibraries.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kirchhoff)
# The .pc files find the prefix from their own directory (${pcfiledir}), so the tree relocates.
file(RELATIVE_PATH KIRCHHOFF_PC_PREFIX_FROM_PCDIR "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
foreach(pc kirchhoff kirchhoff-binary128)
  configure_file(cmake/${pc}.pc.in ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/${pc}.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()
