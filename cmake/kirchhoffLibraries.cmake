# Imported targets kirchhoff::<name> for the libraries that have no CMake package of their own
# (MPFR, GMP, libquadmath; Arb and FLINT inside the build). The build and the installed
# kirchhoffConfig.cmake both create them here, so that the exported targets name these targets
# and no path of the build machine.
include_guard(GLOBAL)

# kirchhoff_import_library(name NAMES lib... [HEADER file.h [PATH_SUFFIX dir]]): finds the library
# (and the directory of HEADER) and defines the global imported target kirchhoff::<name>, once.
function(kirchhoff_import_library name)
  cmake_parse_arguments(ARG "" "HEADER;PATH_SUFFIX" "NAMES" ${ARGN})
  if(TARGET kirchhoff::${name})
    return()
  endif()
  find_library(KIRCHHOFF_${name}_LIBRARY NAMES ${ARG_NAMES} REQUIRED)
  add_library(kirchhoff::${name} UNKNOWN IMPORTED GLOBAL)
  set_target_properties(kirchhoff::${name} PROPERTIES IMPORTED_LOCATION "${KIRCHHOFF_${name}_LIBRARY}")
  if(ARG_HEADER)
    find_path(KIRCHHOFF_${name}_INCLUDE_DIR ${ARG_HEADER} PATH_SUFFIXES ${ARG_PATH_SUFFIX} REQUIRED)
    set_target_properties(kirchhoff::${name} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${KIRCHHOFF_${name}_INCLUDE_DIR}")
  endif()
endfunction()

# What a user of the installed library links: MPFR and GMP (the public headers call MPFR inline)
# and, for <kirchhoff/binary128.hpp>, libquadmath.
macro(kirchhoff_import_public_libraries)
  kirchhoff_import_library(mpfr NAMES mpfr HEADER mpfr.h)
  kirchhoff_import_library(gmp NAMES gmp)
  kirchhoff_import_library(quadmath NAMES quadmath libquadmath.so.0)
endmacro()
