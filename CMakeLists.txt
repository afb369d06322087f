cmake_minimum_required(VERSION 3.16)
project(furrow VERSION 0.1.0 LANGUAGES C CXX)  # C: FindHDF5 wants it

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
# No -march=native and no -ffast-math: results must be the same on every machine
# of this kind, bit for bit.
# -fno-math-errno (no errno store after sqrt) and -fno-trapping-math (comparisons may be
# if-converted: we never enable FP traps) let the pair loop vectorise; neither changes a result.
add_compile_options(-Wall -Wextra -fno-math-errno -fno-trapping-math)
# x86-64-v3 (AVX2 + FMA) for the rest of the program (integrator, gather, walls, analysis):
# every machine of this project's kind has it; elsewhere it is turned off. The pair loop
# carries its own AVX-512, AVX2 and SSE2 paths, chosen at run time and equal to the last bit
# (engine/pair_kernel.h). Results are the same for the same build on any machine, not
# across the two builds (where the compiler fuses a*b + c, FMA rounds once).
option(FURROW_X86_64_V3 "build for x86-64-v3 (AVX2, FMA) when the machine has it" ON)
if(FURROW_X86_64_V3 AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  execute_process(COMMAND grep -qw avx2 /proc/cpuinfo RESULT_VARIABLE no_avx2)
  if(no_avx2 EQUAL 0)
    add_compile_options(-march=x86-64-v3)
  else()
    message(STATUS "furrow: no AVX2 on this machine; building for baseline x86-64")
  endif()
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP)
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C CXX)
find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)

add_subdirectory(engine)
add_subdirectory(render)
add_subdirectory(app)

enable_testing()
include(GoogleTest)
add_subdirectory(tests)
add_subdirectory(bench)
