<ServerManagerConfiguration>
  <ProxyGroup name="internal_sources">
    <SourceProxy name="TriangleOBJReaderCore" class="vtkTriangleOBJReader" label="Triangle OBJ Reader">
      <StringVectorProperty name="FileName" command="SetFileName" number_of_elements="1"
                            animateable="0" panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The OBJ file to read.</Documentation>
      </StringVectorProperty>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="sources">
    <SourceProxy name="TriangleOBJSeriesReader" class="vtkFileSeriesReader" label="Triangle OBJ Series Reader"
                 file_name_method="SetFileName" si_class="vtkSIMetaReaderProxy">
      <Documentation long_help="Reads numbered Wavefront OBJ frames as one animated triangle mesh."
                     short_help="Reads OBJ frames as a time series.">
        Reads the vertices and faces of Wavefront OBJ files (v and f lines; polygons are split
        into triangles, other lines ignored). A list of files, or a numbered series grouped by the
        Open dialog, becomes one temporal dataset with one time step per file, ordered by the
        digits in their names (0001.obj, 0002.obj, ...). A malformed file is reported with its
        name and line.
      </Documentation>
      <SubProxy>
        <Proxy name="Reader" proxygroup="internal_sources" proxyname="TriangleOBJReaderCore" />
      </SubProxy>
      <StringVectorProperty name="FileNameInfo" command="GetCurrentFileName" information_only="1">
        <SimpleStringInformationHelper />
      </StringVectorProperty>
      <StringVectorProperty name="FileNames" clean_command="RemoveAllFileNames" command="AddFileName"
                            animateable="0" number_of_elements="0" repeat_command="1"
                            panel_visibility="never">
        <FileListDomain name="files" />
        <Documentation>The OBJ file, or a list of files read as time steps.</Documentation>
      </StringVectorProperty>
      <DoubleVectorProperty name="TimestepValues" repeatable="1" information_only="1">
        <TimeStepsInformationHelper />
        <Documentation>The time steps: one per file of the series.</Documentation>
      </DoubleVectorProperty>
      <Hints>
        <ReaderFactory extensions="obj" file_description="Triangle OBJ Files (time series)" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
