<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <RepresentationProxy name="MetropolisImageRepresentation"
                         class="vtkMetropolisImageRepresentation"
                         processes="client|dataserver|renderserver">
      <Documentation short_help="The particle image of the points for the view's camera.">
        The paper's image (Tanaka et al. 2007) of a Metropolis Point Sampler's points,
        formed on every render for the view's own camera (direction, view-up, size in
        pixels, the window it shows) and drawn over the view. A new camera re-accumulates
        the points; nothing upstream runs again.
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
        <Documentation>The display's colour map (shared with the surface representation):
        the particles' colours for the illuminant models.</Documentation>
      </ProxyProperty>
      <StringVectorProperty name="ColorArrayName" command="SetInputArrayToProcess"
                            element_types="0 0 0 0 2" number_of_elements="5"
                            default_values="0 0 0 0 ">
        <Documentation>The point array the display colours by (shared): each particle's
        colour is the colour map's for its value; none (Solid Color) gives the grey
        picture.</Documentation>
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
        </EnumerationDomain>
        <Documentation>XRay (eq. 4): points per pixel. Illuminant (eq. 5): mean density of
        the pixel's points. AttenuatedIlluminant (eqs. 6-7): depth-weighted mean density,
        front hides back.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="ImageAttenuationA" command="SetAttenuationA"
                            number_of_elements="1" default_values="50" label="Attenuation A">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>a of eq. 7 (squared depth units): smaller hides more of the back.</Documentation>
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
        <Documentation>I_max: the brightest pixel's grey level (255 white).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="ImageUseColors" command="SetUseColors" number_of_elements="1"
                         default_values="1" label="Use Point Colors">
        <BooleanDomain name="bool"/>
        <Documentation>Where the points carry colours (the sampler's Colors, from its
        ColorTransferFunction), the illuminant models draw them (RGB); else grey.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InteractivePoints" command="SetInteractivePoints"
                            number_of_elements="1" default_values="1000000"
                            panel_visibility="advanced">
        <IntRangeDomain name="range" min="0"/>
        <Documentation>Points that form the image while the view is rotated or zoomed (a
        random subset: the first ones); all of them once it stops. 0: always all.</Documentation>
      </IntVectorProperty>
      <IdTypeVectorProperty name="NumberOfAccumulations" command="GetNumberOfAccumulations"
                            information_only="1">
        <SimpleIdTypeInformationHelper/>
        <Documentation>Renders that formed a new image so far (a render with the same
        camera, viewport, data and settings reuses the last one).</Documentation>
      </IdTypeVectorProperty>
      <IdTypeVectorProperty name="LastPointsUsed" command="GetLastPointsUsed"
                            information_only="1">
        <SimpleIdTypeInformationHelper/>
        <Documentation>The points the last image was formed from.</Documentation>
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
          <PropertyGroup label="Metropolis Image">
            <Property name="ImageRenderingModel"/>
            <Property name="ImageAttenuationA"/>
            <Property name="ImageUseColors"/>
            <Property name="ImageMaximumIntensity"/>
            <Property name="ImageOpacityUnitDistance"/>
            <Property name="InteractivePoints"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Metropolis Image"/>
            </Hints>
          </PropertyGroup>
          <Property name="NumberOfAccumulations"/>
          <Property name="LastPointsUsed"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
