# The solver: pure C++17 + Eigen (+ OpenMP where available). No VTK here.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP)

add_library(dmat_solver STATIC
  dmat/Types.cpp
  dmat/TextTokenizer.cpp
  dmat/FileIO.cpp
  dmat/Threads.cpp
  dmat/ParallelLoop.cpp
  dmat/MedialMesh.cpp
  dmat/MaFile.cpp
  dmat/ObjFile.cpp
  dmat/Footprint.cpp
  dmat/EnvelopeQuery.cpp
  dmat/Correspondence.cpp
  dmat/ArapModel.cpp
  dmat/LocalStep.cpp
  dmat/GlobalStep.cpp
  dmat/SurfaceValidation.cpp
  dmat/UnreferencedVertices.cpp
  dmat/SphereTransfer.cpp
  dmat/ReferenceFrameChoice.cpp
  dmat/Refinement.cpp
  dmat/SequencePlacement.cpp
  dmat/FitParameters.cpp
  dmat/FrameFitter.cpp
  dmat/ReconstructionError.cpp
  dmat/SequenceFitter.cpp
  dmat/CachedFrames.cpp
  dmat/WindingNumber.cpp
  dmat/Delaunay.cpp
  dmat/VoronoiMedialMesh.cpp
  dmat/MedialSimplification.cpp
  dmat/LoneSpheres.cpp
  dmat/MedialAxisTransform.cpp
  dmat/SurfaceDistance.cpp
  dmat/EnvelopeSampling.cpp
  dmat/EnvelopeMesh.cpp
)
target_include_directories(dmat_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dmat_solver PUBLIC Eigen3::Eigen)
# Qhull (reentrant C library) computes the Delaunay tetrahedralization.
find_library(QHULL_R_LIBRARY NAMES qhull_r REQUIRED)
find_path(QHULL_R_INCLUDE_DIR libqhull_r/libqhull_r.h REQUIRED)
target_include_directories(dmat_solver PRIVATE ${QHULL_R_INCLUDE_DIR})
target_link_libraries(dmat_solver PRIVATE ${QHULL_R_LIBRARY})
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(dmat_solver PRIVATE -Wpedantic)
endif()
if(OpenMP_CXX_FOUND)
  target_link_libraries(dmat_solver PUBLIC OpenMP::OpenMP_CXX)
endif()

add_executable(dmat-fit tools/dmat_fit.cpp)
target_link_libraries(dmat-fit PRIVATE dmat_solver)
add_executable(dmat-mat tools/dmat_mat.cpp)
target_link_libraries(dmat-mat PRIVATE dmat_solver)

include(GNUInstallDirs)
install(TARGETS dmat-fit dmat-mat RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
