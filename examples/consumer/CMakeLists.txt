# A consumer of the installed package: find_package(kirchhoff) and link kirchhoff::kirchhoff.
cmake_minimum_required(VERSION 3.25)
project(kirchhoff_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_EXTENSIONS ON)
find_package(kirchhoff REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE kirchhoff::kirchhoff)
