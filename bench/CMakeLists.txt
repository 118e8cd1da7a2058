add_executable(gapless_bench bench_fill.cpp)
target_link_libraries(gapless_bench PRIVATE gapless_core)
get_filename_component(GAPLESS_DEFAULT_DATA ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
target_compile_definitions(gapless_bench PRIVATE GAPLESS_DEFAULT_DATA="${GAPLESS_DEFAULT_DATA}")

add_executable(gapless_bench_tables bench_tables.cpp)
target_link_libraries(gapless_bench_tables PRIVATE gapless_core)
target_compile_definitions(gapless_bench_tables PRIVATE GAPLESS_DEFAULT_DATA="${GAPLESS_DEFAULT_DATA}")
