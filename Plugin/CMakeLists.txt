# One server-manager XML per proxy (filters, readers, writer), as TTK does.
# XML_DOCUMENTATION: the "?" button of each filter's panel opens its page,
# generated from the XML's Documentation elements (needs Qt's help tools:
# qttools5-dev, qtxmlpatterns5-dev-tools).
set(dmat_plugin_xmls)
foreach(xml IN ITEMS DeformableMedialMesh MedialAxisTransform MedialMeshEnvelope MedialMeshReader
    MedialMeshWriter TriangleOBJSeriesReader ReferenceFrameSweep PolyDataFromText)
  list(APPEND dmat_plugin_xmls "${CMAKE_CURRENT_SOURCE_DIR}/${xml}.xml")
endforeach()
option(DMAT_BUILD_GUI "Build the plugin's GUI side and its help pages (needs Qt's development files)" ON)
set(dmat_plugin_ui_args)
set(dmat_plugin_documentation OFF)
if(PARAVIEW_USE_QT AND DMAT_BUILD_GUI)
  # The GUI side (pqDMATStartup.h lists what it does); only the paraview
  # client instantiates it, pvpython and pvbatch load the same library.
  # The Qt modules' own dependencies (Qt5 and what VTK's rendering links)
  # come with their components.
  find_package(Qt5 REQUIRED COMPONENTS Core Widgets)
  find_package(ParaView REQUIRED COMPONENTS pqApplicationComponents pqComponents pqCore pqWidgets)
  # ParaView's VTK modules that the pq libraries link: asking for them runs
  # their find_package calls (FreeType, X11, GLEW, libxml2, NetCDF, HDF5,
  # Boost, Qt5 OpenGL), which paraview-config.cmake leaves out.
  find_package(VTK REQUIRED PATHS "${ParaView_DIR}/vtk" NO_DEFAULT_PATH
    COMPONENTS freetype RenderingUI glew libxml2 netcdf hdf5 RenderingOpenGL2 GUISupportQt
    OPTIONAL_COMPONENTS xdmfcore)
  find_package(Boost REQUIRED)
  # ParaView's targets were imported in the top directory, so the targets
  # found here must be visible there too.
  foreach(dmat_target IN ITEMS Freetype::Freetype X11::X11 GLEW::GLEW LibXml2::LibXml2
      NetCDF::NetCDF hdf5::hdf5 hdf5::hdf5_hl Boost::boost Qt5::Core Qt5::Gui Qt5::Widgets Qt5::OpenGL
      Qt5::Network Qt5::Svg Qt5::Help)
    if(TARGET ${dmat_target})
      get_target_property(dmat_global ${dmat_target} IMPORTED_GLOBAL)
      if(NOT dmat_global)
        set_target_properties(${dmat_target} PROPERTIES IMPORTED_GLOBAL TRUE)
      endif()
    endif()
  endforeach()
  paraview_plugin_add_auto_start(
    CLASS_NAME pqDMATStartup
    STARTUP onStartup
    SHUTDOWN onShutdown
    INTERFACES dmat_autostart_interfaces
    SOURCES dmat_autostart_sources)
  set(dmat_plugin_ui_args
    UI_INTERFACES ${dmat_autostart_interfaces}
    SOURCES ${dmat_autostart_sources}
      pqDMATStartup.cxx pqDMATStartup.h
      pqDMATReaderDefaults.cxx pqDMATReaderDefaults.h
      pqDMATReferenceInputBehavior.cxx pqDMATReferenceInputBehavior.h
      pqDMATDisplayDefaults.cxx pqDMATDisplayDefaults.h)
  set(dmat_plugin_documentation ON)
endif()

paraview_add_plugin(DeformableMedialAxis
  VERSION "${PROJECT_VERSION}"
  MODULES DMAT::Filters
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
  ${dmat_plugin_ui_args}
  SERVER_MANAGER_XML ${dmat_plugin_xmls}
  XML_DOCUMENTATION ${dmat_plugin_documentation})
if(dmat_plugin_documentation)
  # ParaView 5.11's help generation depends on the list of XML files, not on
  # the files: without this an edited Documentation element keeps its old
  # help page until a clean build.
  add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/paraview_help/DeformableMedialAxis_doc.xslt"
    APPEND DEPENDS ${dmat_plugin_xmls})
  add_custom_command(OUTPUT "${CMAKE_CURRENT_BINARY_DIR}/paraview_help/DeformableMedialAxis.qch"
    APPEND DEPENDS "${CMAKE_CURRENT_BINARY_DIR}/paraview_help/DeformableMedialAxis_doc.xslt")
endif()
if(PARAVIEW_USE_QT AND DMAT_BUILD_GUI)
  target_link_libraries(DeformableMedialAxis PRIVATE
    ParaView::pqApplicationComponents ParaView::pqComponents ParaView::pqCore ParaView::pqWidgets
    ParaView::RemotingViews ParaView::RemotingServerManager Qt5::Widgets)
endif()

# The reference-frame study (pvpython): the command dmat_study.py, its
# package dmat_study/, the ParaView macro and the Figure 2 example, next to the
# plugin: build/lib/paraview-plugins/DeformableMedialAxis/python/, and
# installed there (pvpython .../python/dmat_study.py finds the plugin itself).
get_target_property(dmat_plugin_dir DeformableMedialAxis LIBRARY_OUTPUT_DIRECTORY)
file(GLOB dmat_study_package RELATIVE "${CMAKE_CURRENT_SOURCE_DIR}/Python" CONFIGURE_DEPENDS
  "${CMAKE_CURRENT_SOURCE_DIR}/Python/dmat_study/*.py")
set(dmat_study_scripts dmat_study.py DeformableMedialAxisStudy.py reproduce_figure2.py
  ${dmat_study_package})
set(dmat_study_outputs)
foreach(script IN LISTS dmat_study_scripts)
  add_custom_command(OUTPUT "${dmat_plugin_dir}/python/${script}"
    COMMAND "${CMAKE_COMMAND}" -E copy_if_different
            "${CMAKE_CURRENT_SOURCE_DIR}/Python/${script}" "${dmat_plugin_dir}/python/${script}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/Python/${script}"
    COMMENT "Copying ${script} next to the plugin")
  list(APPEND dmat_study_outputs "${dmat_plugin_dir}/python/${script}")
  get_filename_component(script_dir "${script}" DIRECTORY)
  install(FILES "Python/${script}"
    DESTINATION "${CMAKE_INSTALL_LIBDIR}/paraview-plugins/DeformableMedialAxis/python/${script_dir}")
endforeach()
add_custom_target(dmat_study_scripts ALL DEPENDS ${dmat_study_outputs})
set_property(GLOBAL PROPERTY DMAT_STUDY_SCRIPT "${dmat_plugin_dir}/python/dmat_study.py")
set_property(GLOBAL PROPERTY DMAT_FIGURE2_EXAMPLE "${dmat_plugin_dir}/python/reproduce_figure2.py")
