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
      <Documentation short_help="Scatter points through a volume where its opacity is high."
                     long_help="Draws points spread through a volume as densely as its transfer function says (Metropolis sampling).">
        Scatters points through a volume: many where the transfer function (by default the
        Color Map Editor's opacity for the Scalars array) is high, none where it is zero.
        Seen as Metropolis Image, the points form a picture like a volume rendering that
        follows the camera without sampling again. Works on any volume with 3-D cells
        (image data, rectilinear, structured and unstructured grids, and composites of
        them). Output Points: the points, with their Density and the scalar at each point.
        Output Density Field: the input's cells with their mean density.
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
        <Documentation>A volume: any data set with 3-D cells, or a composite of
        them.</Documentation>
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
        <Documentation>The array the points follow: its opacity in the Color Map Editor
        (or the transfer function) decides how many points land where. Point or cell data;
        a vector array uses its magnitude unless Scalar Component picks a component.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="FollowColorMapOpacity" number_of_elements="1"
                         default_values="1" label="Follow Color Map Opacity">
        <BooleanDomain name="bool"/>
        <Documentation>Take the density from the opacity curve the Color Map
        Editor shows for the Scalars array, as the Volume representation does. Edit the
        curve there (tick "Enable opacity mapping for surfaces" if it is hidden), then press
        Apply: the points are drawn again once, not while you drag. Saved with the state.
        Off: the sampler keeps the curve it has. In Python scripts set Transfer Function
        instead.</Documentation>
      </IntVectorProperty>
            <ProxyProperty name="TransferFunction" command="SetTransferFunction">
        <ProxyGroupDomain name="groups">
          <Group name="piecewise_functions"/>
        </ProxyGroupDomain>
        <Documentation>The curve from scalar value to density. With Follow Color
        Map Opacity it is the sampler's own copy of the Color Map Editor's curve, brought up
        to date by Apply. Unset: the density rises evenly from the array's minimum to its
        maximum.</Documentation>
      </ProxyProperty>
      <ProxyProperty name="ColorTransferFunction" command="SetColorTransferFunction"
                     null_on_empty="1">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables"/>
        </ProxyGroupDomain>
        <Documentation>Optional colour map that gives every point a colour
        from its scalar (an array Colors), for the Particle Image Accumulator's colour
        image. Unset: no colours on the points (the Metropolis Image colours them through
        its own colour map anyway).</Documentation>
      </ProxyProperty>
      <IntVectorProperty name="Classification" command="SetClassification"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="PreClassification"/>
          <Entry value="1" text="PostClassification"/>
        </EnumerationDomain>
        <Documentation>PreClassification: the density is computed at the grid's
        points and blended in between (smooth). PostClassification: the scalar is blended
        first and then turned into density (sharper edges where the curve changes
        quickly).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="TransferFunctionMode" command="SetTransferFunctionMode"
                         number_of_elements="1" default_values="0"
                         label="Transfer Function Mode">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Density"/>
          <Entry value="1" text="Opacity"/>
          <Entry value="2" text="UnstructuredOpacity"/>
        </EnumerationDomain>
        <Documentation>Density (the paper's): the curve's value is the density of
        points. Opacity: the curve is an opacity, read as the Volume representation reads
        the Color Map Editor's opacity: the density is the extinction
        -ln(1 - opacity) / Scalar Opacity Unit Distance, so that the Metropolis Image's
        EmissionAbsorption model draws the picture the Volume representation draws (use
        PostClassification for the same interpolation as its ray casters).
        UnstructuredOpacity: the opacity as the Volume representation reads it on
        unstructured grids (projected tetrahedra, the unstructured ray caster), whose
        extinction is opacity / unit distance: a curve of 0.63 there looks like 0.47 on
        image data.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ScalarOpacityUnitDistance"
                            command="SetScalarOpacityUnitDistance"
                            number_of_elements="1" default_values="1.0"
                            label="Scalar Opacity Unit Distance">
        <BoundsDomain name="bounds" mode="approximate_cell_length">
          <RequiredProperties>
            <Property name="Input" function="Input"/>
          </RequiredProperties>
        </BoundsDomain>
        <Documentation>Opacity mode: the distance over which the curve's opacity
        applies, as the Volume representation's property of the same name (by default the
        same: the data's diagonal over the cube root of its cell count). Halving it makes
        the volume look twice as thick.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="TransferFunctionMode" value="0" inverse="1"/>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="MaximumOpacity" command="SetMaximumOpacity"
                            number_of_elements="1" default_values="0.999"
                            panel_visibility="advanced" label="Maximum Opacity">
        <DoubleRangeDomain name="range" min="0" max="0.999999"/>
        <Documentation>Opacity mode: opacities above this count as this (an opacity
        of 1 would be an infinite density). At 0.999 a layer one unit distance thick lets
        0.1% of the light through, where a ray caster lets none.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="TransferFunctionMode" value="1"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="ScalarComponent" command="SetScalarComponent"
                         number_of_elements="1" default_values="-1"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="-1"/>
        <Documentation>Which component of a vector array to use; -1 uses the
        vector's length.</Documentation>
      </IntVectorProperty>

      <!-- Sampling -->
      <IntVectorProperty name="NumberOfPoints" command="SetNumberOfPoints"
                         number_of_elements="1" default_values="1000000">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>How many points to draw. More points give a smoother, less
        noisy picture; time and memory grow in proportion.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1"
                         default_values="0">
        <Documentation>Starting value of the random numbers: the same seed gives the same
        points, another seed the same picture with different noise.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SamplingMethod" command="SetSamplingMethod"
                         number_of_elements="1" default_values="2"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="2" text="Automatic"/>
          <Entry value="0" text="Metropolis"/>
          <Entry value="1" text="Independent"/>
        </EnumerationDomain>
        <Documentation>How the points are drawn. Automatic: tries both methods
        briefly and uses the one that gives a clean picture sooner on this data.
        Metropolis: random walks through the volume (the chain settings below apply).
        Independent: every point drawn on its own, uncorrelated (the chain settings do
        not apply).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="ProposalRules" command="SetProposalRules"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Paper"/>
          <Entry value="1" text="Exact"/>
        </EnumerationDomain>
        <Documentation>Exact: the walks follow the density exactly. Paper: the moves
        of the original method, slightly biased, for comparison with it.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                   property="SamplingMethod" value="1" inverse="1"/>
        </Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="StepLength" command="SetStepLength" number_of_elements="1"
                            default_values="5" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>How far a walk moves at each step, in cells. Any value is
        correct; it only changes how quickly the walk explores the volume.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                   property="SamplingMethod" value="1" inverse="1"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="JumpInterval" command="SetJumpInterval" number_of_elements="1"
                         default_values="30" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>How often, on average, a walk jumps to a random place, so that it
        also reaches parts of the volume that are not connected. 0: never.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                   property="SamplingMethod" value="1" inverse="1"/>
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="BurnIn" command="SetBurnIn" number_of_elements="1"
                         default_values="0" panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Steps thrown away at the start of each walk. The walks start in
        the right places already, so 0 is fine.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="enabled_state"
                                   property="SamplingMethod" value="1" inverse="1"/>
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfChains" command="SetNumberOfChains"
                         number_of_elements="1" default_values="16"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>How many random walks share the points; also the most threads
        that can work at once. Changing it changes the points.</Documentation>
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
        <Documentation>Default: single precision unless the data is so far from
        the origin that it would blur the points; then double.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GenerateVertices" command="SetGenerateVertices"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Give each point a vertex cell, so that other
        representations (Points, Surface) draw the cloud.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="GenerateNormals" command="SetGenerateNormals"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Give each point the gradient of the sampled scalar, from the
        cell the point lies in: "Normals" (unit, pointing down the gradient, out of bright
        regions, as VTK's volume mappers shade; the active normals) and
        "GradientMagnitude" (scalar units per world unit). Cell-data scalars use the
        point data Cell Data to Point Data would give them. The points stay the same.
        Costs 16 bytes a point and a pass over the points after sampling: about 0.5 s
        for 10 million points on a 256^3 image, 0.4-0.7 s for 2 million on a million
        tetrahedra (2 threads).</Documentation>
      </IntVectorProperty>

      <!-- Performance: none of these changes the output. -->
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Threads to use; 0 uses all cores. Never changes the
        points.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseImageFastPath" command="SetUseImageFastPath"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>On image data, find cells by arithmetic: the same points,
        faster.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseTetrahedralFastPath" command="SetUseTetrahedralFastPath"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>On grids made only of tetrahedra, a faster way to find
        cells: the same points, for some extra memory.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="BlockDrawMinimumVertices"
                         command="SetBlockDrawMinimumVertices"
                         number_of_elements="1" default_values="33554432"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>On image data of at least this many vertices (default 2^25, a
        322^3 volume), the Independent and Automatic methods draw their points by blocks
        of 8^3 cells, without the per-cell tables: exact independent points as before,
        other ones for the same seed, for about 2 bytes a vertex less and a set-up 1.5-3x
        faster (at 1024^3: 3.4-6.6 s instead of 10-16 s), each point about as fast on a
        kept set-up. Automatic then skips its pilots. Such a volume whose scalars are read in
        place (finite float, 8- or 16-bit integers) stores no density at all: rho is computed
        from the scalars where it is read, and the Density Field's Density when it is read
        (4 bytes a vertex less: 4.3 GB at 1024^3; the first update at 1024^3 about 4.5 s
        instead of 7.2-7.4 s; the same points and values). Larger than the volume (up to
        2147483647): by each cell's mass; 0: by blocks at any size.</Documentation>
      </IntVectorProperty>

      <!-- The preview: set by the GUI's behaviour (pqMetropolisRefinementBehavior) on every
           sampler it creates, never shown, saved or traced, so that scripts and state files
           get the full run at once. -->
      <IdTypeVectorProperty name="PreviewPoints" command="SetPreviewPoints"
                            number_of_elements="1" default_values="0" is_internal="1"
                            panel_visibility="never">
        <Documentation>Points of the preview drawn before the full run when a large image
        volume (at least 2^25 vertices) has to be prepared again: exact draws of the same
        density, fewer of them, in about a second; the next update runs in full. 0: no
        preview.</Documentation>
      </IdTypeVectorProperty>
      <IntVectorProperty name="PreviewShown" command="GetPreviewShown"
                         information_only="1" panel_visibility="never">
        <SimpleIntInformationHelper/>
        <Documentation>Whether the last output is a preview.</Documentation>
      </IntVectorProperty>
      <Property name="RefinePreview" command="RefinePreview" is_internal="1"
                panel_visibility="never">
        <Documentation>After a preview, the next update runs in full.</Documentation>
      </Property>

      <!-- Information only (a diagnostic for tests): never shown. -->
      <IdTypeVectorProperty name="NumberOfSetUps" command="GetNumberOfSetUps"
                            information_only="1" panel_visibility="never">
        <SimpleIdTypeInformationHelper/>
        <Documentation>How many times the sampler has prepared the volume for
        sampling (it reuses the preparation while the data and settings stay the same). A
        diagnostic.</Documentation>
      </IdTypeVectorProperty>

      <PropertyGroup label="Density">
        <Property name="Scalars"/>
        <Property name="FollowColorMapOpacity"/>
        <Property name="TransferFunction"/>
        <Property name="ColorTransferFunction"/>
        <Property name="TransferFunctionMode"/>
        <Property name="ScalarOpacityUnitDistance"/>
        <Property name="MaximumOpacity"/>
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
        <Property name="GenerateNormals"/>
      </PropertyGroup>
      <PropertyGroup label="Performance">
        <Property name="NumberOfThreads"/>
        <Property name="UseImageFastPath"/>
        <Property name="UseTetrahedralFastPath"/>
        <Property name="BlockDrawMinimumVertices"/>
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
      <Documentation short_help="Turn sampled points into an image (X-ray, illuminant, attenuated)."
                     long_help="Makes an image from a Metropolis Point Sampler's points with one of three rendering models.">
        Makes an image, as data, from a Metropolis Point Sampler's points: the picture the
        Metropolis Image representation draws, for a fixed direction, with its values
        (Intensity in grey and, with coloured points, the colour image RGB). Use it to
        save, compare or process the picture; to look at the volume, the Metropolis Image
        representation of the sampler's points is simpler.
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
        <Documentation>The Metropolis Point Sampler's Points output.</Documentation>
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
        <Documentation>Optional: the grid whose front surface the AttenuatedIlluminant
        model measures depth from. Left empty, the sampler's Density Field is used (see Use
        Sampler Density Field).</Documentation>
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
      <IntVectorProperty name="Shade" command="SetShade" number_of_elements="1"
                         default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Light the particles from the viewer, as the Volume
        representation's Shade does, using the points' Normals (tick the sampler's Generate
        Normals). Used by EmissionAbsorption, and by the illuminant models' colour image.
        Costs little here (a few per cent of the image); the normals cost the sampler about
        50-70 ns a point on image data and 16 bytes a point.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Shade: the light every particle gets whatever its normal.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1"
                            default_values="1" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Shade: the light a particle facing the viewer gets (times the
        cosine of its normal's angle to the view).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1"
                            default_values="0" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Shade: the white highlight of particles facing the viewer.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower"
                            number_of_elements="1" default_values="100"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Shade: how tight the highlight is.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ComputeOpacity" command="SetComputeOpacity"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Also write each pixel's opacity (array Opacity): how much of what
        lies behind the cloud its column hides, from the density along it.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="SumArrays" command="SetSumArrays"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>Also write the per-pixel sums the estimates come from (Count,
        DensitySum, WeightSum, WeightedDensitySum, ZMax, ColorSum). Off: only the
        picture's arrays, the same values; 8 to 48 bytes a pixel less to allocate and
        copy each time (2 to 12 MB at 512 x 512).</Documentation>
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
        <Documentation>With Source empty, find the volume's front surface from
        the sampler's own Density Field (exact). Off: estimate it from the points (slightly
        behind the true surface).</Documentation>
      </IntVectorProperty>

      <!-- Model -->
      <IntVectorProperty name="RenderingModel" command="SetRenderingModel"
                         number_of_elements="1" default_values="2">
        <EnumerationDomain name="enum">
          <Entry value="0" text="XRay"/>
          <Entry value="1" text="Illuminant"/>
          <Entry value="2" text="AttenuatedIlluminant"/>
          <Entry value="3" text="EmissionAbsorption"/>
        </EnumerationDomain>
        <Documentation>How the points behind a pixel make its brightness. XRay: the
        more points, the brighter, like an X-ray. Illuminant: the average glow of the
        pixel's particles, front and back alike. AttenuatedIlluminant (default, as in the
        Metropolis Image representation): particles near the front count more, so the front
        hides what is behind it, as in a volume rendering. EmissionAbsorption: the picture
        the Volume representation's ray casters compute (colour and opacity along each
        ray); set the sampler's Transfer Function Mode to Opacity so that the colour map's
        opacity drives it as it drives the Volume representation.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="AttenuationA" command="SetAttenuationA"
                            number_of_elements="1" default_values="50">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>How deep the AttenuatedIlluminant image sees into the volume: a
        smaller value shows only the front surface, a larger one lets more of the inside
        show through (very large values give the Illuminant image). In squared world units:
        a particle sqrt(value) behind the front counts half as much as one on it.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="RenderingModel" value="2"/>
        </Hints>
      </DoubleVectorProperty>
      <IntVectorProperty name="UseColors" command="SetUseColors" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
        <Documentation>With coloured points (the sampler's Color Transfer Function), the
        Illuminant models also make a colour image, RGB (colour by RGB with Map Scalars off
        to see it). X-ray images are always grey.</Documentation>
      </IntVectorProperty>

      <!-- Image -->
      <DoubleVectorProperty name="ViewDirection" command="SetViewDirection"
                            number_of_elements="3" default_values="0 0 -1">
        <Documentation>The direction you look along. The default looks down from
        above (along -z).</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ViewUp" command="SetViewUp" number_of_elements="3"
                            default_values="0 1 0">
        <Documentation>Which way is up in the image; must not be along View
        Direction.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ViewCenter" command="SetViewCenter" number_of_elements="3"
                            default_values="0 0 0">
        <Documentation>The point at the centre of the image, used when View Height is
        set.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ViewHeight" command="SetViewHeight" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>0: the image frames the whole volume, so that images of one scene
        line up. Above 0: the image shows a window this many world units tall around View
        Center (Macros > Metropolis_Image_From_Camera sets both from the current
        view).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="2"
                         default_values="0 0">
        <IntRangeDomain name="range" min="0 0"/>
        <Documentation>The image size in pixels, width and height; 0 chooses it from the
        data. More pixels at the same number of points give a noisier image.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="MaximumIntensity" command="SetMaximumIntensity"
                            number_of_elements="1" default_values="255"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The brightness of the brightest pixel: 255 is
        white.</Documentation>
      </DoubleVectorProperty>

      <!-- Performance and streaming: none of these changes the image. -->
      <IntVectorProperty name="NumberOfPasses" command="SetNumberOfPasses"
                         number_of_elements="1" default_values="1">
        <IntRangeDomain name="range" min="1"/>
        <Documentation>Draw and add the points in this many parts, so that only a part
        of them is in memory at a time: the same image, for point counts that do not fit
        in memory. Needs the Metropolis Point Sampler just upstream; hide the sampler's
        point display meanwhile.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="NumberOfThreads" command="SetNumberOfThreads"
                         number_of_elements="1" default_values="0"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Threads to use; 0 uses all cores. Never changes the
        image.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="UseImageFastPath" command="SetUseImageFastPath"
                         number_of_elements="1" default_values="1"
                         panel_visibility="advanced">
        <BooleanDomain name="bool"/>
        <Documentation>A faster way to find the volume's front surface on image data
        and on grids of tetrahedra: the same image.</Documentation>
      </IntVectorProperty>

      <PropertyGroup label="Model">
        <Property name="RenderingModel"/>
        <Property name="AttenuationA"/>
        <Property name="UseColors"/>
        <Property name="Shade"/>
        <Property name="Ambient"/>
        <Property name="Diffuse"/>
        <Property name="Specular"/>
        <Property name="SpecularPower"/>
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
