<ServerManagerConfiguration>
  <ProxyGroup name="representations">
    <!-- The unstructured volume representation's properties (colour map, opacity, unit
         distance, colouring array, data partitions), with HexVolume's mapper and settings. -->
    <RepresentationProxy name="HexahedralVolumeRepresentation"
                         class="vtkHexahedralVolumeRepresentation"
                         processes="client|renderserver|dataserver"
                         si_class="vtkSIUnstructuredGridVolumeRepresentationProxy"
                         base_proxygroup="representations"
                         base_proxyname="UnstructuredGridVolumeRepresentation">
      <Documentation short_help="Volume rendering of the hexahedra themselves (HexVolume).">
        Ray casting through the hexahedra with their trilinear field, without splitting them
        into tetrahedra, plus HexVolume's comparison paths (tetrahedra, resampled grid).
      </Documentation>
      <InputProperty command="SetInputConnection" name="Input" override="1">
        <DataTypeDomain composite_data_supported="1" name="input_type">
          <DataType value="vtkUnstructuredGridBase"/>
          <DataType value="vtkStructuredGrid"/>
        </DataTypeDomain>
        <InputArrayDomain name="input_array_any"/>
      </InputProperty>
      <IntVectorProperty name="HexVolumeMethod" command="SetMethod" label="Method"
                         number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Hexahedra: Gauss-Legendre quadrature"/>
          <Entry value="1" text="Hexahedra: adaptive linear (partial pre-integration)"/>
          <Entry value="2" text="Tetrahedra, 5 per hexahedron"/>
          <Entry value="3" text="Tetrahedra, 6 per hexahedron"/>
          <Entry value="4" text="Regular grid, post-classification"/>
          <Entry value="5" text="Regular grid, pre-integrated"/>
        </EnumerationDomain>
        <Documentation>
          How the volume rendering integral is computed. Quadrature (default) follows the
          trilinear field through every hexahedron and integrates each piece between
          transfer-function nodes by Gauss-Legendre quadrature with the exact optical depth: the
          accurate method. Adaptive linear integrates the same pieces by partial
          pre-integration: faster, slightly less accurate. The other methods are the comparison
          paths: the hexahedra split into 5 or 6 tetrahedra (piecewise-linear field), or the mesh
          resampled onto a regular grid (Sample Dimensions) and ray-marched with
          post-classification or a 3D pre-integration table.
        </Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="QuadratureOrder" command="SetQuadratureOrder" label="Quadrature Order"
                         number_of_elements="1" default_values="4">
        <IntRangeDomain name="range" min="1" max="16"/>
        <Documentation>Gauss-Legendre points per ray piece (Quadrature method); 1 to 16.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="HexVolumeMethod" value="0"/>
        </Hints>
      </IntVectorProperty>
      <IntVectorProperty name="HexVolumeSampleDimensions" command="SetHexVolumeSampleDimensions"
                         label="Sample Dimensions" number_of_elements="3" default_values="128 128 128">
        <IntRangeDomain name="range" min="2 2 2"/>
        <Documentation>Points of the regular grid the mesh is resampled onto (Regular grid methods); points outside the mesh are empty.</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="or">
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="HexVolumeMethod" value="4"/>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="HexVolumeMethod" value="5"/>
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </IntVectorProperty>
      <DoubleVectorProperty name="HexVolumeSampleDistance" command="SetHexVolumeSampleDistance"
                            label="Sample Distance" number_of_elements="1" default_values="0">
        <DoubleRangeDomain name="range" min="0"/>
        <Documentation>Ray step of the Regular grid methods in world units; 0 chooses half the grid spacing (post-classification) or the spacing (pre-integrated).</Documentation>
        <Hints>
          <PropertyWidgetDecorator type="CompositeDecorator">
            <Expression type="or">
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="HexVolumeMethod" value="4"/>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility" property="HexVolumeMethod" value="5"/>
            </Expression>
          </PropertyWidgetDecorator>
        </Hints>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="EarlyRayTerminationOpacity" command="SetEarlyRayTerminationOpacity"
                            label="Early Ray Termination" number_of_elements="1" default_values="0.999"
                            panel_visibility="advanced">
        <DoubleRangeDomain name="range" min="0.5" max="1"/>
        <Documentation>Rays stop once their opacity reaches this value.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="HexVolumeUploadCounts" command="GetHexVolumeUploadCounts"
                         information_only="1" number_of_elements="3" default_values="0 0 0">
        <SimpleIntInformationHelper/>
        <Documentation>How often the active method has uploaded geometry, scalars and its transfer-function table (a camera move uploads nothing).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HexVolumeRenderedCells" command="GetHexVolumeRenderedCells"
                         information_only="1" number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>Cells this process renders (its piece after redistribution).</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="HexVolumeLostRays" command="GetHexVolumeLostRays"
                         information_only="1" number_of_elements="1" default_values="0">
        <SimpleIntInformationHelper/>
        <Documentation>Rays of the last frame that lost their way through the mesh (0 on a valid mesh).</Documentation>
      </IntVectorProperty>
    </RepresentationProxy>

    <Extension name="UnstructuredGridRepresentation">
      <Documentation>Adds "Hexahedral Volume" to the representations of unstructured grids.</Documentation>
      <RepresentationType subproxy="HexahedralVolumeRepresentation" text="Hexahedral Volume"/>
      <SubProxy>
        <Proxy name="HexahedralVolumeRepresentation" proxygroup="representations"
               proxyname="HexahedralVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
          <Exception name="SelectMapper"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Hexahedral Volume">
            <Property name="HexVolumeMethod"/>
            <Property name="QuadratureOrder"/>
            <Property name="HexVolumeSampleDimensions"/>
            <Property name="HexVolumeSampleDistance"/>
            <Property name="EarlyRayTerminationOpacity"/>
            <Property name="ScalarOpacityUnitDistance" exposed_name="HexVolumeScalarOpacityUnitDistance"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Hexahedral Volume"/>
            </Hints>
          </PropertyGroup>
          <Property name="HexVolumeUploadCounts" panel_visibility="never"/>
          <Property name="HexVolumeRenderedCells" panel_visibility="never"/>
          <Property name="HexVolumeLostRays" panel_visibility="never"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>

    <Extension name="StructuredGridRepresentation">
      <Documentation>Adds "Hexahedral Volume" to the representations of structured grids (their cells are hexahedra).</Documentation>
      <RepresentationType subproxy="HexahedralVolumeRepresentation" text="Hexahedral Volume"/>
      <SubProxy>
        <Proxy name="HexahedralVolumeRepresentation" proxygroup="representations"
               proxyname="HexahedralVolumeRepresentation"/>
        <ShareProperties subproxy="VolumeRepresentation">
          <Exception name="Input"/>
          <Exception name="Visibility"/>
          <Exception name="Representation"/>
          <Exception name="SelectMapper"/>
        </ShareProperties>
        <ExposedProperties>
          <PropertyGroup label="Hexahedral Volume">
            <Property name="HexVolumeMethod"/>
            <Property name="QuadratureOrder"/>
            <Property name="HexVolumeSampleDimensions"/>
            <Property name="HexVolumeSampleDistance"/>
            <Property name="EarlyRayTerminationOpacity"/>
            <Property name="ScalarOpacityUnitDistance" exposed_name="HexVolumeScalarOpacityUnitDistance"/>
            <Hints>
              <PropertyWidgetDecorator type="GenericDecorator" mode="visibility"
                                       property="Representation" value="Hexahedral Volume"/>
            </Hints>
          </PropertyGroup>
          <Property name="HexVolumeUploadCounts" panel_visibility="never"/>
          <Property name="HexVolumeRenderedCells" panel_visibility="never"/>
          <Property name="HexVolumeLostRays" panel_visibility="never"/>
        </ExposedProperties>
      </SubProxy>
    </Extension>
  </ProxyGroup>
</ServerManagerConfiguration>
