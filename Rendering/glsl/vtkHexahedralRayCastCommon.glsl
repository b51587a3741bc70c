// Declarations shared by the passes of vtkHexahedralRayCastMapper. The HV_ names are
// #defined by the mapper (binding points, flag bits, compiled features).
// Mesh data (uploaded once, std430 shader storage), model coordinates relative to the
// mesh centre:
layout(std430, binding = HV_POINTS_BINDING) readonly buffer PointsBuffer { float Points[]; };
// 8 point ids per cell; in the first id, HV_INVERTED_BIT marks a cell written with
// left-handed ordering and HV_DEGENERATE_BIT a cell of zero volume; in the second,
// HV_COLLAPSED_BIT a cell with a collapsed edge (a wedge, pyramid or tetrahedron
// written as a hexahedron).
layout(std430, binding = HV_CELLS_BINDING) readonly buffer CellsBuffer { uint Cells[]; };
// 6 per cell: (neighbour << 3) | neighbour's face, or -1 on the boundary.
layout(std430, binding = HV_NEIGHBORS_BINDING) readonly buffer NeighborsBuffer { int Neighbors[]; };
layout(std430, binding = HV_SCALARS_BINDING) readonly buffer ScalarsBuffer { float Scalars[]; };
layout(std430, binding = HV_TRANSFER_FUNCTION_BINDING) readonly buffer TransferFunctionBuffer { float TFNodes[]; };
layout(std430, binding = HV_PSI_BINDING) readonly buffer PsiBuffer { float PsiTable[]; };
layout(std430, binding = HV_BOUNDARY_BINDING) readonly buffer BoundaryBuffer { uint BoundaryFaces[]; };
//VTK::RayCastListCommon::Dec

uniform int NumberOfNodes;
uniform int PsiTableSize;
uniform int CellScalars;
uniform float PatchSlack;

//VTK::HexVolumeNumerics::Dec

struct Cell
{
  uint Ids[8];
  vec3 X[8];
  float Orientation; // +1, -1 (left-handed), 0 (no volume)
  bool Collapsed;    // an edge collapsed to a point
};

Cell LoadCell(uint cell)
{
  Cell c;
  uint first = Cells[8u * cell];
  c.Orientation = (first & HV_DEGENERATE_BIT) != 0u ? 0.0 : ((first & HV_INVERTED_BIT) != 0u ? -1.0 : 1.0);
  c.Collapsed = (Cells[8u * cell + 1u] & HV_COLLAPSED_BIT) != 0u;
  for (int k = 0; k < 8; ++k)
  {
    uint id = Cells[8u * cell + uint(k)] & HV_ID_MASK;
    c.Ids[k] = id;
    c.X[k] = vec3(Points[3u * id], Points[3u * id + 1u], Points[3u * id + 2u]);
  }
  return c;
}

// A face in canonical vertex order (from the smallest global point id towards its
// smaller neighbour): both cells sharing it compute it with the same arithmetic.
struct Face
{
  vec3 Q[4];  // q00, q10, q11, q01
  vec3 P[4];  // parametric coordinates of those corners in the cell
  bool Reversed;
};

vec3 PickCorner(int k, vec3 x0, vec3 x1, vec3 x2, vec3 x3)
{
  return k == 0 ? x0 : (k == 1 ? x1 : (k == 2 ? x2 : x3));
}

uint PickId(int k, uint i0, uint i1, uint i2, uint i3)
{
  return k == 0 ? i0 : (k == 1 ? i1 : (k == 2 ? i2 : i3));
}

// The corners are picked by selection, not by indexing with the rotation: where `face`
// is a constant (NextCrossing) every index below is one, and the cell's arrays stay in
// registers instead of being gathered from scratch memory per lane.
Face CellFace(Cell c, int face)
{
  int c0 = kHexFaces[4 * face];
  int c1 = kHexFaces[4 * face + 1];
  int c2 = kHexFaces[4 * face + 2];
  int c3 = kHexFaces[4 * face + 3];
  uint i0 = c.Ids[c0];
  uint i1 = c.Ids[c1];
  uint i2 = c.Ids[c2];
  uint i3 = c.Ids[c3];
  int first = 0;
  uint smallest = i0;
  if (i1 < smallest)
  {
    first = 1;
    smallest = i1;
  }
  if (i2 < smallest)
  {
    first = 2;
    smallest = i2;
  }
  if (i3 < smallest)
  {
    first = 3;
  }
  Face f;
  f.Reversed = PickId((first + 3) & 3, i0, i1, i2, i3) < PickId((first + 1) & 3, i0, i1, i2, i3);
  int stride = f.Reversed ? 3 : 1;
  vec3 x0 = c.X[c0], x1 = c.X[c1], x2 = c.X[c2], x3 = c.X[c3];
  vec3 p0 = CornerParametric(c0), p1 = CornerParametric(c1), p2 = CornerParametric(c2), p3 = CornerParametric(c3);
  int k1 = (first + stride) & 3;
  int k2 = (first + 2) & 3;
  int k3 = (first + 3 * stride) & 3;
  f.Q[0] = PickCorner(first, x0, x1, x2, x3);
  f.Q[1] = PickCorner(k1, x0, x1, x2, x3);
  f.Q[2] = PickCorner(k2, x0, x1, x2, x3);
  f.Q[3] = PickCorner(k3, x0, x1, x2, x3);
  f.P[0] = PickCorner(first, p0, p1, p2, p3);
  f.P[1] = PickCorner(k1, p0, p1, p2, p3);
  f.P[2] = PickCorner(k2, p0, p1, p2, p3);
  f.P[3] = PickCorner(k3, p0, p1, p2, p3);
  return f;
}

// Whether face `face` of a cell has a repeated corner (a triangle of a wedge, pyramid
// or tetrahedron written as a hexahedron): the canonical order of such a face need not
// agree between the two cells sharing it.
bool FaceHasRepeatedCorner(Cell c, int face)
{
  uint ids[4];
  for (int k = 0; k < 4; ++k)
  {
    ids[k] = c.Ids[kHexFaces[4 * face + k]];
  }
  return ids[0] == ids[1] || ids[1] == ids[2] || ids[2] == ids[3] || ids[3] == ids[0] || ids[0] == ids[2] ||
    ids[1] == ids[3];
}

int IntersectFace(vec3 o, vec3 d, Face f, out vec3 hit0, out vec3 hit1)
{
  return IntersectRayBilinearPatch(o, d, f.Q[0], f.Q[1], f.Q[2], f.Q[3], PatchSlack, hit0, hit1);
}

vec3 FaceParametric(Face f, vec2 uv)
{
  return BilinearPatchPoint(f.P[0], f.P[1], f.P[2], f.P[3], uv.x, uv.y);
}
