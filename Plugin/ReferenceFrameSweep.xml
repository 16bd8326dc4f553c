<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="ReferenceFrameSweep" class="vtkReferenceFrameSweep"
                 label="Reference Frame Sweep" executive="vtkMultiPassExecutive">
      <Documentation long_help="The fit's per-frame errors from several reference frames, and the per-frame baseline, spread over the MPI ranks."
                     short_help="Fits from every reference frame, as tables.">
        Fits the animated surface from each of the Reference Frames (all time steps when none
        is given), each with the medial axis transform of its own frame at Number Of Spheres,
        exactly as Deformable Medial Mesh fits it (the same numbers, to the last digit), and,
        with a Baseline Stride K, gives every K-th frame its own medial axis transform (the
        per-frame baseline the consistent fit is judged by). It reads every time step once.
        Under MPI (pvbatch, pvserver) the jobs are spread over the ranks: each does every
        K-th reference frame and baseline frame (K ranks), and the first rank gathers the
        results; the surface may sit on the first rank or be split over the ranks (gathered
        by its global point ids). Output Fits: a row per reference frame and frame
        (ReferenceFrame, Frame, Time, MeanError, RMSError and MaxError as fractions of the
        reference frame's bounding-box diagonal, Iterations, Energy, Stage2Dropped, Spheres,
        Seconds of that reference frame's fit, Rank); a reference frame whose fit failed has no
        rows, and its number and message are the field data FailedReferenceFrames and
        FailureMessages. Output Baseline: a row per baseline frame (Frame, MeanError and
        MaxError as fractions of that frame's own diagonal, SurfaceDiagonal, Spheres, Seconds,
        Rank). The reference-frame study (dmat_study.py) uses it under mpiexec.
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
        <Documentation>
          The animated surface, as for Deformable Medial Mesh: the same points and faces in every
          time step.
        </Documentation>
      </InputProperty>
      <IntVectorProperty name="ReferenceFrames" command="SetReferenceFrame"
                         set_number_command="SetNumberOfReferenceFrames" number_of_elements="0"
                         number_of_elements_per_command="1" repeat_command="1"
                         use_index="1">
        <Documentation>
          The time step indices to fit from (0 is the first); empty (the default): every time
          step. An index that is not a time step of the input is an error.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BaselineStride" command="SetBaselineStride" number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          0 (the default): no baseline. K: frames 0, K, 2K, ... get their own medial axis
          transform at Number Of Spheres (the Baseline output).
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfSpheres" command="SetNumberOfSpheres" number_of_elements="1"
                         default_values="200">
        <IntRangeDomain name="range" min="2" />
        <Documentation>
          The spheres of each reference frame's (and baseline frame's) medial axis transform, 2 to
          100000.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SequencePlacedSpheres" label="Sequence Placed Spheres"
                            command="SetSequencePlacedSpheres" number_of_elements="1"
                            default_values="0.1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.5" />
        <Documentation>
          As Deformable Medial Mesh's Sequence Placed Spheres (default 0.1): the fraction of each
          reference frame's spheres placed by the whole sequence after its fit, in two rounds of
          refits. The baseline's medial meshes are the frames' own transforms at Number Of
          Spheres. 0: every sphere from the reference frame.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ARAPWeight" label="ARAP Weight" command="SetARAPWeight"
                            number_of_elements="1" default_values="0.1">
        <DoubleRangeDomain name="range" min="0.0001" />
        <Documentation>As Deformable Medial Mesh's ARAP Weight (Eq. (8)).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ARAPWeightAfterUpdates" label="ARAP Weight After Updates"
                            command="SetARAPWeightAfterUpdates" number_of_elements="1"
                            default_values="0.01">
        <DoubleRangeDomain name="range" min="0.0001" />
        <Documentation>As Deformable Medial Mesh's ARAP Weight After Updates.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaxIterations" command="SetMaxIterations" number_of_elements="1"
                         default_values="50" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" />
        <Documentation>As Deformable Medial Mesh's Max Iterations.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ConvergenceTolerance" command="SetConvergenceTolerance"
                            number_of_elements="1" default_values="1e-6"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>As Deformable Medial Mesh's Convergence Tolerance.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OptimizeRadii" command="SetOptimizeRadii" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>As Deformable Medial Mesh's Optimize Radii (stage 2).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CorrespondenceRule" command="SetCorrespondenceRule"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Squared" />
          <Entry value="1" text="Signed" />
        </EnumerationDomain>
        <Documentation>As Deformable Medial Mesh's Correspondence Rule.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="-1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="-1" />
        <Documentation>
          OpenMP threads of each rank's jobs: -1 (the default) OMP_NUM_THREADS, or all cores where
          it is unset; 0: all cores; N: N threads. Under MPI with several ranks on one machine,
          set cores / ranks. The results are the same for any count.
        </Documentation>
      </IntVectorProperty>
      <OutputPort name="Fits" index="0" />
      <OutputPort name="Baseline" index="1" />
      <Hints>
        <ShowInMenu category="Medial Axis" />
        <View type="SpreadSheetView" port="0" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
