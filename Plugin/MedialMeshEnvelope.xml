<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="MedialMeshEnvelope" class="vtkMedialMeshEnvelope" label="Medial Mesh Envelope">
      <Documentation long_help="Triangulated envelope surface of a medial mesh (spheres, cone sides, slab tangent triangles), for rendering."
                     short_help="Envelope surface of a medial mesh.">
        Turns a medial mesh (points are the sphere centres with the point array Radius, polygons
        the slabs and lines the cones, as written by the Medial Mesh Reader and Deformable Medial
        Mesh) into a triangle surface that covers its envelope: the union of the volumes of all
        its primitives, whose boundary is the reconstructed surface. The output is the union of
        three kinds of pieces, not clipped against each other (parts inside the envelope are
        hidden when rendered opaque): every sphere as a latitude-longitude mesh; for every edge
        (cones and slab edges) the side of the truncated cone tangent to both of its spheres
        (left out when one sphere contains the other); and for every slab whose radius varies
        slowly enough (in-plane radius gradient below 1) its two tangent triangles, one on each
        side. Triangles face outwards and the point array Normals holds the exact outward normals.
        The cell array PrimitiveType tells the pieces apart (0 sphere, 1 cone side, 2 slab
        triangle) and SourceId names the sphere, edge (index into the mesh's edges, slab edges
        after the listed ones) or slab triangle it comes from. The output keeps the input's time.
        An empty medial mesh, a missing Radius array, an invalid index or a non-positive radius is
        reported as an error.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>A medial mesh: sphere centres with the point array Radius, slabs as
          triangles and cones as lines.</Documentation>
      </InputProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="1"
                         default_values="24">
        <IntRangeDomain name="range" min="4" max="256" />
        <Documentation>Segments around every sphere and cone side; spheres get Resolution/2
          latitude bands. Higher is smoother and larger: each sphere has
          Resolution*(Resolution/2-1)*2 triangles and each cone side 2*Resolution. Values
          outside 4..256 are reported as an error.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Medial Axis" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
