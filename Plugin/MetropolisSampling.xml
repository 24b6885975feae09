<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="TornadoSource" class="vtkTornadoSource" label="Tornado Source">
      <Documentation short_help="Crawfis's procedural tornado volume."
                     long_help="Crawfis's procedural tornado vector field on a regular grid.">
        R. Crawfis's tornado (Ohio State University), the 256x256x256 regular volume of the
        Metropolis sampling paper's Table 1. Point arrays Velocity (3 components) and
        VelocityMagnitude, unit spacing, origin at 0. The magnitude peaks along the funnel.
      </Documentation>
      <IntVectorProperty name="Dimensions" command="SetDimensions" number_of_elements="3"
                         default_values="256 256 256">
        <IntRangeDomain name="range" min="2 2 2"/>
        <Documentation>Point counts along x, y and z.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Time" command="SetTime" number_of_elements="1"
                            default_values="0">
        <Documentation>The formula's time argument: the funnel turns as it grows.</Documentation>
      </DoubleVectorProperty>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="MetropolisPointSampler" class="vtkMetropolisPointSampler"
                 label="Metropolis Point Sampler">
      <Documentation short_help="Draw points distributed as a transfer-function density."
                     long_help="Grid-independent Metropolis sampling of a volume (Tanaka et al. 2007).">
        A transfer function turns the chosen scalar into a density rho &gt;= 0 and Metropolis
        chains draw NumberOfPoints points distributed as rho, on any data set with 3-D cells
        (image data, rectilinear, structured and unstructured grids). Output: the points with
        point arrays Density and the interpolated scalar, and field data TotalMass,
        SourceBounds, AcceptanceRate, EffectiveSampleSize, NumberOfChains and Seed.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" number_of_components="any"
                          attribute_type="any"/>
        <Documentation>A volume: any vtkDataSet with 3-D cells.</Documentation>
      </InputProperty>
      <StringVectorProperty name="Scalars" command="SetInputArrayToProcess"
                            number_of_elements="5" element_types="0 0 0 0 2"
                            label="Scalars">
        <ArrayListDomain name="array_list" input_domain_name="input_array">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </ArrayListDomain>
        <Documentation>The scalar the transfer function maps to density: point data (the
        cell's interpolation) or cell data (constant per cell). Vectors use their magnitude
        unless ScalarComponent picks a component.</Documentation>
      </StringVectorProperty>
      <ProxyProperty name="TransferFunction" command="SetTransferFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>Scalar to density (a piecewise function, for example the array's
        opacity transfer function). Unset: a ramp from 0 at the array's minimum to 1 at its
        maximum. Negative values are an error.</Documentation>
      </ProxyProperty>
      <IdTypeVectorProperty name="NumberOfPoints" command="SetNumberOfPoints"
                            number_of_elements="1" default_values="1000000">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Total points over all chains. Time and memory grow linearly (about
        40 bytes a point); the image noise falls as 1/sqrt(points).</Documentation>
      </IdTypeVectorProperty>
      <DoubleVectorProperty name="StepLength" command="SetStepLength" number_of_elements="1"
                            default_values="5">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Rule 1's lambda in units of the characteristic cell size h (the cube
        root of the mean volume of the non-zero cells: the voxel width on image data). The
        paper uses 5. Every positive value is exact; it changes only how fast the chain
        mixes.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="JumpInterval" command="SetJumpInterval" number_of_elements="1"
                         default_values="30">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Mean steps between random jumps (Rule 3), which let the chain move
        between disconnected regions. 0 disables jumps.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="BurnIn" command="SetBurnIn" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Steps discarded at the start of each chain. Chains start at exact
        draws from the density, so 0 is unbiased.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1"
                         default_values="0">
        <Documentation>Seed of the random streams. Same seed and chains: same points,
        whatever the thread count.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfChains" command="SetNumberOfChains"
                         number_of_elements="1" default_values="16"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Independent chains sharing the points; also the most threads that
        can work at once. The output depends on it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>OpenMP threads; 0 uses all cores. Never changes the output.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ProposalRules" command="SetProposalRules"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Paper"/>
          <Entry value="1" text="Exact"/>
        </EnumerationDomain>
        <Documentation>Exact: every proposal kernel leaves the density invariant (walks
        outside the data are rejections; jumps land uniformly in the non-zero cells). Paper:
        Rules 2 and 3 as written (jumps to non-zero grid vertices), a heuristic with a small
        measurable bias.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Classification" command="SetClassification"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="PreClassification"/>
          <Entry value="1" text="PostClassification"/>
        </EnumerationDomain>
        <Documentation>PreClassification (the paper's): the transfer function at the
        vertices, then interpolation. PostClassification: interpolate the scalar, then apply
        the function (sharper features; not the paper's method).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ScalarComponent" command="SetScalarComponent"
                         number_of_elements="1" default_values="-1"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="-1"/>
        <Documentation>Component of a multi-component array; -1 uses the magnitude.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="OutputPointsPrecision" command="SetOutputPointsPrecision"
                         number_of_elements="1" default_values="2"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Single"/>
          <Entry value="1" text="Double"/>
          <Entry value="2" text="Default"/>
        </EnumerationDomain>
        <Documentation>Default: single precision where it resolves a thousandth of a cell
        everywhere in the data, otherwise double (data far from the origin).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GenerateVertices" command="SetGenerateVertices"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>One vertex cell per point so the cloud renders as it is.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseImageFastPath" command="SetUseImageFastPath"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>On image data, locate cells by arithmetic instead of the cell
        locator: the same densities, several times faster.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Metropolis Sampling"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
