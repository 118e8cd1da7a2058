# Pure C++17 + Eigen: no Emscripten header may appear here.
file(GLOB GAPLESS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(gapless_core STATIC ${GAPLESS_CORE_SOURCES})
target_include_directories(gapless_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gapless_core PUBLIC Eigen3::Eigen)
# errno is never read: lets the compiler vectorise sqrt in the distance loops.
target_compile_options(gapless_core PRIVATE -fno-math-errno)
if(EMSCRIPTEN)
  target_compile_options(gapless_core PUBLIC -fexceptions)
else()
  target_compile_options(gapless_core PRIVATE -Wall -Wextra)
endif()
