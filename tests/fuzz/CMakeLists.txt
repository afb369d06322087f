# The libFuzzer target of the scene files (make fuzz, scripts/fuzz): the scene parser and
# validator, CompileModel and CompileRender, with the engine they call and toml++ (header
# only), all compiled with clang and its sanitizers in a build folder of their own. Not
# part of the main (GCC) build, which it neither links nor touches.
cmake_minimum_required(VERSION 3.16)
project(furrow_fuzz LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz target needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
endif()

set(FURROW_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../..)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED)

file(GLOB engine_sources CONFIGURE_DEPENDS ${FURROW_ROOT}/engine/*.cc
     ${FURROW_ROOT}/engine/analysis/*.cc)
# The scene parser (app/scene_*.cc) and what it calls of the app and the renderer.
file(GLOB scene_sources CONFIGURE_DEPENDS ${FURROW_ROOT}/app/scene_*.cc)
list(APPEND scene_sources
    ${FURROW_ROOT}/app/toml_guard.cc
    ${FURROW_ROOT}/app/text_file.cc
    ${FURROW_ROOT}/app/travel_spans.cc
    ${FURROW_ROOT}/app/did_you_mean.cc
    ${FURROW_ROOT}/app/render_model.cc
    ${FURROW_ROOT}/app/machine.cc
    ${FURROW_ROOT}/render/colormap.cc)

set(sanitizers -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
add_executable(scene_fuzzer scene_fuzzer.cc ${scene_sources} ${engine_sources})
target_include_directories(scene_fuzzer PRIVATE ${FURROW_ROOT})
# -Wno-pass-failed: at -O1 clang does not vectorise the engine's `omp simd` loops, and says so.
target_compile_options(scene_fuzzer PRIVATE -g -O1 -Wall -Wextra -Wno-pass-failed ${sanitizers})
target_link_options(scene_fuzzer PRIVATE ${sanitizers})
# toml++ from its headers (Debian's pkg-config asks for its GCC-built shared library).
target_compile_definitions(scene_fuzzer PRIVATE TOML_HEADER_ONLY=1 FURROW_VERSION="fuzz")
target_link_libraries(scene_fuzzer PRIVATE Eigen3::Eigen OpenMP::OpenMP_CXX)
