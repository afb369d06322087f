# The DEM core (furrow_engine) and the analysis of its snapshots (furrow_analysis), two
# libraries: the analysis reads the plain Snapshot (engine/snapshot.h) and nothing else of
# the engine, so it links no engine code. Both depend on Eigen and the standard library only.
file(GLOB engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(furrow_engine STATIC ${engine_sources})
target_include_directories(furrow_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_engine PUBLIC Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  target_link_libraries(furrow_engine PUBLIC OpenMP::OpenMP_CXX)
endif()

file(GLOB analysis_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cc)
add_library(furrow_analysis STATIC ${analysis_sources})
target_include_directories(furrow_analysis PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_analysis PUBLIC Eigen3::Eigen)

# The pair kernel carries its own instruction sets (engine/pair_kernel.cc): the file itself
# is built for baseline x86-64, so that nothing it shares through headers needs more.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/pair_kernel.cc
                              PROPERTIES COMPILE_OPTIONS "-march=x86-64;-ffp-contract=off")
endif()
