# The command-line program. Everything but main.cc goes into a library the tests link.
file(GLOB app_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
list(REMOVE_ITEM app_sources ${CMAKE_CURRENT_SOURCE_DIR}/main.cc)
add_library(furrow_app STATIC ${app_sources})
target_include_directories(furrow_app PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_app PUBLIC furrow_engine furrow_analysis furrow_render PkgConfig::TOMLPP
    CLI11::CLI11 nlohmann_json::nlohmann_json hdf5::hdf5_cpp hdf5::hdf5)
target_compile_definitions(furrow_app PUBLIC FURROW_VERSION="${PROJECT_VERSION}")
# Where `furrow bench` looks for its default scene last (app/bench_command.h).
target_compile_definitions(furrow_app PRIVATE FURROW_SOURCE_TREE="${PROJECT_SOURCE_DIR}")

add_executable(furrow main.cc)
target_link_libraries(furrow PRIVATE furrow_app)
set_target_properties(furrow PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
