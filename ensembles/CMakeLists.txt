# The ensemble drivers (internal to the program): the runner (OpenMP threads, MPI ranks, journal),
# basins of convergence, continuation of branches, scenes of many rods. Public headers in
# include/ensembles, included as "ensembles/<name>.hpp"; table_text.hpp is private to the drivers.
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(nlohmann_json 3 REQUIRED)
add_library(kirchhoff_ensembles STATIC runner.cpp output_file.cpp basin.cpp scene.cpp continuation.cpp)
target_include_directories(kirchhoff_ensembles PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kirchhoff_ensembles PUBLIC kirchhoff::kirchhoff kirchhoff::binary128 kirchhoff_formats
                      nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX)
target_compile_options(kirchhoff_ensembles PRIVATE ${KIRCHHOFF_WARNINGS})
if(KIRCHHOFF_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    target_link_libraries(kirchhoff_ensembles PUBLIC MPI::MPI_CXX)
    target_compile_definitions(kirchhoff_ensembles PRIVATE KIRCHHOFF_HAVE_MPI)
    set(KIRCHHOFF_HAVE_MPI ON CACHE INTERNAL "the ensembles are built with MPI")
  else()
    message(STATUS "kirchhoff: MPI not found, ensembles run on one rank")
    set(KIRCHHOFF_HAVE_MPI OFF CACHE INTERNAL "the ensembles are built with MPI")
  endif()
endif()
