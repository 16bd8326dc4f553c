<ServerManagerConfiguration>
  <!-- Not in the menus (internal_sources): the study's heatmaps use it. -->
  <ProxyGroup name="internal_sources">
    <SourceProxy name="DMATPolyDataFromText" class="vtkXMLPolyDataReader"
                 label="DMAT Poly Data From Text">
      <Documentation short_help="A polydata sent to every rank as VTK XML text.">
        A polydata held by the client (a surface or medial mesh fetched from a fit) made a
        source on the server: the text of a VTK XML PolyData file (vtkXMLPolyDataWriter's
        output string) is sent to every rank, and the first rank's piece is the polydata, the
        other ranks' pieces are empty. This is how the study draws its heatmaps on MPI ranks and
        in a client connected to a server, where data set on the client's side of a trivial
        producer would exist on no rank of the server. Setting InputString and then invoking
        Reread makes every rank read the new text.
      </Documentation>
      <IntVectorProperty name="ReadFromInputString" command="SetReadFromInputString"
                         number_of_elements="1" default_values="1" panel_visibility="never">
        <BooleanDomain name="bool" />
        <Documentation>Read InputString, not a file (always on).</Documentation>
      </IntVectorProperty>
      <StringVectorProperty name="InputString" command="SetInputString" number_of_elements="1"
                            panel_visibility="never">
        <Documentation>The text of a VTK XML PolyData file.</Documentation>
      </StringVectorProperty>
      <Property name="Reread" command="Modified" panel_visibility="never">
        <Documentation>Makes the reader read InputString again (its setter alone does not).</Documentation>
      </Property>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
