find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per Solver area; each registers its cases with ctest.
set(DMAT_SOLVER_TESTS
  test_medial_mesh
  test_io
  test_footprint
  test_envelope_query
  test_local_step
  test_global_step
  test_fit
  test_horse_gallop
  test_dmat_fit_cli
)
foreach(test_name IN LISTS DMAT_SOLVER_TESTS)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/Solver/${test_name}.cpp)
    add_executable(${test_name} Solver/${test_name}.cpp Solver/TestSupport.cpp)
    target_link_libraries(${test_name} PRIVATE dmat_solver GTest::gtest GTest::gtest_main)
    target_compile_definitions(${test_name} PRIVATE
      DMAT_SHARED_DATA_DIR="${DMAT_SHARED_DATA_DIR}"
      DMAT_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
  endif()
endforeach()
