<ServerManagerConfiguration>
  <ProxyGroup name="sources">
    <SourceProxy name="HexahedralTestMesh" class="vtkHexahedralTestMeshSource" label="Hexahedral Test Mesh">
      <Documentation
        short_help="HexVolume's built-in unstructured hexahedral test mesh."
        long_help="A genuinely unstructured, non-convex hexahedral mesh with a field that tetrahedra render wrongly.">
        A structured block of cells mapped onto a thick annular sector (or a box), twisted about z
        and with jittered interior vertices (so faces are not planar), then made unstructured:
        point ids permuted, cells shuffled, corner lists rotated. The point array "Scalar" puts a
        bilinear saddle inside every cell (Saddle field), which trilinear interpolation renders
        faithfully and a split into tetrahedra does not; the Polynomial field is an exact
        c0 + c1 x + c2 y + c3 z + c4 xy + c5 xz + c6 yz + c7 xyz for tests.
      </Documentation>
      <IntVectorProperty name="Shape" command="SetShape" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Annular Sector"/>
          <Entry value="1" text="Box"/>
        </EnumerationDomain>
        <Documentation>Shape of the mesh: a 270-degree thick annular sector (non-convex) or a box.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="Resolution" command="SetResolution" number_of_elements="3" default_values="6 24 6">
        <IntRangeDomain name="range" min="1 1 1"/>
        <Documentation>Cells along the radial, angular and axial directions (x, y, z for the box).</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="Jitter" command="SetJitter" number_of_elements="1" default_values="0.3">
        <DoubleRangeDomain name="range" min="0" max="0.49"/>
        <Documentation>Random displacement of interior vertices, as a fraction of the cell size; below 0.5 every cell stays valid.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="Twist" command="SetTwist" number_of_elements="1" default_values="30">
        <Documentation>Rotation about the z axis from bottom to top, in degrees; makes boundary faces non-planar.</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Field" command="SetField" number_of_elements="1" default_values="0">
        <EnumerationDomain name="enum">
          <Entry value="0" text="Saddle"/>
          <Entry value="1" text="Polynomial"/>
        </EnumerationDomain>
        <Documentation>Saddle: smooth variation plus a saddle in every cell. Polynomial: the trilinear polynomial of Field Coefficients in world coordinates.</Documentation>
      </IntVectorProperty>
      <DoubleVectorProperty name="SaddleAmplitude" command="SetSaddleAmplitude" number_of_elements="1" default_values="0.2">
        <Documentation>Amplitude of the per-cell saddle of the Saddle field.</Documentation>
      </DoubleVectorProperty>
      <DoubleVectorProperty name="FieldCoefficients" command="SetFieldCoefficients" number_of_elements="8"
                            default_values="0 1 0 0 0 0 0 0">
        <Documentation>c0..c7 of c0 + c1 x + c2 y + c3 z + c4 xy + c5 xz + c6 yz + c7 xyz (Polynomial field).</Documentation>
      </DoubleVectorProperty>
      <IntVectorProperty name="Seed" command="SetSeed" number_of_elements="1" default_values="1">
        <Documentation>Random seed of the jitter and of the unstructured numbering; the same seed gives the same mesh everywhere.</Documentation>
      </IntVectorProperty>
      <IntVectorProperty name="InvertOrdering" command="SetInvertOrdering" number_of_elements="1" default_values="0">
        <BooleanDomain name="bool"/>
        <Documentation>Write every cell with left-handed (inverted) corner order, as many real files do.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="HexVolume"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
  <ProxyGroup name="filters">
    <SourceProxy name="HexahedraToTetrahedra" class="vtkHexahedraToTetrahedra" label="Hexahedra To Tetrahedra">
      <Documentation
        short_help="Split every hexahedron into 5 or 6 tetrahedra (HexVolume's comparison path)."
        long_help="Conforming split of an unstructured hexahedral mesh into tetrahedra, as the tetrahedral volume renderers need it.">
        Five: a central tetrahedron and four corners per hexahedron, with the alternation between
        neighbours solved so that shared faces get the same diagonal (cells where no alternation
        exists get the six-way split). Six: every face diagonal goes through the face's smallest
        global point id, which is conforming by construction. Self-intersecting (twisted) cells are
        tetrahedralised by TetGen. Point data is passed through; cell data is copied to each
        tetrahedron, and the cell array OriginalCellId names the hexahedron it came from.
      </Documentation>
      <InputProperty name="Input" command="SetInputConnection">
        <ProxyGroupDomain name="groups">
          <Group name="sources"/>
          <Group name="filters"/>
        </ProxyGroupDomain>
        <DataTypeDomain name="input_type">
          <DataType value="vtkUnstructuredGrid"/>
        </DataTypeDomain>
        <Documentation>An unstructured grid of hexahedra (tetrahedra pass through; other cells are skipped with a warning).</Documentation>
      </InputProperty>
      <IntVectorProperty name="SplitMode" command="SetSplitMode" number_of_elements="1" default_values="6">
        <EnumerationDomain name="enum">
          <Entry value="5" text="5 Tetrahedra"/>
          <Entry value="6" text="6 Tetrahedra"/>
        </EnumerationDomain>
        <Documentation>Tetrahedra per hexahedron.</Documentation>
      </IntVectorProperty>
      <Hints>
        <ShowInMenu category="HexVolume"/>
      </Hints>
    </SourceProxy>
  </ProxyGroup>
</ServerManagerConfiguration>
