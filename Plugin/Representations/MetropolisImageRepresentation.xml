<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="MetropolisImageRepresentation"
                         class="vtkMetropolisImageRepresentation"
                         processes="client|dataserver|renderserver">
      <Documentation short_help="A volume-rendering-like picture made from the sampled points.">
        Shows a Metropolis Point Sampler's points as a picture of the volume they were
        drawn from, like a volume rendering: each pixel is made from the points seen
        through it. The picture is made again for every camera (rotating or zooming never
        re-samples) and drawn over the view. Rendering Model chooses how the points make a
        pixel; the colour map colours the particles for the illuminant models.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <DataTypeDomain name="input_type" composite_data_supported="1">
          <DataType value="vtkPointSet"/>
          <DataType value="vtkCompositeDataSet"/>
        </DataTypeDomain>
      </InputProperty>
      <ProxyProperty name="LookupTable" command="SetLookupTable">
        <ProxyGroupDomain name="groups">
          <Group name="lookup_tables"/>
        </ProxyGroupDomain>
        <Documentation>The colour map the particles take their colours from (Illuminant
        and AttenuatedIlluminant models).</Documentation>
      </ProxyProperty>
      <StringVectorProperty name="ColorArrayName" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5"
                            default_values="0 0 0 0 ">
        <Documentation>The point array that colours the particles through the colour map.
        Solid Color gives a grey picture.</Documentation>
      </StringVectorProperty>
      <IntVectorProperty name="Visibility" command="SetVisibility" number_of_elements="1"
                         default_values="1">
        <BooleanDomain name="bool"/>
      </IntVectorProperty>
      <IntVectorProperty name="ImageRenderingModel" command="SetRenderingModel"
                         number_of_elements="1" default_values="2" label="Rendering Model">
        <EnumerationDomain name="enum">
          <Entry value="0" text="XRay"/>
          <Entry value="1" text="Illuminant"/>
          <Entry value="2" text="AttenuatedIlluminant"/>
          <Entry value="3" text="EmissionAbsorption"/>
        </EnumerationDomain>
        <Documentation>How the points behind a pixel make its brightness. XRay: the more
        points, the brighter, like an X-ray; grey, with no colour legend. Illuminant: each
        particle glows with its density and colour, and the pixel shows their average,
        front and back alike. AttenuatedIlluminant: the same, but particles near the front
        count more, so the front hides what is behind it, as in a volume rendering; the
        slowest of the paper's three. EmissionAbsorption: the Volume representation's
        picture, colour and opacity integrated along each ray from the particles in depth
        order; with the sampler's Transfer Function Mode set to Opacity the colour map's
        opacity and Scalar Opacity Unit Distance drive it as they drive the Volume
        representation.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ImageAttenuationA" command="SetAttenuationA"
                            number_of_elements="1" default_values="50" label="Attenuation A">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>How deep the AttenuatedIlluminant picture sees into the volume: a
        smaller value shows only the front surface, a larger one lets more of the inside
        show through. In squared world units: a particle sqrt(value) behind the front counts
        half as much as one on it.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImageRenderingModel" value="2"/>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ImageOpacityUnitDistance" command="SetOpacityUnitDistance"
                            number_of_elements="1" default_values="0"
                            label="Opacity Unit Distance" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>How strongly the cloud hides what lies behind it: the length over
        which a column of density 1 lets 1/e of the background through. Smaller hides
        more. 0: the sampled grid's cell size.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="ImageMaximumIntensity" command="SetMaximumIntensity"
                            number_of_elements="1" default_values="255"
                            label="Maximum Intensity" panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>The brightness of the brightest pixel: 255 is white, smaller values
        make the whole picture darker.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ImageUseColors" command="SetUseColors" number_of_elements="1"
                         default_values="1" label="Use Point Colors">
        <BooleanDomain name="bool"/>
        <Documentation>Draw the particles in the colours of the array the display is
        coloured by (Illuminant and AttenuatedIlluminant models). Off: a grey picture, and
        no colour legend.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImageRenderingModel" values="1 2 3"/>
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="ImageShade" command="SetShade" number_of_elements="1"
                         default_values="0" label="Shade">
        <BooleanDomain name="bool"/>
        <Documentation>Light the particles from the viewer, as the Volume
        representation's Shade does: needs the sampler's Generate Normals. The Lighting
        section's Ambient, Diffuse, Specular and Specular Power set the light.
        EmissionAbsorption shades white particles too; the illuminant models shade the
        colour picture (colour the display by an array).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImageRenderingModel" values="1 2 3"/>
        </Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="Ambient" command="SetAmbient" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1"/>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Diffuse" command="SetDiffuse" number_of_elements="1"
                            default_values="1">
        <DoubleRangeDomain name="range" min="0" max="1"/>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Specular" command="SetSpecular" number_of_elements="1"
                            default_values="0">
        <DoubleRangeDomain name="range" min="0" max="1"/>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="SpecularPower" command="SetSpecularPower"
                            number_of_elements="1" default_values="100">
        <DoubleRangeDomain name="range" min="0" max="100"/>
      </DoubleVectorProperty>
      <IntVectorProperty name="InteractivePoints" command="SetInteractivePoints"
                            number_of_elements="1" default_values="1000000"
                            panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>How many of the points make the picture while the view is being
        rotated or zoomed, so that it follows the mouse; all of them once it stops. 0 uses
        all of them always.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="RefinementSteps" command="SetRefinementSteps"
                         number_of_elements="1" default_values="1" label="Refinement Steps"
                         panel_visibility="advanced">
        <IntRangeDomain name="range" min="1" max="4096"/>
        <Documentation>EmissionAbsorption: draw the picture in this many steps, each
        from another share of the points, averaged as they come: the first picture comes
        this many times sooner, the whole one after the last step at no extra cost. 1: all
        points at once.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                   property="ImageRenderingModel" value="3"/>
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="RefinementStep" command="GetRefinementStep"
                         information_only="1">
        <SimpleIntInformationHelper/>
        <Documentation>How many refinement steps the last picture holds.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="NumberOfAccumulations" command="GetNumberOfAccumulations"
                            information_only="1">
        <SimpleIdTypeInformationHelper/>
        <Documentation>How many times the picture has been made so far (a render with the
        same camera, size, data and settings reuses the last picture).</Documentation>
      </IdTypeVectorProperty>
      <StringVectorProperty name="LastZMaxSource" command="GetLastZMaxSource"
                            information_only="1">
        <SimpleStringInformationHelper/>
        <Documentation>Where the last attenuated picture took the depth of the volume's
        front face from: the sampler's density field ("Grid ...") or the pixels' points
        ("Points").</Documentation>
      </StringVectorProperty>
      <IdTypeVectorProperty name="LastPointsUsed" command="GetLastPointsUsed"
                            information_only="1">
        <SimpleIdTypeInformationHelper/>
        <Documentation>How many points made the last picture.</Documentation>
      </IdTypeVectorProperty>
    </RepresentationProxy>
  </ProxyGroup>

  <ProxyGroup name="representations">
    <Extension name="GeometryRepresentation">
      <RepresentationType subproxy="MetropolisImageRepresentation" text="Metropolis Image"/>
      <SubProxy>
        <Proxy name="MetropolisImageRepresentation" proxygroup="representations"
               proxyname="MetropolisImageRepresentation"/>
        <ShareProperties subproxy="SurfaceRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
        </ShareProperties>
        <ExposedProperties>
          <!-- At the top of the Display section: ParaView's panel places groups that share
               a label together, in the place of the first, and the display's first group is
               "Coloring". The group's widget (Plugin/GUI/pqMetropolisImageSettingsWidget)
               draws its own "Metropolis Image" header. The panel's search box matches a
               group's widget by its name and label only: the name lists the properties'
               labels, so that searching for them finds the group. -->
          <PropertyGroup label="Coloring"
                         panel_widget="metropolis_image_settings Rendering Model Attenuation A Use Point Colors Shade Maximum Intensity Interactive Points">
            <Property name="ImageRenderingModel"/>
            <Property name="ImageAttenuationA"/>
            <Property name="ImageUseColors"/>
            <Property name="ImageShade"/>
            <Property name="ImageMaximumIntensity"/>
            <Property name="ImageOpacityUnitDistance"/>
            <Property name="InteractivePoints"/>
            <Property name="RefinementSteps"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Metropolis Image"/>
            </Hints>
          </PropertyGroup>
          <Property name="NumberOfAccumulations"/>
          <Property name="RefinementStep"/>
          <Property name="LastPointsUsed"/>
          <Property name="LastZMaxSource"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
