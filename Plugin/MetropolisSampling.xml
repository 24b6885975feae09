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
      <IntVectorProperty name="GenerateVelocity" command="SetGenerateVelocity"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Also generate the 3-component Velocity array (12 bytes a point). Off:
        only VelocityMagnitude (4 bytes a point), so that a 1024^3 tornado is a 4.3 GB volume
        instead of 17 GB.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="Metropolis Sampling"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>

  <ProxyGroup name="filters">
    <SourceProxy name="MetropolisPointSampler" class="vtkMetropolisPointSampler"
                 label="Metropolis Point Sampler">
      <Documentation short_help="Draw points distributed as a transfer-function density."
                     long_help="Grid-independent Metropolis sampling of a volume (Tanaka et al. 2007).">
        A transfer function turns the chosen scalar into a density rho &gt;= 0 and Metropolis
        chains draw NumberOfPoints points distributed as rho, on any data set with 3-D cells
        (image data, rectilinear, structured and unstructured grids) or a composite of them.
        Output Points: the points with point arrays Density and the interpolated scalar (and
        Colors with a ColorTransferFunction) and field data on the sampling (the total mass,
        the source bounds, chain diagnostics). Output Density Field: the input's cells with
        their mean density. The full list of arrays is in vtkMetropolisPointSampler.h and
        Docs/Sampler.md.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" number_of_components="any"
                          attribute_type="any"/>
        <Documentation>A volume: any vtkDataSet with 3-D cells, or a composite data set
        of them.</Documentation>
      </InputProperty>

      <!-- Density -->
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
      <IntVectorProperty name="FollowColorMapOpacity" number_of_elements="1"
                         default_values="1" label="Follow Color Map Opacity">
        <BooleanDomain name="bool"/>
        <Documentation>In the GUI: the density is the opacity function the Color Map Editor
        edits for the Scalars array (as the Volume representation uses it). Edit the curve
        there (tick "Enable opacity mapping for surfaces" to see it); the sampler re-samples
        once, at Apply (or at once with auto-apply), not while the curve is dragged. Off, or
        a TransferFunction given when the sampler is made (a script, a state file): that
        function is used as it is. No effect in pvpython: set TransferFunction, for example
        to GetOpacityTransferFunction('array').</Documentation>
      </IntVectorProperty>
            <ProxyProperty name="TransferFunction" command="SetTransferFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>Scalar to density (a piecewise function, for example the array's
        opacity transfer function; in the GUI, with Follow Color Map Opacity, a copy of
        the Color Map Editor's that Apply brings up to date). Unset: a ramp from 0 at the array's minimum to 1 at its
        maximum. Negative values are an error.</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ColorTransferFunction" command="SetColorTransferFunction"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables"/>
        </ProxyGroupDomain>
        <Documentation>Optional scalar to colour, for example the array's colour map
        (GetColorTransferFunction('VelocityMagnitude')): each point gets an RGB array Colors
        (3 bytes) from its scalar, and the accumulator's illuminant models average it into a
        colour image (RGB). Unset: no colours. Its cost: see Docs/PERFORMANCE.md.</Documentation>
      </ProxyProperty>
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

      <!-- Sampling -->
      <IntVectorProperty name="NumberOfPoints" command="SetNumberOfPoints"
                         number_of_elements="1" default_values="1000000">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Total points over all chains and all blocks of a composite input (at
        most 2^31 - 1 from ParaView; the accumulator's NumberOfPasses keeps only a part of
        them in memory at a time). Time and memory grow linearly; the image noise falls as
        1/sqrt(points).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1"
                         default_values="0">
        <Documentation>Seed of the random streams. Same seed and chains: same points,
        whatever the thread count.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SamplingMethod" command="SetSamplingMethod"
                         number_of_elements="1" default_values="2"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="2" text="Automatic"/>
          <Entry value="0" text="Metropolis"/>
          <Entry value="1" text="Independent"/>
        </EnumerationDomain>
        <Documentation>Automatic (default): a pilot of each method (100,000 points, a fixed
        seed; a few percent of a 4M-point run) and the points drawn with the one that
        reaches a given image error sooner on this data; the output's field data names it
        (SamplingMethod) with the pilots' figures. Metropolis: the paper's chains. Independent:
        exact independent draws (a cell by volume x bound, a uniform point in it, accepted
        with probability rho / bound), uncorrelated, one rejection test per candidate; the
        chain settings do not apply to them. Measured choices and times: Docs/PERFORMANCE.md,
        "Automatic".</Documentation>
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
        bias.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="StepLength" command="SetStepLength" number_of_elements="1"
                            default_values="5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Rule 1's lambda in units of the characteristic cell size h (the cube
        root of the mean volume of the non-zero cells: the voxel width on image data). The
        paper uses 5. Every positive value is exact; it changes only how fast the chain
        mixes.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="JumpInterval" command="SetJumpInterval" number_of_elements="1"
                         default_values="30" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Mean steps between random jumps (Rule 3), which let the chain move
        between disconnected regions. 0 disables jumps.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BurnIn" command="SetBurnIn" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Steps discarded at the start of each chain. Chains start at exact
        draws from the density, so 0 is unbiased.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfChains" command="SetNumberOfChains"
                         number_of_elements="1" default_values="16"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Independent chains sharing the points; also the most threads that
        can work at once. The output depends on it.</Documentation>
      </IntVectorProperty>

      <!-- Output -->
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

      <!-- Performance: none of these changes the output. -->
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>OpenMP threads; 0 uses all cores. Never changes the output.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseImageFastPath" command="SetUseImageFastPath"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>On image data, locate cells by arithmetic instead of the cell
        locator: the same densities, faster.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseTetrahedralFastPath" command="SetUseTetrahedralFastPath"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>On unstructured grids of tetrahedra only, locate cells by their
        barycentric maps and a bin grid instead of the cell locator: the same densities
        (exact inside each cell, where VTK's cells extrapolate up to 1e-3 outside), faster,
        for extra memory per tetrahedron.</Documentation>
      </IntVectorProperty>

      <!-- Information only (a diagnostic for tests): never shown. -->
      <IdTypeVectorProperty name="NumberOfSetUps" command="GetNumberOfSetUps"
                            information_only="1" panel_visibility="never">
        <SimpleIdTypeInformationHelper/>
        <Documentation>How many times the sampler has built its density set-up (scalars,
        densities, cell tables, locator). It is kept between executions and reused while the
        data, the sampler's properties and the number of passes are unchanged. A
        diagnostic.</Documentation>
      </IdTypeVectorProperty>

      <PropertyGroup label="Density">
        <Property name="Scalars"/>
        <Property name="FollowColorMapOpacity"/>
        <Property name="TransferFunction"/>
        <Property name="ColorTransferFunction"/>
        <Property name="Classification"/>
        <Property name="ScalarComponent"/>
      </PropertyGroup>
      <PropertyGroup label="Sampling">
        <Property name="NumberOfPoints"/>
        <Property name="Seed"/>
        <Property name="SamplingMethod"/>
        <Property name="ProposalRules"/>
        <Property name="StepLength"/>
        <Property name="JumpInterval"/>
        <Property name="BurnIn"/>
        <Property name="NumberOfChains"/>
      </PropertyGroup>
      <PropertyGroup label="Output">
        <Property name="OutputPointsPrecision"/>
        <Property name="GenerateVertices"/>
      </PropertyGroup>
      <PropertyGroup label="Performance">
        <Property name="NumberOfThreads"/>
        <Property name="UseImageFastPath"/>
        <Property name="UseTetrahedralFastPath"/>
      </PropertyGroup>

      <OutputPort name="Points" index="0"/>
      <OutputPort name="Density Field" index="1"/>
      <Hints>
        <ShowInMenu category="Metropolis Sampling"/>
        <Visibility replace_input="0"/>
        <RepresentationType view="RenderView" type="Metropolis Image" port="0"/>
        <RepresentationType view="RenderView" type="Outline" port="1"/>
      </Hints>
    </SourceProxy>

    <SourceProxy name="ParticleImageAccumulator" class="vtkParticleImageAccumulator"
                 label="Particle Image Accumulator">
      <Documentation short_help="Project sampled points into an image (X-ray, illuminant, attenuated)."
                     long_help="The three rendering models of Metropolis point sampling (Tanaka et al. 2007).">
        Projects the points (parallel projection along ViewDirection) and averages them per
        pixel: XRay counts points (the column integral of rho); Illuminant averages rho (int
        rho^2 / int rho along the ray); AttenuatedIlluminant weights each point by
        a / ((z_max - z)^2 + a), z_max being the front face of the region where rho &gt; 0,
        found from the Source grid (connect the sampler's Density Field output) or, without
        it, from the points (slightly biased towards the front). The image covers the
        projected SourceBounds, so images of one scene align whatever the seed or point
        count. Point arrays: Intensity (0..MaximumIntensity), Estimate (the model's limit),
        the model's raw sums and, with coloured points, the colour image RGB; the full list
        is in vtkParticleImageAccumulator.h and Docs/Accumulator.md.
      </Documentation>
      <InputProperty name="Input" port_index="0" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkPointSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array" attribute_type="point" number_of_components="1"/>
        <Documentation>Points with a point array Density: the sampler's Points output (a
        point set, or a composite data set of them).</Documentation>
      </InputProperty>
      <InputProperty name="Source" port_index="1" command="SetInputConnection"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkDataSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
        <Documentation>Optional, and not asked for when the filter is made: the grid with a
        cell or point array Density from which AttenuatedIlluminant finds z_max exactly.
        Left empty, the accumulator takes the sampler's Density Field itself (Use Sampler
        Density Field).</Documentation>
        <Hints>
          <Optional/>
        </Hints>
      </InputProperty>
      <InputProperty name="Occluder" port_index="2" command="SetInputConnection"
                     null_on_empty="1" panel_visibility="never">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkImageData"/>
        </DataTypeDomain>
        <Documentation>Optional: opaque geometry in front of the points, as image data of
        the output's size whose scalars are each pixel's depth of the nearest surface.
        Points behind it are left out.</Documentation>
        <Hints>
          <Optional/>
        </Hints>
      </InputProperty>
      <IntVectorProperty name="ComputeOpacity" command="SetComputeOpacity"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Also write each pixel's opacity (array Opacity): how much of what
        lies behind the cloud its column hides, from the density along it.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="OpacityUnitDistance" command="SetOpacityUnitDistance"
                            number_of_elements="1" default_values="0"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The length over which a column of density 1 hides all but 1/e of
        what lies behind it. 0: the sampled grid's cell size.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseSamplerDensityField" command="SetUseSamplerDensityField"
                         number_of_elements="1" default_values="1" panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>With Source empty: the grid for z_max is the Density Field of the
        Metropolis Point Sampler the points come from (exact z_max, no second input to
        pick). Off: z_max from the pixels' points (slightly behind the true face).</Documentation>
      </IntVectorProperty>

      <!-- Model -->
      <IntVectorProperty name="RenderingModel" command="SetRenderingModel"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="XRay"/>
          <Entry value="1" text="Illuminant"/>
          <Entry value="2" text="AttenuatedIlluminant"/>
        </EnumerationDomain>
        <Documentation>XRay (eq. 4): points per pixel. Illuminant (eq. 5): mean density of
        the pixel's points. AttenuatedIlluminant (eqs. 6-7): depth-weighted mean density, an
        effect like opacity without sorting. Each costs one pass over the points; the
        attenuated model also intersects one ray per pixel with the grid.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AttenuationA" command="SetAttenuationA"
                            number_of_elements="1" default_values="50">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>a of eq. 7, in squared world units (must be &gt; 0): a point sqrt(a)
        behind the front face weighs half as much as one on it. The paper uses 50, 100 and
        300 on unit-spacing grids. Very large a gives the Illuminant image.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="RenderingModel" value="2"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseColors" command="SetUseColors" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>When the points carry Colors (the sampler's ColorTransferFunction),
        Illuminant and AttenuatedIlluminant also output an RGB image: each particle glows
        with its density times its colour, averaged as the density is (white particles give
        the grey image). Colour by RGB with Map Scalars off to see it. X-ray ignores colours.
        Its cost: see Docs/PERFORMANCE.md.</Documentation>
      </IntVectorProperty>

      <!-- Image -->
      <DoubleVectorProperty name="ViewDirection" command="SetViewDirection"
                            number_of_elements="3" default_values="0 0 -1">
        <Documentation>The direction the viewer looks along (parallel projection). The
        default looks down -z from above: z_max is the face nearest +z.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ViewUp" command="SetViewUp" number_of_elements="3"
                            default_values="0 1 0">
        <Documentation>Up in the image; must not be parallel to ViewDirection.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ViewCenter" command="SetViewCenter" number_of_elements="3"
                            default_values="0 0 0">
        <Documentation>With ViewHeight > 0: the world point at the image's centre (a render
        view's focal point).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ViewHeight" command="SetViewHeight" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>0: the image covers the projection of the sampled grid's bounds, so
        images of one scene align pixel for pixel. Above 0: the image is a window this many
        world units tall (square pixels) around ViewCenter, what a render view with parallel
        projection shows for parallel scale ViewHeight / 2; points outside it are left out
        (OutsidePoints). Macros > Metropolis_Image_From_Camera sets both from the
        view.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="2"
                         default_values="0 0">
        <IntRangeDomain name="range" min="0 0"/>
        <Documentation>Image size W x H. 0 chooses: image data seen along an axis gets its
        point counts (256 x 256 for a 256^3 volume), anything else 512 pixels along the
        longer side. At a fixed number of points the pixel noise grows with the resolution
        (X-ray relative error about sqrt(pixels / points) for a uniform column).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaximumIntensity" command="SetMaximumIntensity"
                            number_of_elements="1" default_values="255"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>I_max: the Intensity of the brightest pixel.</Documentation>
      </DoubleVectorProperty>

      <!-- Performance and streaming: none of these changes the image. -->
      <IntVectorProperty name="NumberOfPasses" command="SetNumberOfPasses"
                         number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Streaming for point counts beyond memory: the sampler draws and this
        filter adds the points in this many passes, so only 1/NumberOfPasses of them exists at
        a time. The image is the one-pass image (the chains carry on between passes; counts
        equal exactly), and the sampler keeps its set-up between passes; the attenuated
        model sweeps twice when pixels need z_max from the points (no Source connected).
        Needs the Metropolis Point Sampler upstream; hide its point display (showing the
        points asks for all of them). Memory and time: see Docs/PERFORMANCE.md.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>OpenMP threads for z_max; 0 uses all cores.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseImageFastPath" command="SetUseImageFastPath"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Find z_max from the grid in closed form instead of VTK's cell
        intersection, with the same depths: image data seen along an axis walks its cell
        columns, image data seen obliquely and all-tetrahedra grids meet each pixel's line
        directly. Its speed-up: see Docs/PERFORMANCE.md.</Documentation>
      </IntVectorProperty>

      <PropertyGroup label="Model">
        <Property name="RenderingModel"/>
        <Property name="AttenuationA"/>
        <Property name="UseColors"/>
        <Property name="UseSamplerDensityField"/>
      </PropertyGroup>
      <PropertyGroup label="Image">
        <Property name="ViewDirection"/>
        <Property name="ViewUp"/>
        <Property name="ViewCenter"/>
        <Property name="ViewHeight"/>
        <Property name="Resolution"/>
        <Property name="MaximumIntensity"/>
      </PropertyGroup>
      <PropertyGroup label="Performance and Streaming">
        <Property name="NumberOfPasses"/>
        <Property name="NumberOfThreads"/>
        <Property name="UseImageFastPath"/>
      </PropertyGroup>

      <Hints>
        <ShowInMenu category="Metropolis Sampling"/>
        <Visibility replace_input="0"/>
        <RepresentationType view="RenderView" type="Slice"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
