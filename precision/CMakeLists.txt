# Precision studies (issue 8): the study driver behind `kirchhoff precision` and the hard-case
# ladder (internal; the CLI and tests/test_precision_study link it).
add_library(kirchhoff_precision STATIC precision_study.cpp ladder.cpp)
target_include_directories(kirchhoff_precision PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(kirchhoff_precision PUBLIC kirchhoff::kirchhoff kirchhoff::binary128)
target_compile_options(kirchhoff_precision PRIVATE ${KIRCHHOFF_WARNINGS})
