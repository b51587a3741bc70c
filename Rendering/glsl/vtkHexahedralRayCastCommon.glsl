// Declarations shared by the passes of vtkHexahedralRayCastMapper. The HV_ names are
// #defined by the mapper (binding points, flag bits, compiled features).
// Mesh data (uploaded once, std430 shader storage), model coordinates relative to the
// mesh centre. Each array is HV_<NAME>_BLOCKS storage blocks: one, unless it is larger
// than a block may be (vtkHexVolumeRayCastPasses::UploadMeshArray); the shaders read it
// through the functions below (PointAt, CellWord, NeighborWord, ScalarAt, BoundaryFace).
// An array of one block is read through a buffer texture over it where the mapper made
// one (HV_<NAME>_TEXTURE): on llvmpipe a texel fetch costs a third of the storage loads
// of the same data (docs/hexahedral-ray-casting.md, section 10).
//VTK::RayCastStorageCommon::Dec
#if HV_POINTS_TEXTURE
uniform samplerBuffer PointsTexture; // rgb32f, one texel per point
#elif HV_POINTS_BLOCKS == 1
layout(std430, binding = HV_POINTS_BINDING) readonly buffer PointsBuffer { float Points[]; };
#else
layout(std430, binding = HV_POINTS_BINDING) readonly buffer PointsBuffer { float Points[]; } PointsBlocks[HV_POINTS_BLOCKS];
#endif
// 8 point ids per cell (the low HV_ID_BITS of each word); the top bits of the 8 words
// are the cell's facts, prepared at upload (word k gives bits 4k..4k+3 of Cell.Code):
// for face f < 6 (word f) the first corner of its canonical order (2 bits), whether
// that order runs against the cell's (HV_FACE_REVERSED) and whether the face has a
// repeated corner (HV_FACE_REPEATED_CORNER); then HV_INVERTED_BIT (left-handed
// ordering), HV_DEGENERATE_BIT (no volume) and HV_COLLAPSED_BIT (an edge collapsed: a
// wedge, pyramid or tetrahedron written as a hexahedron).
#if HV_CELLS_TEXTURE
uniform usamplerBuffer CellsTexture; // rgba32ui, two texels per cell
#elif HV_CELLS_BLOCKS == 1
layout(std430, binding = HV_CELLS_BINDING) readonly buffer CellsBuffer { uint Cells[]; };
#else
layout(std430, binding = HV_CELLS_BINDING) readonly buffer CellsBuffer { uint Cells[]; } CellsBlocks[HV_CELLS_BLOCKS];
#endif
// 6 per cell: (neighbour << 3) | neighbour's face, or -1 on the boundary.
#if HV_NEIGHBORS_TEXTURE
uniform isamplerBuffer NeighborsTexture; // r32i
#elif HV_NEIGHBORS_BLOCKS == 1
layout(std430, binding = HV_NEIGHBORS_BINDING) readonly buffer NeighborsBuffer { int Neighbors[]; };
#else
layout(std430, binding = HV_NEIGHBORS_BINDING) readonly buffer NeighborsBuffer { int Neighbors[]; } NeighborsBlocks[HV_NEIGHBORS_BLOCKS];
#endif
#if HV_SCALARS_TEXTURE
uniform samplerBuffer ScalarsTexture; // r32f
#elif HV_SCALARS_BLOCKS == 1
layout(std430, binding = HV_SCALARS_BINDING) readonly buffer ScalarsBuffer { float Scalars[]; };
#else
layout(std430, binding = HV_SCALARS_BINDING) readonly buffer ScalarsBuffer { float Scalars[]; } ScalarsBlocks[HV_SCALARS_BLOCKS];
#endif
// (cell << 3) | face per boundary face; the boundary pass's only (a declared std430
// block counts against the stage's block limit, read or not).
#ifndef HV_RESOLVE_PASS
#if HV_BOUNDARY_BLOCKS == 1
layout(std430, binding = HV_BOUNDARY_BINDING) readonly buffer BoundaryBuffer { uint BoundaryFaces[]; };
#else
layout(std430, binding = HV_BOUNDARY_BINDING) readonly buffer BoundaryBuffer { uint BoundaryFaces[]; } BoundaryBlocks[HV_BOUNDARY_BLOCKS];
#endif
#endif

vec3 PointAt(uint id)
{
#if HV_POINTS_TEXTURE
  return texelFetch(PointsTexture, int(id)).xyz;
#elif HV_POINTS_BLOCKS == 1
  return vec3(Points[3u * id], Points[3u * id + 1u], Points[3u * id + 2u]);
#else
  vec3 x = vec3(0.0);
  HV_SPLIT_BEGIN(HV_POINTS_BLOCKS, HV_POINTS_RECORDS, 3u, id)
  x = vec3(PointsBlocks[hvK].Points[hvOffset], PointsBlocks[hvK].Points[hvOffset + 1u],
    PointsBlocks[hvK].Points[hvOffset + 2u]);
  HV_SPLIT_END
  return x;
#endif
}

// Word k of cell `cell` (its k-th point id and facts).
uint CellWord(uint cell, uint k)
{
#if HV_CELLS_TEXTURE
  return texelFetch(CellsTexture, int(2u * cell + k / 4u))[k % 4u];
#elif HV_CELLS_BLOCKS == 1
  return Cells[8u * cell + k];
#else
  uint word = 0u;
  HV_SPLIT_BEGIN(HV_CELLS_BLOCKS, HV_CELLS_RECORDS, 8u, cell)
  word = CellsBlocks[hvK].Cells[hvOffset + k];
  HV_SPLIT_END
  return word;
#endif
}

// The neighbour of cell `cell` across face `face`.
int NeighborWord(uint cell, uint face)
{
#if HV_NEIGHBORS_TEXTURE
  return texelFetch(NeighborsTexture, int(6u * cell + face)).x;
#elif HV_NEIGHBORS_BLOCKS == 1
  return Neighbors[6u * cell + face];
#else
  int word = -1;
  HV_SPLIT_BEGIN(HV_NEIGHBORS_BLOCKS, HV_NEIGHBORS_RECORDS, 6u, cell)
  word = NeighborsBlocks[hvK].Neighbors[hvOffset + face];
  HV_SPLIT_END
  return word;
#endif
}

// The scalar of point (or cell, with HV_CELL_SCALARS) `i`.
float ScalarAt(uint i)
{
#if HV_SCALARS_TEXTURE
  return texelFetch(ScalarsTexture, int(i)).x;
#elif HV_SCALARS_BLOCKS == 1
  return Scalars[i];
#else
  float s = 0.0;
  HV_SPLIT_BEGIN(HV_SCALARS_BLOCKS, HV_SCALARS_RECORDS, 1u, i)
  s = ScalarsBlocks[hvK].Scalars[hvOffset];
  HV_SPLIT_END
  return s;
#endif
}

#ifndef HV_RESOLVE_PASS
uint BoundaryFace(uint i)
{
#if HV_BOUNDARY_BLOCKS == 1
  return BoundaryFaces[i];
#else
  uint word = 0u;
  HV_SPLIT_BEGIN(HV_BOUNDARY_BLOCKS, HV_BOUNDARY_RECORDS, 1u, i)
  word = BoundaryBlocks[hvK].BoundaryFaces[hvOffset];
  HV_SPLIT_END
  return word;
#endif
}
#endif

// One bit per cell: the transfer function gives its scalar range some extinction
// (vtkHexahedralRayCastMapper::UploadTables). Without it the cell is empty space.
#if HV_TABLE_TEXTURES
uniform usamplerBuffer VisibleCellsTexture; // r32ui
#define HV_VISIBLE_CELLS_WORD(k) texelFetch(VisibleCellsTexture, int(k)).x
#else
layout(std430, binding = HV_VISIBLE_CELLS_BINDING) readonly buffer VisibleCellsBuffer { uint VisibleCells[]; };
#define HV_VISIBLE_CELLS_WORD(k) VisibleCells[k]
#endif

bool CellIsVisible(uint cell)
{
  return ((HV_VISIBLE_CELLS_WORD(cell >> 5) >> (cell & 31u)) & 1u) != 0u;
}
//VTK::RayCastListCommon::Dec

uniform int NumberOfNodes;
uniform int PsiTableSize;
uniform float PatchSlack;

//VTK::HexVolumeNumerics::Dec

struct Cell
{
  uint Ids[8];
  vec3 X[8];
  uint Code;         // the facts of the top bits
  float Orientation; // +1, -1 (left-handed), 0 (no volume)
  bool Collapsed;    // an edge collapsed to a point
};

Cell LoadCell(uint cell)
{
  Cell c;
  c.Code = 0u;
#if HV_CELLS_TEXTURE
  uvec4 low = texelFetch(CellsTexture, int(2u * cell));
  uvec4 high = texelFetch(CellsTexture, int(2u * cell + 1u));
#endif
  for (int k = 0; k < 8; ++k)
  {
#if HV_CELLS_TEXTURE
    uint word = (k < 4 ? low : high)[k & 3];
#else
    uint word = CellWord(cell, uint(k));
#endif
    uint id = word & HV_ID_MASK;
    c.Code |= (word >> HV_ID_BITS) << (4 * k);
    c.Ids[k] = id;
    c.X[k] = PointAt(id);
  }
  c.Orientation = (c.Code & HV_DEGENERATE_BIT) != 0u ? 0.0 : ((c.Code & HV_INVERTED_BIT) != 0u ? -1.0 : 1.0);
  c.Collapsed = (c.Code & HV_COLLAPSED_BIT) != 0u;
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

// The face from its corners in the cell's order and its facts (4 bits of Cell.Code).
// The corners are picked by selection, not by indexing with the rotation: with a
// constant face (NextCrossing) every index is a constant, and no local array is ever
// indexed by a variable. Drivers keep such arrays in per-lane scratch memory (and
// llvmpipe's compute shaders, which run as coroutines, keep them in the coroutine
// frame), which makes every other access to them slow too.
Face MakeFace(int face, uint facts, vec3 x0, vec3 x1, vec3 x2, vec3 x3)
{
  Face f;
  int first = int(facts & 3u);
  f.Reversed = (facts & HV_FACE_REVERSED) != 0u;
  int stride = f.Reversed ? 3 : 1;
  int k1 = (first + stride) & 3;
  int k2 = (first + 2) & 3;
  int k3 = (first + 3 * stride) & 3;
  vec3 p0 = CornerParametric(kHexFaces[4 * face]);
  vec3 p1 = CornerParametric(kHexFaces[4 * face + 1]);
  vec3 p2 = CornerParametric(kHexFaces[4 * face + 2]);
  vec3 p3 = CornerParametric(kHexFaces[4 * face + 3]);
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

uint FaceFacts(uint code, int face)
{
  return (code >> (4 * face)) & 15u;
}

// Face `face` of a loaded cell; `face` must be a constant where speed matters (above).
Face CellFace(Cell c, int face)
{
  return MakeFace(face, FaceFacts(c.Code, face), c.X[kHexFaces[4 * face]], c.X[kHexFaces[4 * face + 1]],
    c.X[kHexFaces[4 * face + 2]], c.X[kHexFaces[4 * face + 3]]);
}

// Corner k of face `face` (known only at run time) of a loaded cell, selected among
// constant indices: c.X stays in registers (see MakeFace).
vec3 FaceCornerAt(Cell c, int face, int k)
{
  vec3 x = c.X[kHexFaces[20 + k]];
  x = face == 4 ? c.X[kHexFaces[16 + k]] : x;
  x = face == 3 ? c.X[kHexFaces[12 + k]] : x;
  x = face == 2 ? c.X[kHexFaces[8 + k]] : x;
  x = face == 1 ? c.X[kHexFaces[4 + k]] : x;
  return face == 0 ? c.X[kHexFaces[k]] : x;
}

// Face `face` (known only at run time) of a loaded cell, without reading the mesh
// buffers again: on llvmpipe a gather costs every lane of the vector, taken or not.
Face LoadedCellFace(Cell c, int face)
{
  return MakeFace(face, FaceFacts(c.Code, face), FaceCornerAt(c, face, 0), FaceCornerAt(c, face, 1),
    FaceCornerAt(c, face, 2), FaceCornerAt(c, face, 3));
}

// Face `face` of cell `cell` read from the mesh buffers, for a face known only at run
// time (an entry from the crossing list, a collapsed cell's entry face).
Face LoadFace(uint cell, int face)
{
  vec3 x[4];
  for (int k = 0; k < 4; ++k)
  {
    uint id = CellWord(cell, uint(kHexFaces[4 * face + k])) & HV_ID_MASK;
    x[k] = PointAt(id);
  }
  return MakeFace(face, CellWord(cell, uint(face)) >> HV_ID_BITS, x[0], x[1], x[2], x[3]);
}

// The parametric point at (u, v) of a face known only at run time: only the corners'
// parametric coordinates (constants) and the rotation are needed.
vec3 FaceParametricAt(uint code, int face, vec2 uv)
{
  Face f = MakeFace(face, FaceFacts(code, face), vec3(0.0), vec3(0.0), vec3(0.0), vec3(0.0));
  return BilinearPatchPoint(f.P[0], f.P[1], f.P[2], f.P[3], uv.x, uv.y);
}

// Whether face `face` of a cell has a repeated corner (a triangle of a wedge, pyramid
// or tetrahedron written as a hexahedron): the canonical order of such a face need not
// agree between the two cells sharing it.
bool FaceHasRepeatedCorner(uint code, int face)
{
  return (FaceFacts(code, face) & HV_FACE_REPEATED_CORNER) != 0u;
}

int IntersectFace(vec3 o, vec3 d, Face f, out vec3 hit0, out vec3 hit1)
{
  return IntersectRayBilinearPatch(o, d, f.Q[0], f.Q[1], f.Q[2], f.Q[3], PatchSlack, hit0, hit1);
}

vec3 FaceParametric(Face f, vec2 uv)
{
  return BilinearPatchPoint(f.P[0], f.P[1], f.P[2], f.P[3], uv.x, uv.y);
}
