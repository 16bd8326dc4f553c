# pvpython tests of the plugin. Each script loads the plugin through
# PV_PLUGIN_PATH (no LoadPlugin call) and exits 77 (skipped) when it needs
# ../shared/data and that is absent. Render and GUI tests run on a private Xvfb
# server (run_with_xvfb.py: like xvfb-run -a, without its display-number race).
find_program(DMAT_PVPYTHON pvpython REQUIRED)
find_program(DMAT_XVFB Xvfb)

set(dmat_plugin_env
  "PV_PLUGIN_PATH=${PROJECT_BINARY_DIR}/lib/paraview-plugins"
  "DMAT_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "DMAT_BINARY_DIR=${PROJECT_BINARY_DIR}"
  "DMAT_SHARED_DATA_DIR=${DMAT_SHARED_DATA_DIR}"
  "DMAT_PVPYTHON=${DMAT_PVPYTHON}"
  "PYTHONPATH=${CMAKE_CURRENT_SOURCE_DIR}")

# dmat_add_pvpython_test(<name> <script> [DISPLAY]): DISPLAY runs it on Xvfb.
function(dmat_add_pvpython_test name script)
  cmake_parse_arguments(arg "DISPLAY" "" "" ${ARGN})
  set(command ${DMAT_PVPYTHON} --force-offscreen-rendering ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  if(arg_DISPLAY)
    if(NOT DMAT_XVFB)
      message(STATUS "Xvfb not found: ${name} is not registered")
      return()
    endif()
    set(command ${DMAT_PVPYTHON} ${PROJECT_SOURCE_DIR}/Testing/run_with_xvfb.py
      -s "-screen 0 1280x1024x24" ${command})
  endif()
  add_test(NAME ${name} COMMAND ${command})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "${dmat_plugin_env}"
    SKIP_RETURN_CODE 77
    TIMEOUT 600)
  if(arg_DISPLAY)
    # One X server at a time under ctest -j (they are also the heaviest).
    set_tests_properties(${name} PROPERTIES RESOURCE_LOCK dmat_xvfb)
  endif()
endfunction()

# GoogleTest of the Filters module's own code (no ParaView session needed).
add_executable(test_piece_gathering test_piece_gathering.cxx)
target_link_libraries(test_piece_gathering PRIVATE DMAT::Filters VTK::FiltersSources
  VTK::CommonDataModel GTest::gtest_main)
target_include_directories(test_piece_gathering PRIVATE ${PROJECT_SOURCE_DIR}/Filters)
gtest_discover_tests(test_piece_gathering DISCOVERY_TIMEOUT 60 TEST_PREFIX Filters.)

dmat_add_pvpython_test(Filters.Envelope test_envelope.py)
dmat_add_pvpython_test(Filters.Pipeline test_pipeline.py)
dmat_add_pvpython_test(Filters.BadInput test_bad_input.py)
dmat_add_pvpython_test(Filters.Render test_render.py DISPLAY)
dmat_add_pvpython_test(Filters.OBJSeriesReader test_obj_series_reader.py)
dmat_add_pvpython_test(Filters.FilterInputs test_filter_inputs.py)
dmat_add_pvpython_test(Filters.AutoReference test_auto_reference.py)
dmat_add_pvpython_test(Filters.PerturbedReference test_perturbed_reference.py)
# Three sweeps of every reference frame, each fit with its spheres placed by
# the sequence (324 s alone on 2 cores; more beside another test under -j2).
set_tests_properties(Filters.AutoReference PROPERTIES TIMEOUT 1200)
dmat_add_pvpython_test(Filters.MPI test_mpi.py)
dmat_add_pvpython_test(Filters.StudyMPI test_study_mpi.py DISPLAY)
dmat_add_pvpython_test(Filters.Threads test_threads.py)
dmat_add_pvpython_test(Filters.Refinement test_refinement_filter.py)

# The paraview GUI starts under xvfb with the plugin, runs a check script and
# exits by itself (the script kills it after 90 s at most); skipped (77) when
# paraview or Xvfb is missing.
find_program(DMAT_PARAVIEW paraview)
add_test(NAME Filters.GUISmoke
  COMMAND ${DMAT_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_gui_smoke.py
          "${DMAT_PARAVIEW}" "${DMAT_XVFB}")
set_tests_properties(Filters.GUISmoke PROPERTIES
  ENVIRONMENT "${dmat_plugin_env}"
  SKIP_RETURN_CODE 77
  TIMEOUT 180
  RESOURCE_LOCK dmat_xvfb)

# The README's GUI walkthrough played in the paraview GUI by ParaView's test
# player (Testing/GUI/flow.xml), checked against dmat-fit; skipped (77)
# without paraview, Xvfb or ../shared/data.
add_test(NAME Filters.GUIFlow
  COMMAND ${DMAT_PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_gui_flow.py
          "${DMAT_PARAVIEW}" "${DMAT_XVFB}" $<TARGET_FILE:dmat-fit>)
set_tests_properties(Filters.GUIFlow PROPERTIES
  ENVIRONMENT "${dmat_plugin_env}"
  SKIP_RETURN_CODE 77
  TIMEOUT 400
  RESOURCE_LOCK dmat_xvfb)

# cmake --install puts the plugin and the commands only (no headers, archives).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME Install.Layout
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_install_layout.py
            ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR})
  # Every property documented; the "?" button's help pages hold it.
  add_test(NAME Filters.Help
    COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/test_gui_help.py
            ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
  set_tests_properties(Filters.Help PROPERTIES SKIP_RETURN_CODE 77)
endif()

# The reference-frame study command (Plugin/Python/dmat_study.py and its
# package, run from their copy next to the plugin), its ParaView macro, its
# output folder, and the "reproduce Figure 2" example beside it.
dmat_add_pvpython_test(Filters.Study test_study.py)
dmat_add_pvpython_test(Filters.StudyBadInput test_study_bad_input.py)
dmat_add_pvpython_test(Filters.StudyOutputs test_study_outputs.py)
dmat_add_pvpython_test(Filters.StudyRender test_study_render.py DISPLAY)
dmat_add_pvpython_test(Filters.Figure2Example test_figure2_example.py)
get_property(dmat_study_script GLOBAL PROPERTY DMAT_STUDY_SCRIPT)
get_property(dmat_figure2_example GLOBAL PROPERTY DMAT_FIGURE2_EXAMPLE)
foreach(dmat_study_test IN ITEMS Filters.Study Filters.StudyBadInput Filters.StudyOutputs
        Filters.StudyRender Filters.Figure2Example)
  if(TEST ${dmat_study_test} AND dmat_study_script)
    set_property(TEST ${dmat_study_test} APPEND PROPERTY ENVIRONMENT
      "DMAT_STUDY_SCRIPT=${dmat_study_script}" "DMAT_FIGURE2_EXAMPLE=${dmat_figure2_example}")
  endif()
endforeach()

# Data/creature and Data/creature-curl are exactly what Data/make_creature.py writes.
dmat_add_pvpython_test(Data.CreatureGenerator test_creature_data.py)
