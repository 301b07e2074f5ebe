# The library: templated headers plus compiled parts (explicit instantiations, GSL/Ceres glue).
# Shared, so that Ceres, GSL, Arb and libquadmath stay private: a user links it, MPFR and GMP.
add_library(kirchhoff_lib SHARED
  instantiations.cpp
  solver/pipeline.cpp
  solver/stage_table.cpp
  solver/validate_options.cpp
  solver/summary.cpp
  solver/rank.cpp
  solver/simplex_stage.cpp
  solver/ceres_stage.cpp
  solver/polish_stage.cpp
  solver/homotopy_stage.cpp
  solver/multiple_shooting_stage.cpp
  solver/restarts_stage.cpp
  solver/shooting_baseline.cpp
  accuracy.cpp
  problem.cpp
  ivp_gsl.cpp
  mpfr_fast.cpp
)
add_library(kirchhoff::kirchhoff ALIAS kirchhoff_lib)
set_target_properties(kirchhoff_lib PROPERTIES OUTPUT_NAME kirchhoff EXPORT_NAME kirchhoff
                      VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
target_include_directories(kirchhoff_lib PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kirchhoff_lib PUBLIC cxx_std_20)
target_link_libraries(kirchhoff_lib
  PUBLIC Eigen3::Eigen Boost::headers kirchhoff::mpfr kirchhoff::gmp
  # Arb (Debian's libflint-arb): the elementary functions of the fast MPFR path, in mpfr_fast.cpp.
  PRIVATE Ceres::ceres GSL::gsl kirchhoff::quadmath kirchhoff::arb kirchhoff::flint)
# -fno-semantic-interposition: calls inside the library bind locally (no interposition through
# the PLT), so that they inline as in a static library.
target_compile_options(kirchhoff_lib PRIVATE ${KIRCHHOFF_WARNINGS} -fno-semantic-interposition)

# <kirchhoff/binary128.hpp>: the library with libquadmath (compile in GNU mode).
add_library(kirchhoff_binary128 INTERFACE)
add_library(kirchhoff::binary128 ALIAS kirchhoff_binary128)
set_target_properties(kirchhoff_binary128 PROPERTIES EXPORT_NAME binary128)
target_link_libraries(kirchhoff_binary128 INTERFACE kirchhoff_lib kirchhoff::quadmath)

install(TARGETS kirchhoff_lib kirchhoff_binary128 EXPORT kirchhoffTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
