// Declarations shared by the passes of vtkTetrahedralRayCastMapper (Espinha & Celes,
// "High-quality hardware-based ray-casting volume rendering using partial pre-integration";
// docs/tetrahedral-path.md). Per tetrahedron, 96 bytes: its four face planes, its four
// neighbours and the gradient form of its linear scalar. Model coordinates relative
// to the mesh centre. The HV_ names are #defined by the mapper and the passes.
// Each mesh array is HV_<NAME>_BLOCKS storage blocks: one, unless it is larger than a
// block may be (vtkHexVolumeRayCastPasses::UploadMeshArray); the shaders read it through
// PlaneAt, NeighborWord, FieldOf and BoundaryWord.
//VTK::RayCastStorageCommon::Dec
// Face f (opposite vertex f): n . x + w = 0 with n pointing out of the tetrahedron.
#if HV_PLANES_BLOCKS == 1
layout(std430, binding = HV_PLANES_BINDING) readonly buffer PlanesBuffer { vec4 Planes[]; };
#else
layout(std430, binding = HV_PLANES_BINDING) readonly buffer PlanesBuffer { vec4 Planes[]; } PlanesBlocks[HV_PLANES_BLOCKS];
#endif
// 4 per tetrahedron: (neighbour << 2) | neighbour's face, or -1 on the boundary.
#if HV_NEIGHBORS_BLOCKS == 1
layout(std430, binding = HV_NEIGHBORS_BINDING) readonly buffer NeighborsBuffer { int Neighbors[]; };
#else
layout(std430, binding = HV_NEIGHBORS_BINDING) readonly buffer NeighborsBuffer { int Neighbors[]; } NeighborsBlocks[HV_NEIGHBORS_BLOCKS];
#endif
// s(x) = dot(Field.xyz, x) + Field.w.
#if HV_FIELD_BLOCKS == 1
layout(std430, binding = HV_FIELD_BINDING) readonly buffer FieldBuffer { vec4 Field[]; };
#else
layout(std430, binding = HV_FIELD_BINDING) readonly buffer FieldBuffer { vec4 Field[]; } FieldBlocks[HV_FIELD_BLOCKS];
#endif
// Per boundary face (HV_BOUNDARY_WORDS words): (tetrahedron << 2) | face, then its three
// corners; the boundary pass's only (a declared std430 block counts against the stage's
// block limit, read or not).
#ifndef HV_RESOLVE_PASS
#if HV_BOUNDARY_BLOCKS == 1
layout(std430, binding = HV_BOUNDARY_BINDING) readonly buffer BoundaryBuffer { float BoundaryFaces[]; };
#else
layout(std430, binding = HV_BOUNDARY_BINDING) readonly buffer BoundaryBuffer { float BoundaryFaces[]; } BoundaryBlocks[HV_BOUNDARY_BLOCKS];
#endif
#endif

vec4 PlaneAt(uint tet, uint f)
{
#if HV_PLANES_BLOCKS == 1
  return Planes[4u * tet + f];
#else
  vec4 plane = vec4(0.0);
  HV_SPLIT_BEGIN(HV_PLANES_BLOCKS, HV_PLANES_RECORDS, 4u, tet)
  plane = PlanesBlocks[hvK].Planes[hvOffset + f];
  HV_SPLIT_END
  return plane;
#endif
}

// The neighbour of tetrahedron `tet` across face `face`.
int NeighborWord(uint tet, uint face)
{
#if HV_NEIGHBORS_BLOCKS == 1
  return Neighbors[4u * tet + face];
#else
  int word = -1;
  HV_SPLIT_BEGIN(HV_NEIGHBORS_BLOCKS, HV_NEIGHBORS_RECORDS, 4u, tet)
  word = NeighborsBlocks[hvK].Neighbors[hvOffset + face];
  HV_SPLIT_END
  return word;
#endif
}

vec4 FieldOf(uint tet)
{
#if HV_FIELD_BLOCKS == 1
  return Field[tet];
#else
  vec4 g = vec4(0.0);
  HV_SPLIT_BEGIN(HV_FIELD_BLOCKS, HV_FIELD_RECORDS, 1u, tet)
  g = FieldBlocks[hvK].Field[hvOffset];
  HV_SPLIT_END
  return g;
#endif
}

#ifndef HV_RESOLVE_PASS
// Word k of boundary face `face`.
float BoundaryWord(uint face, uint k)
{
#if HV_BOUNDARY_BLOCKS == 1
  return BoundaryFaces[uint(HV_BOUNDARY_WORDS) * face + k];
#else
  float word = 0.0;
  HV_SPLIT_BEGIN(HV_BOUNDARY_BLOCKS, HV_BOUNDARY_RECORDS, uint(HV_BOUNDARY_WORDS), face)
  word = BoundaryBlocks[hvK].BoundaryFaces[hvOffset + k];
  HV_SPLIT_END
  return word;
#endif
}
#endif
// The control-point table (docs/tetrahedral-path.md): per bin of the node range, the two nodes above its start and the two
// below its end.
layout(std430, binding = HV_TABLE_BINDING) readonly buffer ControlPointBuffer { vec4 ControlPoints[]; };
layout(std430, binding = HV_TRANSFER_FUNCTION_BINDING) readonly buffer TransferFunctionBuffer { float TFNodes[]; };
layout(std430, binding = HV_PSI_BINDING) readonly buffer PsiBuffer { float PsiTable[]; };

//VTK::RayCastListCommon::Dec

uniform int NumberOfNodes;
uniform int PsiTableSize;
uniform int ControlPointTableSize;
uniform vec2 ControlPointRange;

//VTK::HexVolumeNumerics::Dec

// Ray parameter where the line o + t d meets face f of tetrahedron `tet`, and
// dot(n, d) (> 0: leaving through it).
float PlaneHit(uint tet, int f, vec3 o, vec3 d, out float facing)
{
  vec4 plane = PlaneAt(tet, uint(f));
  facing = dot(plane.xyz, d);
  return -(dot(plane.xyz, o) + plane.w) / facing;
}

float FieldAt(uint tet, vec3 x)
{
  vec4 g = FieldOf(tet);
  return dot(g.xyz, x) + g.w;
}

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
