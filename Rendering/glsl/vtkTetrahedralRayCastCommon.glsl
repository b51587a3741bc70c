// Declarations shared by the passes of vtkTetrahedralRayCastMapper (Espinha & Celes,
// "High-quality hardware-based ray-casting volume rendering using partial pre-integration";
// docs/tetrahedral-path.md). Per tetrahedron 32 bytes, its point ids and its neighbours;
// per point 16 bytes, its position and scalar. The face planes and the linear field are
// not stored: each tetrahedron's are computed from its corners when the walk enters it
// (LoadTetrahedron, EnterTetrahedron), so that the blocks of a large mesh fit the
// stages' block limits. Point ids carry their tetrahedron's orientation in
// HV_NEGATIVE_BIT (set: its corners in increasing id order are negatively oriented).
// Model coordinates relative to the mesh centre. The HV_ names are #defined by the
// mapper and the passes. Each mesh array is HV_<NAME>_BLOCKS storage blocks: one, unless
// it is larger than a block may be (vtkHexVolumeRayCastPasses::UploadMeshArray); the
// shaders read it through TetrahedronWord, PointAt, CellScalarAt and BoundaryFace. A
// declared std430 block counts against its stage's block limit, read or not: each pass
// declares only the arrays it reads. An array of one block is read through a buffer
// texture over it where the mapper made one (HV_<NAME>_TEXTURE), as in the hexahedral
// shaders (docs/hexahedral-ray-casting.md, section 10).
//VTK::RayCastStorageCommon::Dec
#ifdef HV_RESOLVE_PASS
// 8 words per tetrahedron: its 4 point ids in increasing order, then per face f
// (opposite corner f) (neighbour << 2) | neighbour's face, or -1 on the boundary.
#if HV_TETRAHEDRA_TEXTURE
uniform usamplerBuffer TetrahedraTexture; // rgba32ui, two texels per tetrahedron
#elif HV_TETRAHEDRA_BLOCKS == 1
layout(std430, binding = HV_TETRAHEDRA_BINDING) readonly buffer TetrahedraBuffer { uint Tetrahedra[]; };
#else
layout(std430, binding = HV_TETRAHEDRA_BINDING) readonly buffer TetrahedraBuffer { uint Tetrahedra[]; } TetrahedraBlocks[HV_TETRAHEDRA_BLOCKS];
#endif
#if HV_CELL_SCALARS
// Cell data: the scalar of each tetrahedron (NaN where not finite).
#if HV_CELL_SCALARS_TEXTURE
uniform samplerBuffer CellScalarsTexture; // r32f
#elif HV_CELL_SCALARS_BLOCKS == 1
layout(std430, binding = HV_CELL_SCALARS_BINDING) readonly buffer CellScalarsBuffer { float CellScalars[]; };
#else
layout(std430, binding = HV_CELL_SCALARS_BINDING) readonly buffer CellScalarsBuffer { float CellScalars[]; } CellScalarsBlocks[HV_CELL_SCALARS_BLOCKS];
#endif
#endif
#else
// Per boundary face: (tetrahedron << 2) | face, then the face's 3 point ids in
// increasing order.
#if HV_BOUNDARY_BLOCKS == 1
layout(std430, binding = HV_BOUNDARY_BINDING) readonly buffer BoundaryBuffer { uvec4 BoundaryFaces[]; };
#else
layout(std430, binding = HV_BOUNDARY_BINDING) readonly buffer BoundaryBuffer { uvec4 BoundaryFaces[]; } BoundaryBlocks[HV_BOUNDARY_BLOCKS];
#endif
#endif
// Per point: its position, then its scalar (point data; NaN where not finite).
#if HV_POINTS_TEXTURE
uniform samplerBuffer PointsTexture; // rgba32f
#elif HV_POINTS_BLOCKS == 1
layout(std430, binding = HV_POINTS_BINDING) readonly buffer PointsBuffer { vec4 Points[]; };
#else
layout(std430, binding = HV_POINTS_BINDING) readonly buffer PointsBuffer { vec4 Points[]; } PointsBlocks[HV_POINTS_BLOCKS];
#endif

vec4 PointAt(uint id)
{
#if HV_POINTS_TEXTURE
  return texelFetch(PointsTexture, int(id));
#elif HV_POINTS_BLOCKS == 1
  return Points[id];
#else
  vec4 p = vec4(0.0);
  HV_SPLIT_BEGIN(HV_POINTS_BLOCKS, HV_POINTS_RECORDS, 1u, id)
  p = PointsBlocks[hvK].Points[hvOffset];
  HV_SPLIT_END
  return p;
#endif
}

#ifdef HV_RESOLVE_PASS
// Word k of tetrahedron `tet`: point id k (k < 4), or the neighbour across face k - 4.
uint TetrahedronWord(uint tet, uint k)
{
#if HV_TETRAHEDRA_TEXTURE
  return texelFetch(TetrahedraTexture, int(2u * tet + k / 4u))[k % 4u];
#elif HV_TETRAHEDRA_BLOCKS == 1
  return Tetrahedra[8u * tet + k];
#else
  uint word = 0xFFFFFFFFu;
  HV_SPLIT_BEGIN(HV_TETRAHEDRA_BLOCKS, HV_TETRAHEDRA_RECORDS, 8u, tet)
  word = TetrahedraBlocks[hvK].Tetrahedra[hvOffset + k];
  HV_SPLIT_END
  return word;
#endif
}

// The neighbour of tetrahedron `tet` across face `face`.
int NeighborWord(uint tet, uint face)
{
  return int(TetrahedronWord(tet, 4u + face));
}

#if HV_CELL_SCALARS
float CellScalarAt(uint tet)
{
#if HV_CELL_SCALARS_TEXTURE
  return texelFetch(CellScalarsTexture, int(tet)).x;
#elif HV_CELL_SCALARS_BLOCKS == 1
  return CellScalars[tet];
#else
  float s = 0.0;
  HV_SPLIT_BEGIN(HV_CELL_SCALARS_BLOCKS, HV_CELL_SCALARS_RECORDS, 1u, tet)
  s = CellScalarsBlocks[hvK].CellScalars[hvOffset];
  HV_SPLIT_END
  return s;
#endif
}
#endif
#else
// Boundary face `face`'s words.
uvec4 BoundaryFace(uint face)
{
#if HV_BOUNDARY_BLOCKS == 1
  return BoundaryFaces[face];
#else
  uvec4 words = uvec4(0u);
  HV_SPLIT_BEGIN(HV_BOUNDARY_BLOCKS, HV_BOUNDARY_RECORDS, 1u, face)
  words = BoundaryBlocks[hvK].BoundaryFaces[hvOffset];
  HV_SPLIT_END
  return words;
#endif
}
#endif

// The plane n . x + w = 0 through a face's corners a, b, c in canonical order, n =
// (b - a) x (c - a) (not normalised: the ray parameter of PlaneHit does not depend on
// its length). The same operations on the same three points wherever the face is
// computed (either tetrahedron, the boundary pass), and `precise`, so that no compiler
// contracts them into different fused operations: the two tetrahedra sharing a face get
// the same plane bit for bit, negated (docs/tetrahedral-path.md, section 1).
vec4 FacePlane(vec3 a, vec3 b, vec3 c)
{
  precise vec3 n = cross(b - a, c - a);
  precise float w = -dot(n, a);
  return vec4(n, w);
}

// +1 where face f's canonical normal points out of the tetrahedron, -1 where it points
// in. With the corners in increasing order, a positively oriented tetrahedron's normals
// point out of faces 0 and 2 and into faces 1 and 3; a negatively oriented one's the
// other way round (docs/tetrahedral-path.md, section 1). Exact: no determinant is
// rounded here.
float OutwardSign(int f, bool negative)
{
  return ((f & 1) == 0) != negative ? 1.0 : -1.0;
}

// The control-point table (docs/tetrahedral-path.md): per bin of the node range, the two nodes above its start and the two
// below its end.
layout(std430, binding = HV_TABLE_BINDING) readonly buffer ControlPointBuffer { vec4 ControlPoints[]; };

//VTK::RayCastListCommon::Dec

uniform int NumberOfNodes;
uniform int PsiTableSize;
uniform int ControlPointTableSize;
uniform vec2 ControlPointRange;

//VTK::HexVolumeNumerics::Dec

// Ray parameter where the line o + t d meets the plane n . x + w = 0, and dot(n, d)
// (> 0: leaving through it, for an outward plane).
float PlaneHit(vec4 plane, vec3 o, vec3 d, out float facing)
{
  facing = dot(plane.xyz, d);
  return -(dot(plane.xyz, o) + plane.w) / facing;
}

#ifdef HV_RESOLVE_PASS
// A tetrahedron as the walk sees it: its corners sorted by point id (position, and
// scalar with point data), its outward face planes and its linear field's gradient
// (point data) or constant (cell data).
struct Tetrahedron
{
  vec4 Corner[4];
  vec4 Plane[4];
  vec3 Gradient;
  float Constant;
};

// The planes and the field of T (tetrahedron `tet`) from its corners. Face f (opposite
// corner f) has the other three corners in increasing order, which, the corners being
// sorted by point id, is its canonical order (FaceVertices in vtkTetrahedralMesh.cxx).
// The field is the linear interpolant of the corner values: its gradient g solves
// E g = (s_1 - s_0, s_2 - s_0, s_3 - s_0) with the edges x_k - x_0 as the rows of E,
// which by Cramer's rule is (ds_1 N_1 - ds_2 N_2 + ds_3 N_3) / (x_1 - x_0) . N_1 with
// the faces' canonical normals N_f (N_1 = (x_2 - x_0) x (x_3 - x_0), ...): the planes'
// cross products serve both. Each face written out, constant indices only (here, in
// LoadTetrahedron, EnterTetrahedron and NextFace): written as loops over the corner and
// plane arrays, the resolve took about 1.5 times the CPU time per frame on llvmpipe
// (docs/tetrahedral-path.md, section 1).
void PrepareTetrahedron(uint tet, bool negative, inout Tetrahedron T)
{
  vec3 x0 = T.Corner[0].xyz, x1 = T.Corner[1].xyz, x2 = T.Corner[2].xyz, x3 = T.Corner[3].xyz;
  vec4 plane0 = FacePlane(x1, x2, x3);
  vec4 plane1 = FacePlane(x0, x2, x3);
  vec4 plane2 = FacePlane(x0, x1, x3);
  vec4 plane3 = FacePlane(x0, x1, x2);
  T.Plane[0] = OutwardSign(0, negative) * plane0;
  T.Plane[1] = OutwardSign(1, negative) * plane1;
  T.Plane[2] = OutwardSign(2, negative) * plane2;
  T.Plane[3] = OutwardSign(3, negative) * plane3;
#if HV_CELL_SCALARS
  T.Gradient = vec3(0.0);
  T.Constant = CellScalarAt(tet);
#else
  vec4 s = vec4(T.Corner[0].w, T.Corner[1].w, T.Corner[2].w, T.Corner[3].w);
  T.Gradient = ((s.y - s.x) * plane1.xyz - (s.z - s.x) * plane2.xyz + (s.w - s.x) * plane3.xyz) /
    dot(x1 - x0, plane1.xyz);
  T.Constant = s.x;
#endif
}

// Tetrahedron `tet`, its four corners read.
Tetrahedron LoadTetrahedron(uint tet)
{
  Tetrahedron T;
  uint first = TetrahedronWord(tet, 0u);
  T.Corner[0] = PointAt(first & ~HV_NEGATIVE_BIT);
  T.Corner[1] = PointAt(TetrahedronWord(tet, 1u) & ~HV_NEGATIVE_BIT);
  T.Corner[2] = PointAt(TetrahedronWord(tet, 2u) & ~HV_NEGATIVE_BIT);
  T.Corner[3] = PointAt(TetrahedronWord(tet, 3u) & ~HV_NEGATIVE_BIT);
  PrepareTetrahedron(tet, (first & HV_NEGATIVE_BIT) != 0u, T);
  return T;
}

// Tetrahedron `tet`, entered through its face `entryFace` from T through T's face
// `exitFace`. The shared face's corners are the same points in the same (increasing id)
// order on both sides: they are taken from T, and only the corner opposite the entry
// face (corner `entryFace`) is read. Its rank among the face's corners is k, or k - 1
// past the opposite corner; the selects below spell that out for both faces.
Tetrahedron EnterTetrahedron(Tetrahedron T, int exitFace, uint tet, int entryFace)
{
  vec4 a = exitFace == 0 ? T.Corner[1] : T.Corner[0];
  vec4 b = exitFace <= 1 ? T.Corner[2] : T.Corner[1];
  vec4 c = exitFace == 3 ? T.Corner[2] : T.Corner[3];
  uint id = TetrahedronWord(tet, uint(entryFace));
  vec4 p = PointAt(id & ~HV_NEGATIVE_BIT);
  Tetrahedron U;
  U.Corner[0] = entryFace == 0 ? p : a;
  U.Corner[1] = entryFace == 1 ? p : (entryFace == 0 ? a : b);
  U.Corner[2] = entryFace == 2 ? p : (entryFace == 3 ? c : b);
  U.Corner[3] = entryFace == 3 ? p : c;
  PrepareTetrahedron(tet, (id & HV_NEGATIVE_BIT) != 0u, U);
  return U;
}

// The scalar at x: s_0 + g . (x - x_0) (NaN where a corner's is).
float FieldAt(Tetrahedron T, vec3 x)
{
#if HV_CELL_SCALARS
  return T.Constant;
#else
  return T.Constant + dot(T.Gradient, x - T.Corner[0].xyz);
#endif
}
#endif

// Control-point lookups (docs/tetrahedral-path.md): the next node strictly above (below) s.
int ControlPointBin(float s)
{
  float x = (s - ControlPointRange.x) / (ControlPointRange.y - ControlPointRange.x) * float(ControlPointTableSize);
  return clamp(int(x), 0, ControlPointTableSize - 1);
}

float NextNodeAbove(float s)
{
  vec4 e = ControlPoints[ControlPointBin(s)];
  return e.x > s ? e.x : e.y;
}

float NextNodeBelow(float s)
{
  vec4 e = ControlPoints[ControlPointBin(s)];
  return e.z < s ? e.z : e.w;
}

// A segment of length D along which the scalar goes linearly from sF to sB: one
// piece per transfer-function interval crossed (every node between sF and sB, then
// the rest of the cell, not only up to the first control point: docs/tetrahedral-path.md),
// each by partial pre-integration.
PieceResult IntegrateLinearSegment(float sF, float sB, float D)
{
  PieceResult acc = EmptyPiece();
  if (NumberOfNodes == 0 || !(D > 0.0))
  {
    return acc;
  }
  bool increasing = sB >= sF;
  float s = sF;
  float x0 = 0.0;
  for (int i = 0; i <= NumberOfNodes; ++i)
  {
    float next = increasing ? NextNodeAbove(s) : NextNodeBelow(s);
    bool inside = increasing ? next < sB : next > sB;
    float s1 = inside ? next : sB;
    float x1 = inside ? (next - sF) / (sB - sF) : 1.0;
    IntervalLinear tfi = IntervalFunctions(IntervalStartingAt(s, increasing));
    float length = D * (x1 - x0);
    float tauF = max(IntervalTau(tfi, s), 0.0);
    float tauB = max(IntervalTau(tfi, s1), 0.0);
    if (length > 0.0 && (tauF > 0.0 || tauB > 0.0))
    {
      float psi = LookupPsi(tauF * length, tauB * length);
      CompositeFrontToBack(acc, PartialPreIntegration(IntervalKappa(tfi, s), IntervalKappa(tfi, s1), tauF, tauB, length, psi));
    }
    if (!inside)
    {
      break;
    }
    s = next;
    x0 = x1;
  }
  return acc;
}
