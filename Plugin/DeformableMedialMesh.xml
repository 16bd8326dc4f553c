<ServerManagerConfiguration>
  <ProxyGroup name="filters">
    <SourceProxy name="DeformableMedialMesh" class="vtkDeformableMedialMesh" label="Deformable Medial Mesh"
                 executive="vtkMultiPassExecutive">
      <Documentation long_help="Fits one consistent medial mesh to every time step of an animated triangle mesh."
                     short_help="Deformable medial mesh of an animated surface.">
        Fits one medial mesh (spheres joined by cones and slabs, with the same connectivity in
        every frame) to every time step of the input surface, by the deformable medial axis
        method (local rigid motions per primitive, then a global solve for the sphere centres and
        radii). The correspondences between surface vertices and medial primitives are computed
        once, on the reference frame. Output 0, Medial Mesh: the fitted medial mesh at the
        current time (points = sphere centres with the point array Radius, polygons = slabs,
        lines = cones). Output 1, Surface Error: the surface with the point arrays
        ReconstructionError (distance to the envelope of the medial mesh, model units),
        RelativeReconstructionError (divided by the reference frame's bounding-box diagonal),
        ReconstructionErrorPercent (the same in %) and PrimitiveId (the corresponded
        primitive), and the field array SequenceErrorPercentile99 (the 99th percentile of the
        errors over all frames, in %: the GUI's colour range). Output 2, Frame Errors: a table
        with one row per time step: Frame, Time, MeanError, RMSError, MaxError (fractions of the
        diagonal), Iterations, Energy, Stage2Dropped; how each frame was fitted: Start
        (transferred: the reference mesh carried to the frame; neighbour: the neighbouring
        frame's fit), Rounds (footprint rounds run), KeptRound (the one kept, 0 for the start
        itself), StrongPriorRefit and OtherStartTaken (1 where the frame was fitted again with
        the ARAP Weight throughout, or from its other start, because a sphere left the frame or
        stage 2 ran away), Stage2DampingRetries (stage-2 runs repeated with more damping); and
        MeanErrorPercent, RMSErrorPercent, MaxErrorPercent; the GUI shows it as a line chart
        of the mean and max error in %.
        With a Target Error, its field data holds the refinement's spheres against error, one
        value per round (RefinementSpheres, RefinementMeanAverage, RefinementMeanWorst,
        RefinementMaxAverage, RefinementMaxWorst; the Spreadsheet view's Field Data).
        The first update fits the whole sequence; moving the time slider afterwards only looks
        the cached fit up (the outputs' field data FitCount counts fits). Changing a property or
        the input fits again. After an error the outputs are empty.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection" port_index="0">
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
          The animated surface, with the same number of points and the same faces in every time
          step: numbered OBJ frames, a .pvd of .vtp files, or a simulation's vtkUnstructuredGrid
          or multiblock dataset (an Exodus file, a .pvd of .vtu files), whose outer surface is
          taken with its blocks merged. Polygons are triangulated. A surface that is not closed
          (more than 1 % of its edges on a boundary, or an edge of three triangles) is an error.
          Under MPI (pvbatch, pvserver) the surface may sit on the first rank (a serial reader) or
          be split over the ranks (a distributed reader, Redistribute DataSet): then every time
          step's pieces are gathered whole onto the first rank by their global point ids (give the
          unsplit surface Generate Global Ids before it is split), the first rank fits, and each
          rank's Surface Error is its own piece with its points' errors.
        </Documentation>
      </InputProperty>
      <InputProperty name="ReferenceMedialMesh" command="SetInputConnection" port_index="1"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources" />
          <Group name="filters" />
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPolyData" />
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1" />
        <Documentation>
          The reference medial mesh, made on the reference frame (for example a Q-MAT .ma file
          opened with File > Open): points = sphere centres with the point array Radius,
          polygons = slabs, lines = cones. Optional: without it the filter reads Reference
          Medial Mesh File Name, and without that computes one on the reference frame with the
          medial axis transform and Number Of Spheres spheres.
        </Documentation>
        <!-- Not marked <Optional/>: so Filters > Deformable Medial Mesh opens the input
             dialog, where the reference can be picked (or left empty) before the first
             Apply. -->
      </InputProperty>
      <StringVectorProperty name="ReferenceMedialMeshFileName" label="Reference Medial Mesh File Name"
                            command="SetReferenceMedialMeshFileName" number_of_elements="1"
                            default_values="" animateable="0">
        <FileListDomain name="files" />
        <Documentation>
          A Q-MAT medial mesh file (.ma) made on the reference frame, read as the reference
          medial mesh when no Reference Medial Mesh input is connected: the way to give the
          reference before the first Apply without opening the file as a source. Empty (the
          default): none. A malformed file is reported with its name and line.
        </Documentation>
        <Hints>
          <FileChooser extensions="ma" file_description="Q-MAT Medial Mesh Files" />
        </Hints>
      </StringVectorProperty>
      <StringVectorProperty name="ReferenceInUse" label="Reference In Use" command="GetReferenceInUse"
                            information_only="1" panel_visibility="default">
        <SimpleStringInformationHelper />
        <Documentation>
          Which reference medial mesh the last fit used: the connected Reference Medial Mesh,
          the file, or the one computed by the medial axis transform, with its sphere count.
        </Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="ReferenceFrame" command="SetReferenceFrame" number_of_elements="1"
                         default_values="0">
        <!-- A slider over the input's time steps, 0 to count - 1. -->
        <TimeStepIndexDomain name="timestep_index_range" default_mode="min">
          <RequiredProperties>
            <Property function="Input" name="Input" />
          </RequiredProperties>
        </TimeStepIndexDomain>
        <Documentation>
          The 0-based time step the reference medial mesh was made on. Its correspondences are
          used for the whole sequence; later frames are fitted forwards from it, earlier frames
          backwards. Out of range: an error. Not used with Automatic Reference Frame.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                   property="AutomaticReferenceFrame" value="0" />
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="AutomaticReferenceFrame" label="Automatic Reference Frame"
                         command="SetAutomaticReferenceFrame" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool" />
        <Documentation>
          Let the fit choose the reference frame: the most extended pose (the largest diagonal
          of the surface's box in its principal axes), from one quick pass over every time step
          before the fit. On horse-gallop, cat-poses and the creature its fit lands within 5 %
          of the best reference frame of the full sweep (README, "Accuracy"). Reference In Use
          names the frame chosen. Only for a reference medial mesh the filter computes: a given
          one (input or file) is tied to the frame it was made on, and is an error here.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfSpheres" command="SetNumberOfSpheres" number_of_elements="1"
                         default_values="200">
        <!-- No maximum here: a 2..100000 slider cannot pick a value; the filter
             reports values outside 2..100000. -->
        <IntRangeDomain name="range" min="2" />
        <Documentation>
          The number of spheres of the reference medial mesh that the filter computes on the
          reference frame (by the medial axis transform, 2 to 100000) when no reference medial
          mesh is given. Greyed out while a Reference Medial Mesh is connected or a Reference
          Medial Mesh File is set.
        </Documentation>
        <Hints>
          <!-- Greyed out while a reference is given, as input or as a file. -->
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="and">
              <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                       property="ReferenceMedialMesh" value="null" />
              <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                       property="ReferenceMedialMeshFileName" value="" />
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="SequencePlacedSpheres" label="Sequence Placed Spheres"
                            command="SetSequencePlacedSpheres" number_of_elements="1"
                            default_values="0.1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" max="0.5" />
        <Documentation>
          The fraction of Number Of Spheres placed by the whole sequence rather than the
          reference frame (dmat-fit --sequence-spheres; default 0.1, 0 to 0.5): the medial axis
          transform of the reference frame makes the others, the sequence is fitted, and these
          spheres are split into the cones and slabs that carry the most error over all time
          steps, in two rounds, each followed by a refit of every time step. The medial mesh
          keeps one connectivity; a fit takes about three times as long. On the cat's poses
          from pose 0 this lowered the sequence mean by a quarter and the max by a third; it
          makes the result far less sensitive to 1e-5 changes of the reference frame. 0: every
          sphere from the reference frame's medial axis transform. None are placed where the
          smaller transform lost a part of the shape (its mean error above 1.25 times that of
          the transform with every sphere; Reference In Use says so). Not used with a given
          reference medial mesh, nor below 20 spheres.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="and">
              <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                       property="ReferenceMedialMesh" value="null" />
              <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                       property="ReferenceMedialMeshFileName" value="" />
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ARAPWeight" label="ARAP Weight" command="SetARAPWeight" number_of_elements="1"
                            default_values="0.1">
        <!-- A text field, not a slider: the useful values span decades. -->
        <DoubleRangeDomain name="range" min="0.0001" />
        <Documentation>
          Weight w of the as-rigid-as-possible term (Eq. (8)) while a frame is fitted to the
          reference frame's correspondences (its first round, and the appendix's fit throughout):
          larger keeps each primitive's spheres moving more rigidly, smaller follows the surface
          more freely. Must be positive. The recommended range, and how it was measured: the
          README, "Filters and properties".
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ARAPWeightAfterUpdates" label="ARAP Weight After Updates"
                            command="SetARAPWeightAfterUpdates" number_of_elements="1"
                            default_values="0.01">
        <DoubleRangeDomain name="range" min="0.0001" />
        <Documentation>
          The ARAP weight w once a frame's footprints are its own: after a footprint update, or
          from its neighbour's fit. The data term then says where each vertex's footprint is, and a
          weaker prior lets the primitives follow the surface (0.01 lowered the mean error on every
          sequence of the README's Accuracy table). Must be positive.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaxIterations" command="SetMaxIterations" number_of_elements="1"
                         default_values="50" panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" />
        <Documentation>
          The iteration cap of each stage, 1 to 1000 (an iteration is one local and one global
          step). Stage 1 converged in tens of iterations on horse-gallop.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ConvergenceTolerance" command="SetConvergenceTolerance"
                            number_of_elements="1" default_values="1e-6"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          A stage stops when the relative decrease of the energy over an iteration falls to this
          (0 to 0.1). It sets how exactly a rigid motion of the reference frame is followed:
          about 3e-5 of the diagonal at 1e-6, 3e-7 at 1e-10.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="OptimizeRadii" command="SetOptimizeRadii" number_of_elements="1"
                         default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool" />
        <Documentation>
          After fitting the centres (stage 1), fit centres and radii together (stage 2). Radii
          stay at least 1% of their reference value.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="CorrespondenceRule" command="SetCorrespondenceRule"
                         number_of_elements="1" default_values="0" panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Squared" />
          <Entry value="1" text="Signed" />
        </EnumerationDomain>
        <Documentation>
          How a reference vertex picks its medial primitive. Squared (the appendix's rule, the
          default): the smallest squared distance E_d, i.e. the primitive whose boundary is
          nearest. Signed: the smallest signed distance, i.e. the primitive that defines the
          envelope there (lower mean error on horse-gallop, but more radii at their bound).
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TargetError" label="Target Error" command="SetTargetError"
                            number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Error-targeted refinement (dmat-fit --target-error): after the fit, where a frame's max
          error is above this (a fraction of the reference frame's bounding-box diagonal, e.g.
          0.01 for 1 %), spheres are added to the one medial mesh (an edge of the primitive
          that carries the error is split, in the reference frame, so every frame gets the same
          new sphere) and the sequence is refitted, until every frame meets the target or the
          mesh has Maximum Number Of Spheres. 0 (the default): no refinement. Reference In Use
          then says how many spheres the refined mesh has and whether the target was met (a
          warning when it was not). A refining fit holds every time step and refits them all
          after each refinement, so it takes several fits' time.
        </Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="TargetMeanError" label="Target Mean Error"
                            command="SetTargetMeanError" number_of_elements="1" default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          The same target on every frame's mean error (dmat-fit --target-mean); 0 (the
          default): none. With Target Error too, both must be met.
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="MaximumNumberOfSpheres" label="Maximum Number Of Spheres"
                         command="SetMaximumNumberOfSpheres" number_of_elements="1"
                         default_values="0">
        <IntRangeDomain name="range" min="0" />
        <Documentation>
          The sphere budget of the refinement (dmat-fit --max-spheres): it stops there, with a
          warning, when a frame still misses the target. 0 (the default): twice the reference
          medial mesh's spheres; else 2 to 100000. Greyed out while neither target is set.
        </Documentation>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="or">
              <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                       property="TargetError" value="0" inverse="1" />
              <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                       property="TargetMeanError" value="0" inverse="1" />
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="FitTimeLimit" label="Fit Time Limit" command="SetFitTimeLimit"
                            number_of_elements="1" default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0" />
        <Documentation>
          Seconds a fit may take, the medial axis transform included; a fit over its limit stops
          with an error and empty outputs. 0 (the default): no limit. ParaView 5.11's stop button
          cannot abort a filter, so this is the way to bound a long fit there (horse-gallop's 48
          frames of 8431 vertices take 3 to 4.5 s on 2 cores with a given 200-sphere reference, about 2 s
          more when the filter computes that reference).
        </Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="NumberOfThreads" label="Number Of Threads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="-1" panel_visibility="advanced">
        <IntRangeDomain name="range" min="-1" />
        <Documentation>
          Threads of the fit (correspondences, errors, the medial axis transform of the reference)'s parallel loops (OpenMP). -1 (the default): the
          OMP_NUM_THREADS environment variable, or all cores where it is unset; 0: all cores;
          N: N threads. Never more than the cores: a larger count is used as the cores, with a
          warning. The results are the same, bit for bit, for any count. Under MPI with several
          ranks on one machine, set cores / ranks (or OMP_NUM_THREADS) so the ranks do not
          compete for the cores.
        </Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="TimestepValues" repeatable="1" information_only="1">
        <TimeStepsInformationHelper />
        <Documentation>The time steps of the medial mesh and the surface: the input's.</Documentation>
      </DoubleVectorProperty>
      <PropertyGroup label="Reference">
        <Property name="ReferenceMedialMeshFileName" />
        <Property name="ReferenceInUse" />
        <Property name="ReferenceFrame" />
        <Property name="AutomaticReferenceFrame" />
        <Property name="NumberOfSpheres" />
        <Property name="SequencePlacedSpheres" />
      </PropertyGroup>
      <PropertyGroup label="Fit">
        <Property name="ARAPWeight" />
        <Property name="ARAPWeightAfterUpdates" />
        <Property name="OptimizeRadii" />
        <Property name="CorrespondenceRule" />
        <Property name="MaxIterations" />
        <Property name="ConvergenceTolerance" />
        <Property name="FitTimeLimit" />
        <Property name="NumberOfThreads" />
      </PropertyGroup>
      <PropertyGroup label="Refinement">
        <Property name="TargetError" />
        <Property name="TargetMeanError" />
        <Property name="MaximumNumberOfSpheres" />
      </PropertyGroup>
      <OutputPort name="Medial Mesh" index="0" id="port0" />
      <OutputPort name="Surface Error" index="1" id="port1" />
      <OutputPort name="Frame Errors" index="2" id="port2" />
      <Hints>
        <ShowInMenu category="Medial Axis" />
        <View type="XYChartView" port="2" />
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
