cmake_minimum_required(VERSION 3.25)
project(kirchhoff VERSION 0.1.0 LANGUAGES C CXX
        DESCRIPTION "Static Kirchhoff rods in closed form (Shu & Weber), boundary-value solvers")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS ON)  # gnu++20: __float128 literals for Boost's float128
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KIRCHHOFF_BUILD_TESTS "Build the GoogleTest suites" ON)
option(KIRCHHOFF_BUILD_BENCH "Build the Google Benchmark suite" ON)
option(KIRCHHOFF_BUILD_CLI "Build the kirchhoff program" ON)

include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(Ceres REQUIRED)
find_package(GSL REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MPFR REQUIRED IMPORTED_TARGET mpfr)
find_library(GMP_LIBRARY gmp REQUIRED)
find_library(QUADMATH_LIBRARY NAMES quadmath libquadmath.so.0 REQUIRED)
# Arb: the fast MPFR path's atan2 and sin-cos (src/mpfr_fast.cpp); also the tests' oracle.
find_library(ARB_LIBRARY NAMES flint-arb arb REQUIRED)
find_library(FLINT_LIBRARY flint REQUIRED)
find_path(ARB_INCLUDE_DIR arb.h PATH_SUFFIXES flint REQUIRED)

# Warnings as errors in the project's own code only.
# -Wno-restrict: GCC 12 false positive inside Boost.Multiprecision's mpfr str() (inlined into our code).
set(KIRCHHOFF_WARNINGS -Wall -Wextra -Wpedantic -Werror -Wno-psabi -Wno-restrict)

add_subdirectory(src)
add_subdirectory(precision)
if(KIRCHHOFF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(KIRCHHOFF_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Package config: find_package(kirchhoff) gives kirchhoff::kirchhoff.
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
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/kirchhoff)
