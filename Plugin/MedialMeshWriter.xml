<ServerManagerConfiguration>
  <ProxyGroup name="writers">
    <WriterProxy name="MedialMeshWriter" class="vtkMedialMeshWriter" label="Medial Mesh Writer">
      <Documentation short_help="Writes a medial mesh as a Q-MAT .ma file.">
        Writes a medial mesh (points = sphere centres with the point array Radius, polygons =
        slabs, lines = cones) in Q-MAT's .ma format, listing every edge (slab edges included) as
        Q-MAT does.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <Documentation>The medial mesh to write.</Documentation>
      </InputProperty>
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1">
        <FileListDomain name="files" />
        <Documentation>The .ma file to write.</Documentation>
      </StringVectorProperty>
      <Hints>
        <Property name="Input" show="0" />
        <Property name="FileName" show="0" />
        <WriterFactory extensions="ma" file_description="Q-MAT Medial Mesh Files" />
      </Hints>
    </WriterProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
