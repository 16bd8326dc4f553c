# The VTK module over the solver: conversion between vtkPolyData and the
# solver's types, time handling, readers and writers.
set(classes
  vtkDeformableMedialMesh
  vtkMultiPassExecutive
  vtkMedialAxisTransform
  vtkMedialMeshEnvelope
  vtkMedialMeshReader
  vtkMedialMeshWriter
  vtkTriangleOBJReader
  vtkReferenceFrameSweep
)
vtk_module_add_module(DMAT::Filters
  FORCE_STATIC # built into the plugin library: one .so to load
  CLASSES ${classes}
  SOURCES dmatVTKConversion.cxx dmatFrameSeries.cxx dmatFrameSurfaces.cxx dmatSurfaceExtraction.cxx
    dmatPieceGathering.cxx dmatFitSettings.cxx
  PRIVATE_HEADERS dmatVTKConversion.h dmatFrameSeries.h dmatFrameSurfaces.h
    dmatSurfaceExtraction.h dmatPieceGathering.h dmatFitSettings.h)
vtk_module_link(DMAT::Filters PRIVATE dmat_solver)
