# Pure C++17 + Eigen: no Emscripten header may appear here.
#
#   include/gapless/  the public surface (trial, gaps, io, fill, options, report, evaluate)
#   src/io/           read_trial (sniffing) and the format readers and writers
#   src/fill/         the fill: entry, methods, auto, validation and the models
#   src/              options, report, evaluate, the trial model and gaps
#
# io and fill are compiled apart, each seeing only its own folder and the
# public headers: no fill source can include a format header.
set(GAPLESS_CORE ${CMAKE_CURRENT_SOURCE_DIR})
file(GLOB GAPLESS_IO_SOURCES CONFIGURE_DEPENDS ${GAPLESS_CORE}/src/io/*.cpp)
file(GLOB GAPLESS_FILL_SOURCES CONFIGURE_DEPENDS ${GAPLESS_CORE}/src/fill/*.cpp)
file(GLOB GAPLESS_BASE_SOURCES CONFIGURE_DEPENDS ${GAPLESS_CORE}/src/*.cpp)

# fast_float (Debian's libfast-float-dev, header-only) reads numbers, in the
# native and the wasm build. Under Emscripten /usr/include is not searched,
# and must not be (it holds glibc's headers): the build tree gets a folder
# holding only a link to /usr/include/fast_float.
if(EMSCRIPTEN)
  set(GAPLESS_FAST_FLOAT_DIR /usr/include/fast_float)
  set(GAPLESS_FAST_FLOAT_INCLUDE ${CMAKE_BINARY_DIR}/fast_float_include)
  file(MAKE_DIRECTORY ${GAPLESS_FAST_FLOAT_INCLUDE})
  file(CREATE_LINK ${GAPLESS_FAST_FLOAT_DIR} ${GAPLESS_FAST_FLOAT_INCLUDE}/fast_float SYMBOLIC)
else()
  find_path(GAPLESS_FAST_FLOAT_INCLUDE fast_float/fast_float.h)
  set(GAPLESS_FAST_FLOAT_DIR ${GAPLESS_FAST_FLOAT_INCLUDE}/fast_float)
endif()
if(NOT EXISTS ${GAPLESS_FAST_FLOAT_DIR}/fast_float.h)
  message(FATAL_ERROR "fast_float not found: apt-get install libfast-float-dev (bash scripts/setup.sh)")
endif()

function(gapless_core_part target folder)
  target_include_directories(${target} PRIVATE ${GAPLESS_CORE}/include ${GAPLESS_CORE}/src
                                               ${folder})
  if(EMSCRIPTEN)
    target_include_directories(${target} SYSTEM PRIVATE ${GAPLESS_FAST_FLOAT_INCLUDE})
  endif()
  target_link_libraries(${target} PRIVATE Eigen3::Eigen)
  # errno is never read: lets the compiler vectorise sqrt in the distance loops.
  target_compile_options(${target} PRIVATE -fno-math-errno)
  if(EMSCRIPTEN)
    target_compile_options(${target} PRIVATE ${GAPLESS_EH})
  else()
    target_compile_options(${target} PRIVATE -Wall -Wextra)
  endif()
endfunction()

add_library(gapless_io OBJECT ${GAPLESS_IO_SOURCES})
gapless_core_part(gapless_io ${GAPLESS_CORE}/src/io)
add_library(gapless_fill OBJECT ${GAPLESS_FILL_SOURCES})
gapless_core_part(gapless_fill ${GAPLESS_CORE}/src/fill)
add_library(gapless_core STATIC ${GAPLESS_BASE_SOURCES} $<TARGET_OBJECTS:gapless_io>
                                $<TARGET_OBJECTS:gapless_fill>)
gapless_core_part(gapless_core ${GAPLESS_CORE}/src)
target_include_directories(gapless_core PUBLIC ${GAPLESS_CORE}/include)
target_link_libraries(gapless_core PUBLIC Eigen3::Eigen)
if(EMSCRIPTEN)
  target_compile_options(gapless_core PUBLIC ${GAPLESS_EH})
  # The format readers' header and layout logic is branchy code that runs
  # once per file, and the fill's bookkeeping (auto's choice, validation's
  # planning and scoring, the dispatcher) runs once per gap, and joining
  # training trials (train) and finding the gaps (gaps) once per fill, as do
  # the progress (progress) and the loop over a fill's pieces (parallel):
  # optimised for size they keep the module inside its 600 KB budget (train
  # and gaps at -Oz: 6 KB; find_suspects, 3.9 KB, at the same speed in Node:
  # balance trial pca 61.7 -> 61.4 ms, sprintbasket auto 1206 -> 855 ms,
  # medians of 21 and 5 runs on a busy machine). The per-cell loops
  # (text_util.cpp) and the numerical work (pca_fill, donor_fill,
  # gram_cache, Eigen) stay at -O3, as do format_number.cpp's formatters
  # (every filled cell).
  set(GAPLESS_SIZE_SOURCES)
  foreach(f c3d_filled c3d_reader c3d_writer csv_layout csv_reader csv_writer motive_reader
            motive_writer qualisys_reader qualisys_writer trc_reader trc_writer read_trial
            reader_util)
    list(APPEND GAPLESS_SIZE_SOURCES ${GAPLESS_CORE}/src/io/${f}.cpp)
  endforeach()
  foreach(f auto fill_checks validate fill methods review train parallel suspects)
    list(APPEND GAPLESS_SIZE_SOURCES ${GAPLESS_CORE}/src/fill/${f}.cpp)
  endforeach()
  foreach(f evaluate options report json gaps version progress)
    list(APPEND GAPLESS_SIZE_SOURCES ${GAPLESS_CORE}/src/${f}.cpp)
  endforeach()
  set_source_files_properties(${GAPLESS_SIZE_SOURCES} DIRECTORY ${GAPLESS_CORE}
                              PROPERTIES COMPILE_OPTIONS -Oz)
endif()

# Native builds run a fill's independent pieces on threads (parallel.h); the
# wasm build has none and runs them in order, to the same bits.
if(NOT EMSCRIPTEN)
  find_package(Threads REQUIRED)
  target_compile_definitions(gapless_fill PRIVATE GAPLESS_THREADS=1)
  target_compile_definitions(gapless_core PUBLIC GAPLESS_THREADS=1)
  target_link_libraries(gapless_core PUBLIC Threads::Threads)
endif()

# The internal headers, for the tests and benchmarks that exercise the parts.
add_library(gapless_internal INTERFACE)
target_include_directories(gapless_internal INTERFACE ${GAPLESS_CORE}/src ${GAPLESS_CORE}/src/io
                                                      ${GAPLESS_CORE}/src/fill)
target_link_libraries(gapless_internal INTERFACE gapless_core)
