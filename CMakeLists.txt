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
# -fno-math-errno only lets sqrt vectorise (no errno store); it changes no result.
add_compile_options(-Wall -Wextra -fno-math-errno)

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
