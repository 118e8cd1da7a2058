# Pure C++17 + Eigen: no Emscripten header may appear here.
file(GLOB GAPLESS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gapless_core STATIC ${GAPLESS_CORE_SOURCES})
target_include_directories(gapless_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gapless_core PUBLIC Eigen3::Eigen)
# errno is never read: lets the compiler vectorise sqrt in the distance loops.
target_compile_options(gapless_core PRIVATE -fno-math-errno)
if(EMSCRIPTEN)
  target_compile_options(gapless_core PUBLIC -fexceptions)
  # The format readers' header and layout logic is branchy code that runs
  # once per file, and the fill's bookkeeping (auto's choice, validation's
  # planning and scoring, the dispatcher) runs once per gap: optimised for
  # size they keep the module inside its 600 KB budget. The per-cell loops
  # (text_util.cpp) and the numerical work (pca_fill, donor_fill,
  # gram_cache, Eigen) stay at -O3.
  set_source_files_properties(
    c3d_reader.cpp c3d_writer.cpp csv_layout.cpp csv_reader.cpp csv_writer.cpp
    motive_reader.cpp motive_writer.cpp qualisys_reader.cpp qualisys_writer.cpp
    trc_reader.cpp trc_writer.cpp io.cpp reader_util.cpp
    auto_fill.cpp fill_checks.cpp evaluate.cpp validate.cpp fill.cpp
    DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} PROPERTIES COMPILE_OPTIONS -Os)
else()
  target_compile_options(gapless_core PRIVATE -Wall -Wextra)
endif()
