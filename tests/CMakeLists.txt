# One test program per module; each TEST() is its own CTest test.
set(FURROW_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(FURROW_GOLDEN_DIR ${PROJECT_SOURCE_DIR}/media/golden)

function(furrow_test_program name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cc)
  if(sources)
    add_executable(${name} ${sources})
    target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main GTest::gmock)
    target_compile_definitions(${name} PRIVATE
        FURROW_TEST_DATA="${FURROW_TEST_DATA}" FURROW_GOLDEN_DIR="${FURROW_GOLDEN_DIR}"
        FURROW_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FURROW_BINARY="$<TARGET_FILE:furrow>")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
        PROPERTIES ENVIRONMENT "LP_NUM_THREADS=0;MESA_SHADER_CACHE_DISABLE=true")
  endif()
endfunction()

furrow_test_program(engine_tests engine furrow_engine)
furrow_test_program(analysis_tests analysis furrow_analysis furrow_engine)
furrow_test_program(render_tests render furrow_render)
furrow_test_program(app_tests app furrow_app)

# One OpenMP thread unless a test asks for more (single_thread.cc says why).
foreach(program engine_tests analysis_tests app_tests)
  target_sources(${program} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/single_thread.cc)
endforeach()

# The command-line tests run the furrow program itself.
add_dependencies(app_tests furrow)
