# One way of using kirchhoff, run by ctest (tests/CMakeLists.txt) as `cmake -D... -P consumer.cmake`:
#   MODE=install       a fresh install of the build tree BINARY_DIR into PREFIX (the fixture),
#                      its exported targets checked for paths of this machine;
#   MODE=cmake         examples/consumer against PREFIX with find_package(kirchhoff 0.1);
#   MODE=pkgconfig     examples/consumer/main.cpp by plain CXX -std=c++20 -pedantic (the warnings
#                      of examples/consumer/CMakeLists.txt) and
#                      `pkg-config --cflags --libs kirchhoff` from PREFIX, after checking that
#                      the headers it includes are none of Ceres, GSL or quadmath;
#   MODE=subdirectory  examples/consumer with add_subdirectory(SOURCE_DIR).
# Each builds in a fresh WORK_DIR, runs the consumer (it exits 0 when its solves converge) and
# fails on any error. Also given: CXX, BUILD_TYPE, LAUNCHER (compiler launcher, may be empty),
# FLAGS (compile and link flags of the consumer: the sanitizers of a KIRCHHOFF_SANITIZE build).
cmake_minimum_required(VERSION 3.25)

function(run)
  execute_process(COMMAND ${ARGN} COMMAND_ERROR_IS_FATAL ANY)
endfunction()

set(consumer_source ${SOURCE_DIR}/examples/consumer)
if(MODE STREQUAL "install")
  file(REMOVE_RECURSE ${PREFIX})
  run(${CMAKE_COMMAND} --install ${BINARY_DIR} --prefix ${PREFIX})
  # The exported targets name their dependencies as targets, never by a path of this machine.
  file(GLOB targets ${PREFIX}/${LIBDIR}/cmake/kirchhoff/kirchhoffTargets*.cmake)
  foreach(file ${targets})
    file(STRINGS ${file} usage REGEX "INTERFACE_(LINK_LIBRARIES|INCLUDE_DIRECTORIES|COMPILE_OPTIONS)")
    foreach(line ${usage})
      string(REPLACE "\${_IMPORT_PREFIX}/" "" line "${line}")
      if(line MATCHES "/")
        message(FATAL_ERROR "${file} names a path: ${line}")
      endif()
    endforeach()
  endforeach()
  if(EXISTS ${PREFIX}/bin/kirchhoff)  # the installed program finds the installed library
    run(${PREFIX}/bin/kirchhoff --help OUTPUT_QUIET)
  endif()
  return()
endif()

file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR})
set(configure ${CMAKE_COMMAND} -S ${consumer_source} -B ${WORK_DIR} -DCMAKE_BUILD_TYPE=${BUILD_TYPE}
              -DCMAKE_CXX_COMPILER=${CXX} -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
if(FLAGS)
  list(JOIN FLAGS " " flags_text)
  list(APPEND configure "-DCMAKE_CXX_FLAGS=${flags_text}")
endif()
if(MODE STREQUAL "cmake")
  run(${configure} -DCMAKE_PREFIX_PATH=${PREFIX})
  run(${CMAKE_COMMAND} --build ${WORK_DIR})
elseif(MODE STREQUAL "subdirectory")
  run(${configure} -DKIRCHHOFF_SOURCE_DIR=${SOURCE_DIR})
  run(${CMAKE_COMMAND} --build ${WORK_DIR} --parallel 2)
elseif(MODE STREQUAL "pkgconfig")
  find_program(PKG_CONFIG pkg-config REQUIRED)
  set(ENV{PKG_CONFIG_PATH} ${PREFIX}/${LIBDIR}/pkgconfig)
  foreach(what cflags libs)
    execute_process(COMMAND ${PKG_CONFIG} --${what} kirchhoff OUTPUT_VARIABLE ${what}
                    OUTPUT_STRIP_TRAILING_WHITESPACE COMMAND_ERROR_IS_FATAL ANY)
    separate_arguments(${what} UNIX_COMMAND "${${what}}")
  endforeach()
  # The public headers pull in neither Ceres, GSL nor quadmath.
  execute_process(COMMAND ${CXX} -std=c++20 ${cflags} -M ${consumer_source}/main.cpp
                  OUTPUT_VARIABLE headers COMMAND_ERROR_IS_FATAL ANY)
  if(headers MATCHES "[^ ]*(/ceres/|/gsl/|quadmath|float128)[^ ]*")
    message(FATAL_ERROR "<kirchhoff/kirchhoff.hpp> includes ${CMAKE_MATCH_0}")
  endif()
  run(${CXX} -std=c++20 -pedantic -Wall -Wextra -Werror -Wno-restrict -O3 ${FLAGS} ${cflags} ${consumer_source}/main.cpp
      -o ${WORK_DIR}/consumer ${libs} -Wl,-rpath,${PREFIX}/${LIBDIR})
else()
  message(FATAL_ERROR "MODE must be install, cmake, pkgconfig or subdirectory, not '${MODE}'")
endif()
run(${WORK_DIR}/consumer)
