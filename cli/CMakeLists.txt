add_executable(gapless main.cpp)
target_link_libraries(gapless PRIVATE gapless_core)
