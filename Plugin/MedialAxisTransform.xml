<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="MedialAxisTransform" class="vtkMedialAxisTransform" label="Medial Axis Transform"
                 executive="vtkMultiPassExecutive">
      <Documentation long_help="Medial mesh (spheres, cones, slabs) of a closed surface."
                     short_help="Medial mesh of a surface.">
        Computes a medial mesh with NumberOfSpheres spheres of the input surface at the current
        time: points are the sphere centres with the point array Radius, polygons the slabs and
        lines the cones. The method is of the Q-MAT kind: the inner Voronoi medial mesh of the
        surface vertices (inside = generalised winding number at least 1/2, so small holes and
        self-intersections are tolerated), simplified by edge collapses ordered by the spherical
        quadric error and the stability ratio, then fitted to the surface. Field data MeanError
        and MaxError: the surface vertices' distances to the medial mesh's envelope, as
        fractions of SurfaceDiagonal (the surface's bounding-box diagonal, also field data).
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
          <DataType value="vtkUnstructuredGrid" />
          <DataType value="vtkCompositeDataSet" />
        </DataTypeDomain>
        <Documentation>A closed triangle surface (a volume mesh or a multiblock gives its outer
          surface). Under MPI a surface split over the ranks (a distributed reader, Redistribute
          DataSet) is gathered whole onto the first rank by its global point ids (Generate Global
          Ids on the unsplit surface gives them).</Documentation>
      </InputProperty>
      <IntVectorProperty name="NumberOfSpheres" command="SetNumberOfSpheres" number_of_elements="1"
                         default_values="200">
        <!-- No maximum: a 2..100000 slider cannot pick a value; the filter
             reports values outside 2..100000, as Deformable Medial Mesh does. -->
        <IntRangeDomain name="range" min="2" />
        <Documentation>
          The number of medial spheres of the result, 2 to 100000 (fewer when the surface's
          initial Voronoi medial mesh has fewer, with a warning). Vertices that no triangle
          uses are left out, with a warning.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="-1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="-1" />
        <Documentation>
          Threads of the transform's parallel loops (OpenMP). -1 (the default): the
          OMP_NUM_THREADS environment variable, or all cores where it is unset; 0: all cores;
          N: N threads. Never more than the cores: a larger count is used as the cores, with a
          warning. The results are the same, bit for bit, for any count. Under MPI with several
          ranks on one machine, set cores / ranks (or OMP_NUM_THREADS) so the ranks do not
          compete for the cores.
        </Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Medial Axis" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
