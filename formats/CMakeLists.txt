# The formats: problem files in and results out (JSON), PNG pictures (PLplot). Internal to the
# project: the drivers, the program and the tests link it. Public headers in include/formats,
# included as "formats/<name>.hpp"; png_page.hpp is private to the pictures.
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
add_library(kirchhoff_formats STATIC
  problem_io.cpp
  result_json.cpp
  plot_rods.cpp
  plot_map.cpp
  plot_3d.cpp
)
target_include_directories(kirchhoff_formats PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# PLplot stays private: no public header of the formats includes <plplot.h>.
target_link_libraries(kirchhoff_formats PUBLIC kirchhoff::kirchhoff nlohmann_json::nlohmann_json
                      PRIVATE PkgConfig::PLPLOT)
target_compile_options(kirchhoff_formats PRIVATE ${KIRCHHOFF_WARNINGS})
