add_executable(gapless_bench bench_fill.cpp)
target_link_libraries(gapless_bench PRIVATE gapless_internal)
get_filename_component(GAPLESS_DEFAULT_DATA ${CMAKE_SOURCE_DIR}/../shared/data ABSOLUTE)
target_compile_definitions(gapless_bench PRIVATE GAPLESS_DEFAULT_DATA="${GAPLESS_DEFAULT_DATA}")

add_executable(gapless_bench_tables bench_tables.cpp)
target_link_libraries(gapless_bench_tables PRIVATE gapless_internal)
target_compile_definitions(gapless_bench_tables PRIVATE GAPLESS_DEFAULT_DATA="${GAPLESS_DEFAULT_DATA}")

# Accuracy benchmark: markdown tables on stdout, SVG figures into
# argv[1] (default docs/figures of the checkout).
find_package(Threads REQUIRED)
add_executable(gapless_bench_accuracy bench_accuracy.cpp svg_plot.cpp)
target_link_libraries(gapless_bench_accuracy PRIVATE gapless_internal Threads::Threads)
target_compile_definitions(gapless_bench_accuracy PRIVATE
  GAPLESS_DEFAULT_DATA="${GAPLESS_DEFAULT_DATA}" GAPLESS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(gapless_bench_speed bench_speed.cpp)
target_link_libraries(gapless_bench_speed PRIVATE gapless_internal)
target_compile_definitions(gapless_bench_speed PRIVATE GAPLESS_DEFAULT_DATA="${GAPLESS_DEFAULT_DATA}")

# Text speed: parse and write MB/s of the TRC and CSV readers and writers
# (docs/speed.md, "Reading and writing text").
add_executable(gapless_bench_text bench_text.cpp)
target_link_libraries(gapless_bench_text PRIVATE gapless_internal)
target_compile_definitions(gapless_bench_text PRIVATE GAPLESS_DEFAULT_DATA="${GAPLESS_DEFAULT_DATA}")
