# The DEM core and its analysis. Depends on Eigen and the standard library only.
file(GLOB engine_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/analysis/*.cc)
add_library(furrow_engine STATIC ${engine_sources})
target_include_directories(furrow_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(furrow_engine PUBLIC Eigen3::Eigen)
if(OpenMP_CXX_FOUND)
  target_link_libraries(furrow_engine PUBLIC OpenMP::OpenMP_CXX)
endif()
