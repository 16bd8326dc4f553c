# One server-manager XML per proxy (filters, readers, writer), as TTK does.
paraview_add_plugin(DeformableMedialAxis
  VERSION "${PROJECT_VERSION}"
  MODULES DMAT::Filters
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML
    DeformableMedialMesh.xml
    MedialAxisTransform.xml
    MedialMeshEnvelope.xml
    MedialMeshReader.xml
    MedialMeshWriter.xml
    TriangleOBJSeriesReader.xml
  XML_DOCUMENTATION OFF)
