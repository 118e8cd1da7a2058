cmake_minimum_required(VERSION 3.16)
project(gapless VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

if(EMSCRIPTEN)
  # Under the Emscripten toolchain find_package only searches the sysroot.
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES /usr/include/eigen3)
else()
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
endif()

add_subdirectory(core)

if(EMSCRIPTEN)
  add_subdirectory(wasm)
else()
  add_subdirectory(cli)
  add_subdirectory(bench)
  enable_testing()
  add_subdirectory(tests)
endif()
