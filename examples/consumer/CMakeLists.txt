# A user of kirchhoff in standard C++20 (no GNU extensions, warnings as errors), either of the
# installed package (find_package; set CMAKE_PREFIX_PATH to its prefix) or of the source tree
# (-DKIRCHHOFF_SOURCE_DIR=path: add_subdirectory). ctest builds it both ways (tests/CMakeLists.txt).
cmake_minimum_required(VERSION 3.25)
project(kirchhoff_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

set(KIRCHHOFF_SOURCE_DIR "" CACHE PATH "kirchhoff's source tree to add_subdirectory (empty: find_package)")
if(KIRCHHOFF_SOURCE_DIR)
  add_subdirectory(${KIRCHHOFF_SOURCE_DIR} kirchhoff)
else()
  find_package(kirchhoff 0.1 REQUIRED)
endif()

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kirchhoff::kirchhoff)
# -Wno-restrict: GCC 12 warns falsely inside std::string at -O3 where Boost.Multiprecision's str()
# is inlined (to_decimal_string of an Mpfr); the library's own build turns it off too.
target_compile_options(consumer PRIVATE -Wall -Wextra -Wpedantic -Werror -Wno-restrict)
