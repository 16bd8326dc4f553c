find_package(GTest REQUIRED)
include(GoogleTest)

add_library(dmat_test_support STATIC Solver/TestSupport.cpp Solver/ToolRunner.cpp)
target_link_libraries(dmat_test_support PUBLIC dmat_solver GTest::gtest)
target_include_directories(dmat_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/Solver)
target_compile_definitions(dmat_test_support PUBLIC
  DMAT_SHARED_DATA_DIR="${DMAT_SHARED_DATA_DIR}"
  DMAT_BINARY_DIR="${PROJECT_BINARY_DIR}"
  DMAT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# One GoogleTest executable per Solver area; each registers its cases with ctest.
# The command-line test runs dmat-fit, so it depends on it.
set(DMAT_SOLVER_TESTS
  test_medial_mesh
  test_io
  test_footprint
  test_envelope_query
  test_local_step
  test_global_step
  test_fit
  test_fit_updates
  test_refinement
  test_reference_frame_choice
  test_unreferenced_vertices
  test_horse_gallop
  test_dmat_fit_cli
  test_dmat_mat_cli
  test_threads
  test_parallel_loop
  test_cached_frames
  test_parser_fuzz
  test_winding_number
  test_voronoi_medial_mesh
  test_medial_simplification
  test_lone_spheres
  test_medial_axis_transform
  test_envelope_sampling
  test_envelope_mesh
)
foreach(test_name IN LISTS DMAT_SOLVER_TESTS)
  add_executable(${test_name} Solver/${test_name}.cpp)
  target_link_libraries(${test_name} PRIVATE dmat_test_support GTest::gtest_main)
  gtest_discover_tests(${test_name} DISCOVERY_TIMEOUT 60)
endforeach()

# The parsers' libFuzzer target, for clang only (see Fuzz/fuzz_parsers.cpp);
# test_parser_fuzz is the portable, bounded fuzz test that ctest runs.
option(DMAT_LIBFUZZER "Build the libFuzzer target dmat-fuzz-parsers (clang)" OFF)
if(DMAT_LIBFUZZER)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "DMAT_LIBFUZZER needs clang (configure with CXX=clang++)")
  endif()
  add_executable(dmat-fuzz-parsers Fuzz/fuzz_parsers.cpp)
  target_compile_options(dmat-fuzz-parsers PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(dmat-fuzz-parsers PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_libraries(dmat-fuzz-parsers PRIVATE dmat_solver)
endif()

# Benchmarks (not tests): run by hand, see README "Performance".
add_executable(dmat-bench-fit Benchmarks/bench_fit.cpp)
target_link_libraries(dmat-bench-fit PRIVATE dmat_solver)
add_executable(dmat-bench-segments Benchmarks/bench_segments.cpp)
target_link_libraries(dmat-bench-segments PRIVATE dmat_solver)
add_executable(dmat-bench-envelope-query Benchmarks/bench_envelope_query.cpp)
target_link_libraries(dmat-bench-envelope-query PRIVATE dmat_solver)
add_executable(dmat-bench-voronoi Benchmarks/bench_voronoi_medial_mesh.cpp)
target_link_libraries(dmat-bench-voronoi PRIVATE dmat_solver)
add_executable(dmat-bench-winding Benchmarks/bench_winding_number.cpp)
target_link_libraries(dmat-bench-winding PRIVATE dmat_solver)
add_dependencies(test_dmat_fit_cli dmat-fit)
add_dependencies(test_dmat_mat_cli dmat-mat)

# The plugin's pvpython tests, where the plugin is built.
if(TARGET DeformableMedialAxis)
  add_subdirectory(Filters)
endif()
