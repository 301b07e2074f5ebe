# Precision studies: the study driver behind `kirchhoff precision` and the hard-case ladder
# (internal; the program and the tests link it). Public headers in include/precision, included as
# "precision/<name>.hpp".
add_library(kirchhoff_precision STATIC precision_study.cpp ladder.cpp)
target_include_directories(kirchhoff_precision PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(kirchhoff_precision PUBLIC kirchhoff::kirchhoff kirchhoff::binary128)
target_compile_options(kirchhoff_precision PRIVATE ${KIRCHHOFF_WARNINGS})
