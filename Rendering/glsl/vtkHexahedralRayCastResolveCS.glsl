// Resolve pass (compute): per pixel, sort the boundary crossings, then for every entry
// into the mesh walk the ray from cell to cell through the face adjacency (exit =
// nearest bilinear-patch hit beyond the entry), integrating each cell segment, until the
// ray leaves the mesh; the next entry beyond that point continues it (non-convex
// meshes). A ray whose first crossing leaves the mesh starts inside it (camera or near
// plane inside): its first cell is found by walking back from that crossing.
//
// The walk is resumable: an invocation takes at most StepsPerDispatch steps (cells
// walked, cells walked back, crossings looked at), then saves its ray (RayState) and
// lists it for the next dispatch; vtkHexVolumeRayCastPasses dispatches again until no
// ray is left. No invocation runs long enough for a driver's loop limiter or a GPU
// watchdog to cut it off, whatever the mesh size (docs/hexahedral-ray-casting.md).

// The resolve does not read the boundary faces: their blocks are not declared here.
#define HV_RESOLVE_PASS
//VTK::HexahedralRayCastCommon::Dec
//VTK::RayCastResumeCommon::Dec

uniform float MinimumTransmittance;
uniform float CrossingTolerance;
uniform float UnitDistance; // the transfer function's (the non-composite blend modes)

// The scalar field of a cell along the ray from t0 (parametric p0) to t1 (p1), as a
// cubic in lambda = (t - t0) / (t1 - t0): along the straight parametric segment, or in
// a collapsed cell through samples at lambda = 1/3, 2/3 mapped back to the cell.
bool SegmentCubic(uint cell, Cell c, vec3 o, vec3 d, float t0, float t1, vec3 p0, vec3 p1, out vec4 cubic,
  out float a[8])
{
#if HV_CELL_SCALARS
  float s = ScalarAt(cell);
  cubic = vec4(s, 0.0, 0.0, 0.0);
  a = float[8](s, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  return !(isnan(s) || isinf(s));
#else
  float f[8];
  bool finite = true;
  for (int k = 0; k < 8; ++k)
  {
    f[k] = ScalarAt(c.Ids[k]);
    finite = finite && !(isnan(f[k]) || isinf(f[k]));
  }
  TrilinearCoefficients(f, a);
  cubic = CubicAlongSegment(a, p0, p1 - p0);
#ifdef HV_COLLAPSED_CELLS
  if (c.Collapsed)
  {
    vec3 ax[8];
    TrilinearCoefficientsVec(c.X, ax);
    float size = length(c.X[6] - c.X[0]) + length(c.X[7] - c.X[1]);
    float samples[4];
    samples[0] = cubic.x;
    samples[3] = EvaluateTrilinear(a, p1);
    for (int k = 1; k < 3; ++k)
    {
      float lambda = float(k) / 3.0;
      vec3 p;
      bool found = InvertTrilinear(ax, o + mix(t0, t1, lambda) * d, mix(p0, p1, lambda), 8, 1e-5, 1e-6 * size, p);
      samples[k] = found ? EvaluateTrilinear(a, clamp(p, 0.0, 1.0)) : EvaluateCubic(cubic, lambda);
    }
    cubic = CubicThroughSamples(samples);
  }
#endif
  return finite;
#endif
}

#ifdef HV_ERROR_CONTROL
// Error control (vtkHexahedralRayCastMapper::ErrorTolerance; docs/error-control.md).
uniform float IntegrationTolerance; // the share of the tolerance the integration may use
uniform vec3 MeshBoundsMin;         // the mesh's bounding box, centred model coordinates
uniform vec3 MeshBoundsMax;
uniform float CurvedSensitivity;    // the transfer function's largest ScalarSensitivity
uniform int CurvedCellsOffset;      // first word of the curved-cell bits after the visible bits
const int kMaxCurvedParts = 16;

// The ray's budget per unit of world length: half the integration's share of the
// tolerance spread over the longest path the ray can have inside the mesh, its chord
// of the bounding box (the other half goes by opacity: ErrorPerOpacity).
float RayErrorPerLength(vec3 o, vec3 d, float worldLength, float tMax)
{
  // An axis the ray is parallel to gives +-1e30 either side (inside that slab) or a
  // slab the ray misses: no division by zero.
  vec3 inverse = 1.0 / vec3(abs(d.x) > 1e-30 ? d.x : 1e-30, abs(d.y) > 1e-30 ? d.y : 1e-30,
    abs(d.z) > 1e-30 ? d.z : 1e-30);
  vec3 ta = (MeshBoundsMin - o) * inverse;
  vec3 tb = (MeshBoundsMax - o) * inverse;
  vec3 lo = min(ta, tb);
  vec3 hi = max(ta, tb);
  float tIn = max(max(max(lo.x, lo.y), lo.z), 0.0);
  float tOut = min(min(min(hi.x, hi.y), hi.z), tMax);
  float chord = max(tOut - tIn, 0.0) * worldLength;
  return 0.5 * IntegrationTolerance / max(chord, 1e-30);
}

// Set at upload where a straight parametric path may be too far from the true one for
// the tolerance (vtkHexahedralRayCastMapper::AppendCurvedCells): a segment of world
// length L through the cell may deviate by about CellCurvature L^2 times the cell's
// largest ScalarSensitivity; 0 for a cell that is straight enough for any ray.
float CellCurvature(uint cell)
{
  uint code = (HV_VISIBLE_CELLS_WORD(uint(CurvedCellsOffset) + (cell >> 1)) >> ((cell & 1u) * 16u)) & 0xffffu;
  return code == 0u ? 0.0 : exp2((float(code) - 32768.0) / 64.0);
}

// Whether a segment of world length L through the cell needs the true path for the
// ray's budget there (the length share, as PlanTruePath's test).
bool SegmentNeedsTruePath(uint cell, float L, float frontTransmittance)
{
  float curvature = CellCurvature(cell);
  return curvature > 0.0 && curvature * L * L > ErrorPerLength / max(frontTransmittance, 1e-30);
}

// The field at the ray's point lambda of the segment, the point mapped back to the cell
// by Newton from the straight path's point moved by `bend` times 4 lambda (1 - lambda)
// (a straight path's deviation is about that parabola: from the midpoint's, Newton then
// has little left to do); where that fails, the straight path's value.
float FieldOnRay(float a[8], vec3 ax[8], float size, vec3 o, vec3 d, float t0, float t1, vec3 p0, vec3 p1,
  float lambda, vec4 straight, vec3 bend, out vec3 p)
{
#ifdef HV_PROFILE
  ++ProfileMappedPoints;
#endif
  vec3 guess = mix(p0, p1, lambda) + (4.0 * lambda * (1.0 - lambda)) * bend;
  bool found = InvertTrilinear(ax, o + mix(t0, t1, lambda) * d, guess, 8, 1e-5, 1e-6 * size, p);
  p = found ? p : guess;
  return found ? EvaluateTrilinear(a, clamp(p, 0.0, 1.0)) : EvaluateCubic(straight, lambda);
}
#endif

// Nearest crossing out of the cell beyond t0 (forward), or into it before t0
// (backward). Crossings within CrossingTolerance of t0 count (a ray through an edge
// may hit the next face a rounding error before t0); the direction test (leaving
// forward, entering backward) keeps them from sending the ray back. The face the ray
// came through counts only for its other hit: a curved face can be crossed twice.
// If nothing qualifies, the nearest crossing in the right direction on the wrong side
// of t0 is taken, clamped to t0: a ray that only grazes an edge of the cell leaves
// where it entered, give or take rounding. "Wrong side" means within 1e3
// CrossingTolerance, and within 1% of the cell's own extent along the ray, so that in
// tiny cells it cannot reach back to a face the ray crossed earlier. `strict` (a ray
// stalled at an edge, see Traverse) counts only crossings beyond t0 + CrossingTolerance
// and takes no fallback. `kCrossingRescue`, tried when nothing else finds an exit
// (a ray nearly tangent to a curved face, whose two close roots float cannot tell
// apart), accepts patch hits up to kRescuePatchSlack outside the patch, in either
// direction, without fallback: some exit, rather than a lost ray. Returns the face, or -1.
const int kCrossingStrict = 0;
const int kCrossingNormal = 1;
const int kCrossingRescue = 2;
const float kRescuePatchSlack = 1e-2;

// The running choice of NextCrossing: the best crossing so far and the fallback.
// Only (t, u, v) and the face are kept per hit: the parametric point is computed once,
// for the face chosen (on llvmpipe a masked assignment costs every lane every time).
struct CrossingChoice
{
  vec3 Best; // (t, u, v)
  int BestIndex;
  vec3 Fallback;
  int FallbackIndex;
};

void ConsiderHit(inout CrossingChoice choice, vec3 h, int f, Face face, float outward, float slack, int entryFace,
  vec3 d, float t0, bool forward, bool anyDirection, float fallbackWindow)
{
  float facing = dot(d, BilinearPatchNormal(face.Q[0], face.Q[1], face.Q[2], face.Q[3], h.y, h.z)) * outward;
  if (!anyDirection && !(forward ? facing >= 0.0 : facing <= 0.0))
  {
    return;
  }
  bool candidate =
    forward ? (h.x >= t0 - slack && h.x < choice.Best.x) : (h.x <= t0 + slack && h.x > choice.Best.x);
  if (candidate)
  {
    choice.Best = h;
    choice.BestIndex = f;
  }
  else if (f != entryFace && (forward ? h.x > choice.Fallback.x : h.x < choice.Fallback.x) &&
    abs(h.x - t0) <= fallbackWindow)
  {
    choice.Fallback = h;
    choice.FallbackIndex = f;
  }
}

// One face of NextCrossing; called with a constant `f` for each face, so that the
// face's corners are registers (see CellFace).
void ConsiderFace(inout CrossingChoice choice, Cell c, int f, int entryFace, vec3 o, vec3 d, float t0,
  bool forward, int mode, float fallbackWindow)
{
  Face face = CellFace(c, f);
  vec3 hit0, hit1;
#ifdef HV_PROFILE
  ++ProfilePatchTests;
#endif
  bool rescue = mode == kCrossingRescue;
  int n = IntersectRayBilinearPatch(
    o, d, face.Q[0], face.Q[1], face.Q[2], face.Q[3], rescue ? kRescuePatchSlack : PatchSlack, hit0, hit1);
  float outward = (face.Reversed ? -1.0 : 1.0) * c.Orientation;
  float slack = (f == entryFace || mode == kCrossingStrict) ? -CrossingTolerance : CrossingTolerance;
  if (n > 0)
  {
    ConsiderHit(choice, hit0, f, face, outward, slack, entryFace, d, t0, forward, rescue, fallbackWindow);
  }
  if (n > 1)
  {
    ConsiderHit(choice, hit1, f, face, outward, slack, entryFace, d, t0, forward, rescue, fallbackWindow);
  }
}

int NextCrossing(Cell c, int entryFace, vec3 o, vec3 d, float t0, bool forward, int mode, out vec3 best,
  out vec3 bestParametric)
{
  float extent = (length(c.X[6] - c.X[0]) + length(c.X[7] - c.X[1])) / max(length(d), 1e-30);
  float fallbackWindow = mode != kCrossingNormal ? -1.0
                                                 : min(1e3 * CrossingTolerance, max(1e-2 * extent, 16.0 * CrossingTolerance));
  CrossingChoice choice;
  choice.BestIndex = -1;
  choice.FallbackIndex = -1;
  choice.Fallback = vec3(forward ? -1e30 : 1e30, 0.0, 0.0);
  choice.Best = vec3(forward ? 1e30 : -1e30, 0.0, 0.0);
  ConsiderFace(choice, c, 0, entryFace, o, d, t0, forward, mode, fallbackWindow);
  ConsiderFace(choice, c, 1, entryFace, o, d, t0, forward, mode, fallbackWindow);
  ConsiderFace(choice, c, 2, entryFace, o, d, t0, forward, mode, fallbackWindow);
  ConsiderFace(choice, c, 3, entryFace, o, d, t0, forward, mode, fallbackWindow);
  ConsiderFace(choice, c, 4, entryFace, o, d, t0, forward, mode, fallbackWindow);
  ConsiderFace(choice, c, 5, entryFace, o, d, t0, forward, mode, fallbackWindow);
  best = choice.Best;
  int bestIndex = choice.BestIndex;
  if (bestIndex < 0 && choice.FallbackIndex >= 0)
  {
    best = choice.Fallback;
    bestIndex = choice.FallbackIndex;
  }
  bestParametric = vec3(0.0);
  if (bestIndex >= 0)
  {
    bestParametric = FaceParametricAt(c.Code, bestIndex, best.yz);
    best.x = forward ? max(best.x, t0) : min(best.x, t0);
  }
  return bestIndex;
}

// Whether the ray really runs inside the cell between t0 and t1: the boundary pass
// accepts a patch hit a little outside the patch (so that rays through an edge are
// not lost), which at a silhouette edge means a ray that passes just outside the mesh.
// The midpoint of such a segment maps outside the parametric cube.
bool InsideCell(Cell c, vec3 o, vec3 d, float t0, float t1, vec3 p0, vec3 p1)
{
  vec3 a[8];
  TrilinearCoefficientsVec(c.X, a);
  vec3 x = o + 0.5 * (t0 + t1) * d;
  float size = length(c.X[6] - c.X[0]) + length(c.X[7] - c.X[1]);
  vec3 p;
  InvertTrilinear(a, x, 0.5 * (p0 + p1), 8, 1e-5, 1e-6 * size, p);
  return all(greaterThanEqual(p, vec3(-1e-3))) && all(lessThanEqual(p, vec3(1.0 + 1e-3)));
}

// A ray between dispatches: where it is and what it has gathered.
const uint kPhaseLocate = 1u; // walking back to the cell of the ray origin
const uint kPhaseSeek = 2u;   // looking for the next entry in the crossing list
const uint kPhaseWalk = 3u;   // walking and integrating through the mesh
const uint kPhaseDone = 4u;
// Left, unchanged since its last step but for this phase, to the full variant (set by
// a deferring variant; stored as kPhaseWalk): the loops' tests of the phase end it.
const uint kPhaseDeferred = 5u;

struct Ray
{
  uint Phase;
  uint Cell;
  int EntryFace;    // face the walk entered Cell by (-1: at P0 inside it)
  vec2 EntryUV;     // where, in the face's canonical (u, v)
  float T0;         // ray parameter of the walk's position
  vec3 P0;          // its parametric coordinates in Cell, when EntryFace < 0 or Steps == 0
  int Stalled;      // steps without progress in t in a row (see WalkStep)
  uint Steps;       // steps of this walk (or walk back)
  uint LastNode;    // the crossing looked at last (1-based list node; 0: none yet),
  float LastT;      // and its t: the next is the one after it in (t, node) order
  float TCurrent;   // how far the ray has been integrated
  float TFirst;     // t of the first crossing (LOCATE: candidates within tolerance of it)
  PieceResult Acc;  // composite and isosurface blending
#if HV_BLEND_MODE != HV_BLEND_COMPOSITE
  vec3 Blend;       // the other blend modes' state (BlendSegment); composite carries none
#endif
};

// RayState layout (std430, kRayStateVectors vec4 per ray).
const uint kRayStateVectors = 5u;

Ray LoadRay(uint index)
{
  uint base = kRayStateVectors * index;
  vec4 a = RayState[base];
  vec4 e = RayState[base + 1u];
  vec4 w = RayState[base + 2u];
  uvec4 ids = floatBitsToUint(RayState[base + 3u]);
  vec4 l = RayState[base + 4u];
  Ray r;
  r.Acc.Color = a.rgb;
  r.Acc.Transmittance = a.a;
  r.P0 = e.xyz;
  r.T0 = e.w;
  r.EntryUV = w.xy;
  r.TCurrent = w.z;
  r.TFirst = w.w;
  r.Cell = ids.x;
  r.LastNode = ids.y;
  r.LastT = l.x;
#if HV_BLEND_MODE != HV_BLEND_COMPOSITE
  r.Blend = l.yzw;
#endif
  r.Phase = ids.z & 7u;
  r.EntryFace = int((ids.z >> 3) & 7u) - 1;
  r.Stalled = int(ids.z >> 8);
  r.Steps = ids.w;
  return r;
}

void StoreRay(uint index, Ray r)
{
  uint base = kRayStateVectors * index;
  RayState[base] = vec4(r.Acc.Color, r.Acc.Transmittance);
  RayState[base + 1u] = vec4(r.P0, r.T0);
  RayState[base + 2u] = vec4(r.EntryUV, r.TCurrent, r.TFirst);
  uint phaseFaceStalled = r.Phase | (uint(r.EntryFace + 1) << 3) | (uint(r.Stalled) << 8);
  RayState[base + 3u] = uintBitsToFloat(uvec4(r.Cell, r.LastNode, phaseFaceStalled, r.Steps));
#if HV_BLEND_MODE != HV_BLEND_COMPOSITE
  RayState[base + 4u] = vec4(r.LastT, r.Blend);
#else
  RayState[base + 4u] = vec4(r.LastT, 0.0, 0.0, 0.0);
#endif
}

// Blend modes (docs/blend-modes.md): what a segment of the field (the cubic c over the
// world length L) adds to the ray. Blend holds, for maximum and minimum intensity,
// (extremum so far, 1 once a segment was seen); for average and additive, (the integral
// of tau(s) s, the length; both within AverageScalarRange for average; additive: z = 1
// once the ray met the mesh); for isosurfaces, z the iso-value interval the field is in
// (-1: the walk has just entered the mesh).
const float kIsoIndexUnset = -1.0;

void BlendSegment(inout Ray r, vec4 c, float L)
{
#if HV_BLEND_MODE == HV_BLEND_MAXIMUM || HV_BLEND_MODE == HV_BLEND_MINIMUM
  vec2 range = CubicRange(c);
#if HV_BLEND_MODE == HV_BLEND_MAXIMUM
  r.Blend.x = r.Blend.y > 0.0 ? max(r.Blend.x, range.y) : range.y;
#else
  r.Blend.x = r.Blend.y > 0.0 ? min(r.Blend.x, range.x) : range.x;
#endif
  r.Blend.y = 1.0;
#elif HV_BLEND_MODE == HV_BLEND_AVERAGE || HV_BLEND_MODE == HV_BLEND_ADDITIVE
  r.Blend.xy += IntegrateSegment(c, L).Color.xy;
#elif HV_BLEND_MODE == HV_BLEND_ISOSURFACE
  int index = r.Blend.z == kIsoIndexUnset ? IsoIndex(c.x) : int(r.Blend.z);
  CrossIsoValuesAlong(c, index, UnitDistance, r.Acc);
  r.Blend.z = float(index);
#else
  PieceResult segment = IntegrateSegment(c, L);
#ifdef HV_QUADRATURE_DEFERRED
  // Not where the ray is deferred: its state stays that before this segment (WalkStep).
  if (!PieceNeedsRefinement)
#endif
  {
    CompositeFrontToBack(r.Acc, segment);
  }
#endif
}

#ifdef HV_SHADE
// Shading's view of the segment from (t0, p0) to (t1, p1) through cell c of field a.
void BeginShadedSegment(Cell c, float a[8], vec3 o, vec3 d, float t0, float t1, vec3 p0, vec3 p1)
{
  Shading.A = a;
  TrilinearCoefficientsVec(c.X, Shading.AX);
  Shading.P0 = p0;
  Shading.DP = p1 - p0;
  Shading.X0 = o + t0 * d;
  Shading.DX = (t1 - t0) * d;
  Shading.Ray = normalize(ModelToWorldLinear * d);
}

// The part [l0, l1] of `whole` (a curved cell's part: its normals are taken on the
// straight parametric path).
void ShadePart(ShadedSegment whole, float l0, float l1)
{
  Shading.P0 = whole.P0 + l0 * whole.DP;
  Shading.DP = (l1 - l0) * whole.DP;
  Shading.X0 = whole.X0 + l0 * whole.DX;
  Shading.DX = (l1 - l0) * whole.DX;
}
#endif

// The pixel of the ray (premultiplied RGBA).
vec4 BlendPixel(Ray r)
{
#if HV_BLEND_MODE == HV_BLEND_MAXIMUM || HV_BLEND_MODE == HV_BLEND_MINIMUM
  return r.Blend.y > 0.0 ? ValueColor(r.Blend.x, UnitDistance) : vec4(0.0);
#elif HV_BLEND_MODE == HV_BLEND_AVERAGE
  float g = clamp(UnitDistance * r.Blend.x / max(r.Blend.y, 1e-30), 0.0, 1.0);
  return r.Blend.y > 0.0 ? vec4(vec3(g), 1.0) : vec4(0.0);
#elif HV_BLEND_MODE == HV_BLEND_ADDITIVE
  return r.Blend.z > 0.0 ? vec4(vec3(clamp(r.Blend.x, 0.0, 1.0)), 1.0) : vec4(0.0);
#else
  return vec4(r.Acc.Color, 1.0 - r.Acc.Transmittance);
#endif
}

// Whether a cell the transfer function leaves empty can be crossed without its
// segment: not where every value counts (extrema, the length of an average).
bool SkipsEmptyCells()
{
#if HV_BLEND_MODE == HV_BLEND_MAXIMUM || HV_BLEND_MODE == HV_BLEND_MINIMUM || HV_BLEND_MODE == HV_BLEND_AVERAGE
  return false;
#else
  return true;
#endif
}

#ifdef HV_ERROR_CONTROL
// A segment through a curved cell, integrated along the true path where it needs it
// (docs/error-control.md, section 4). The field at the ray's midpoint (mapped back by
// Newton) is compared with the straight path's cubic: a straight path's deviation is
// largest about its middle. Within what the tolerance allows there, the straight cubic
// is integrated. Otherwise the cubic through four points of the ray mapped back to the
// cell (as for a collapsed cell, SegmentCubic) is checked against that same midpoint,
// a fifth point: within what is allowed it is integrated whole; if not, the segment is
// cut into as many parts as the difference needs (an interpolating cubic's error falls
// with the fourth power of the part's length; twice the midpoint's difference for the
// largest between the nodes), each the cubic through four points of its own. The plan
// maps nothing; the walk's one loop makes each part (TruePathPart: the midpoint first,
// then the whole segment as one part) and integrates it. Points are mapped back in one
// place and the integration is in one: on llvmpipe every inlined copy costs time in
// every lane, whichever lanes take it.
struct TruePath
{
  int Parts;
  bool Straight; // the straight cubic is integrated (no part is made)
  bool Planning; // the midpoint is not mapped yet: the first part maps it and decides Straight
  bool Whole;    // the part being made is the whole segment's, to be checked (PartsNeeded)
  vec4 Cubic;    // the straight cubic, or the part's
  vec3 AX[8];    // the cell's trilinear map, for parts
  float Size;
  vec3 Bend;     // the true path's parametric point at the middle less the straight one's
  float FStart;  // the field at the start of the next part
  float FMiddle; // the field at the ray's midpoint (mapped back)
  float Allowed; // the scalar error allowed along the segment
};

TruePath PlanTruePath(Cell c, float L, vec4 straight, float frontTransmittance)
{
  TruePath path;
  path.Parts = 1;
  path.Cubic = straight;
  TrilinearCoefficientsVec(c.X, path.AX);
  path.Size = length(c.X[6] - c.X[0]) + length(c.X[7] - c.X[1]);
  path.FStart = straight.x;
  path.Bend = vec3(0.0);
  path.FMiddle = 0.0;
  path.Allowed = AllowedScalarDeviation(
    PieceBudget(ErrorPerLength, 0.0, L, 0.0, frontTransmittance), L, CurvedSensitivity);
  path.Straight = false;
  path.Planning = true;
  path.Whole = true;
  return path;
}

// Part k of the planned path: the cubic through the field at the start (carried from
// the part before), at a third and two thirds of the part, and at its end (mapped back,
// but for the last part's end, the exit's); while planning, the ray's midpoint first,
// which may show the straight cubic close enough (then returned, and no part is made).
// Each point in one place of the shader.
vec4 TruePathPart(inout TruePath path, int k, float a[8], vec3 o, vec3 d, float t0, float t1, vec3 p0, vec3 p1,
  vec4 straight)
{
  float l0 = float(k) / float(path.Parts);
  float l1 = float(k + 1) / float(path.Parts);
  float samples[4];
  samples[0] = path.FStart;
  samples[3] = EvaluateCubic(straight, 1.0);
  int mapped = k + 1 == path.Parts ? 2 : 3;
  for (int i = path.Planning ? 0 : 1; i <= mapped; ++i)
  {
    vec3 p;
    float lambda = i == 0 ? 0.5 : (i == 3 ? l1 : mix(l0, l1, float(i) / 3.0));
    float f = FieldOnRay(a, path.AX, path.Size, o, d, t0, t1, p0, p1, lambda, straight, path.Bend, p);
    if (i == 0)
    {
      path.FMiddle = f;
      path.Bend = p - mix(p0, p1, 0.5);
      path.Planning = false;
      path.Straight = abs(f - EvaluateCubic(straight, 0.5)) <= path.Allowed; // straight enough
      if (path.Straight)
      {
        break;
      }
    }
    else
    {
      samples[i] = f;
    }
  }
  path.FStart = samples[3];
  return path.Straight ? straight : CubicThroughSamples(samples);
}

// How many parts the whole segment's cubic asks for: its difference from the midpoint,
// twice for the largest between the nodes, with the fourth-power rule.
int PartsNeeded(TruePath path)
{
  float residual = 2.0 * abs(path.FMiddle - EvaluateCubic(path.Cubic, 0.5));
  return max(int(min(ceil(sqrt(sqrt(residual / path.Allowed))), float(kMaxCurvedParts))), 1);
}
#endif

const int kMaxStalledSteps = 64;

// Look at the crossings from the first again.
void ForgetCrossings(inout Ray r)
{
  r.LastNode = 0u;
  r.LastT = kBeforeAllCrossings;
}
uint CellSegments = 0u; // cells this invocation walked, summed into Counters once
bool NeededTruePath = false; // some segment of this invocation's needed the true path

// Start a walk in `cell` at (t0, p0), entered through `entryFace` (-1: p0 is inside).
void BeginWalk(inout Ray r, uint cell, int entryFace, float t0, vec3 p0)
{
  r.Phase = kPhaseWalk;
  r.Cell = cell;
  r.EntryFace = entryFace;
  r.T0 = t0;
  r.P0 = p0;
  r.Stalled = 0;
  r.Steps = 0u;
#if HV_BLEND_MODE == HV_BLEND_ISOSURFACE
  r.Blend.z = kIsoIndexUnset; // the field's interval restarts at the entry
#endif
}

// The walk is over at tEnd: look for the next entry beyond it, or stop.
void EndWalk(inout Ray r, float tEnd, float tMax)
{
  r.TCurrent = tEnd;
  r.Phase = (r.TCurrent < tMax && r.Acc.Transmittance > MinimumTransmittance) ? kPhaseSeek : kPhaseDone;
}

// One step of the walk: integrate the segment through the current cell and move to the
// next. The walk ends (EndWalk) when the ray leaves the mesh, reaches tMax, becomes
// opaque, or is lost.
void WalkStep(inout Ray r, vec3 o, vec3 d, float worldLength, float tMax)
{
  if (r.Steps >= uint(MaxSteps))
  {
    atomicAdd(Counters[HV_COUNTER_STEP_LIMIT_HITS], 1u);
    EndWalk(r, r.T0, tMax);
    return;
  }
  // A ray through an edge shared by several cells can be handed round the edge at one
  // t; after a few such steps only crossings beyond t0 count, which one cell round the
  // edge (the one the ray enters) has. Without end: the walk is given up (lost).
  if (r.Stalled > kMaxStalledSteps)
  {
    atomicAdd(Counters[HV_COUNTER_LOST_RAYS], 1u);
    EndWalk(r, r.T0, tMax);
    return;
  }
  ++CellSegments;
  uint cell = r.Cell;
  float t0 = r.T0;
  Cell c = LoadCell(cell);
  vec3 p0 = r.P0;
  if (r.Steps > 0u)
  {
    // The shared face in canonical order gives the same (u, v) from both sides. A
    // triangle's canonical order can differ between its two cells
    // (docs/hexahedral-ray-casting.md, section 3): there the entry is found again on
    // this cell's own parametrisation of the face, at the hit nearest t0.
    vec2 uv = r.EntryUV;
#ifdef HV_REPEATED_CORNERS
    if (FaceHasRepeatedCorner(c.Code, r.EntryFace))
    {
      vec3 hit0, hit1;
      int hits = IntersectFace(o, d, LoadedCellFace(c, r.EntryFace), hit0, hit1);
      if (hits > 0)
      {
        uv = hits > 1 && abs(hit1.x - t0) < abs(hit0.x - t0) ? hit1.yz : hit0.yz;
      }
    }
#endif
    p0 = FaceParametricAt(c.Code, r.EntryFace, uv);
  }
  // Strict first for a stalled ray, then the normal test, then (not at a boundary
  // entry, see below) the rescue; one copy of the test, run once in all but rare steps.
  vec3 exitHit, p1;
  int face = -1;
  int lastMode = r.Steps > 0u ? kCrossingRescue : kCrossingNormal;
  int mode = r.Stalled > 4 ? kCrossingStrict : kCrossingNormal;
  for (; face < 0 && mode <= lastMode; ++mode)
  {
    face = NextCrossing(c, r.EntryFace, o, d, t0, true, mode, exitHit, p1);
  }
  if (face >= 0 && mode - 1 == kCrossingRescue)
  {
    atomicAdd(Counters[HV_COUNTER_RESCUED_STEPS], 1u);
  }
  if (face < 0)
  {
    // No way out. Right at a boundary entry this is an entry the exact test accepted
    // within its slack on the wrong side of an edge; the face on the right side has
    // its own entry at the same t, tried next. Further in, the ray is lost.
    if (r.Steps > 0u)
    {
      atomicAdd(Counters[HV_COUNTER_LOST_RAYS], 1u);
    }
    EndWalk(r, t0, tMax);
    return;
  }
  float t1 = exitHit.x;
  if (r.Steps == 0u && r.EntryFace >= 0 && !InsideCell(c, o, d, t0, t1, p0, p1))
  {
    EndWalk(r, t0, tMax); // not an entry after all
    return;
  }
  bool clipped = t1 > tMax;
  if (clipped)
  {
    // Stop at the opaque geometry (or far plane) inside this cell.
    p1 = mix(p0, p1, (tMax - t0) / max(t1 - t0, 1e-30));
    t1 = tMax;
  }
#if HV_BLEND_MODE == HV_BLEND_ADDITIVE
  r.Blend.z = 1.0; // the ray met the mesh: an additive pixel is opaque, empty cells or not
#endif
  vec4 cubic;
  float field[8];
  if ((!SkipsEmptyCells() || CellIsVisible(cell)) && SegmentCubic(cell, c, o, d, t0, t1, p0, p1, cubic, field))
  {
#ifdef HV_SHADE
    BeginShadedSegment(c, field, o, d, t0, t1, p0, p1);
#endif
    float L = (t1 - t0) * worldLength;
#ifdef HV_TRUE_PATH
    // Compiled only where some cell is marked (a mesh without one pays nothing for it).
    TruePath path;
    path.Parts = 1;
    path.Straight = true;
    path.Cubic = cubic;
    if (HV_CELL_SCALARS == 0 && !c.Collapsed && SegmentNeedsTruePath(cell, L, r.Acc.Transmittance))
    {
      path = PlanTruePath(c, L, cubic, r.Acc.Transmittance);
      NeededTruePath = true;
    }
#ifdef HV_SHADE
    ShadedSegment whole = Shading;
#endif
    for (int k = 0; k < path.Parts && (k == 0 || r.Acc.Transmittance > MinimumTransmittance); ++k)
    {
      if (!path.Straight)
      {
        path.Cubic = TruePathPart(path, k, field, o, d, t0, t1, p0, p1, cubic);
        int parts = path.Whole && !path.Straight ? PartsNeeded(path) : 1;
        path.Whole = false;
        if (parts > 1)
        {
          // Start again with that many parts (the whole cubic is not integrated).
          path.Parts = parts;
          path.FStart = cubic.x;
          k = -1;
          continue;
        }
#ifdef HV_SHADE
        if (!path.Straight)
        {
          ShadePart(whole, float(k) / float(path.Parts), float(k + 1) / float(path.Parts));
        }
#endif
      }
      FrontTransmittance = r.Acc.Transmittance;
      BlendSegment(r, path.Cubic, L / float(path.Parts));
    }
#else
#ifdef HV_TRUE_PATH_DEFERRED
    // The variant without the true path: the ray is handed, at this segment, to the one
    // with it (vtkHexVolumeRayCastPasses::SetFirstDispatchDefinitions).
    if (HV_CELL_SCALARS == 0 && !c.Collapsed && SegmentNeedsTruePath(cell, L, r.Acc.Transmittance))
    {
      --CellSegments; // walked again by the full variant
      NeededTruePath = true;
      r.Phase = kPhaseDeferred;
      return;
    }
#endif
    // Without the true path a segment is one part, and no loop of parts: the deferral
    // below, leaving that loop from within, cost 6% of the instructions of a Blunt Fin
    // frame (quadrature, 1/512; docs/error-control.md, section 5).
#ifdef HV_ERROR_CONTROL
    FrontTransmittance = r.Acc.Transmittance;
#endif
    BlendSegment(r, cubic, L);
#ifdef HV_QUADRATURE_DEFERRED
    if (PieceNeedsRefinement)
    {
      --CellSegments; // walked again by the full variant, which refines the piece
      r.Phase = kPhaseDeferred;
      return;
    }
#endif
#endif
  }
  if (clipped || r.Acc.Transmittance <= MinimumTransmittance)
  {
    EndWalk(r, tMax, tMax);
    return;
  }
  int neighbor = NeighborWord(cell, uint(face));
  if (neighbor < 0)
  {
    EndWalk(r, t1, tMax); // left the mesh
    return;
  }
  r.Stalled = t1 <= t0 + CrossingTolerance ? r.Stalled + 1 : 0;
  r.EntryFace = neighbor & 7;
  r.EntryUV = exitHit.yz;
  r.Cell = uint(neighbor) >> 3;
  r.T0 = t1;
  ++r.Steps;
}

// Walk back from an exit crossing (LOCATE), the candidate for the cell of the origin.
void BeginLocate(inout Ray r, uint node)
{
  r.Phase = kPhaseLocate;
  r.LastNode = node;
  r.LastT = CrossingT(node);
  r.Cell = CrossingCellFace(node) >> 3;
  r.EntryFace = int(CrossingCellFace(node) & 7u);
  r.T0 = r.LastT;
  r.Steps = 0u;
}

// LOCATE: the ray starts inside the mesh, and its first crossing leaves it. One step
// back towards the cell containing the ray origin; there the walk starts, at the
// origin's parametric coordinates. A candidate fails when the walk back finds the ray
// entering the mesh after all (or no way back: a crossing that only grazed an edge of
// the mesh); a ray through an edge of the boundary can have its exit recorded on two
// faces, so the next exit within tolerance of the first is tried, then the list.
void LocateStep(inout Ray r, uint head, vec3 o, vec3 d)
{
  bool failed = r.Steps >= uint(MaxSteps);
  if (!failed)
  {
    Cell c = LoadCell(r.Cell);
    vec3 hit, hitParametric;
    int previous = NextCrossing(c, r.EntryFace, o, d, r.T0, false, kCrossingNormal, hit, hitParametric);
    failed = previous < 0;
    if (!failed && hit.x <= 0.0)
    {
      // The ray entered this cell behind the origin: the origin lies in it.
      vec3 a[8];
      TrilinearCoefficientsVec(c.X, a);
      float size = length(c.X[6] - c.X[0]) + length(c.X[7] - c.X[1]);
      vec3 origin;
      InvertTrilinear(a, o, vec3(0.5), 12, 1e-6, 1e-6 * size, origin);
      if (all(greaterThanEqual(origin, vec3(-1e-3))) && all(lessThanEqual(origin, vec3(1.0 + 1e-3))))
      {
        ForgetCrossings(r); // the entries are looked at from the start once this walk ends
        BeginWalk(r, r.Cell, -1, 0.0, clamp(origin, vec3(0.0), vec3(1.0)));
        return;
      }
      failed = true;
    }
    if (!failed)
    {
      int neighbor = NeighborWord(r.Cell, uint(previous));
      failed = neighbor < 0; // the ray enters the mesh in front of the origin
      if (!failed)
      {
        r.Cell = uint(neighbor) >> 3;
        r.EntryFace = neighbor & 7;
        r.T0 = hit.x;
        ++r.Steps;
        return;
      }
    }
  }
  // This candidate failed: the next exit at the first crossing's t, or the entries.
  uint next = CrossingAfter(head, r.LastT, r.LastNode, kBeforeAllCrossings, false);
  if (next != 0u && !CrossingEnters(next) && CrossingT(next) <= r.TFirst + CrossingTolerance)
  {
    BeginLocate(r, next);
    return;
  }
  ForgetCrossings(r);
  r.TCurrent = 0.0;
  r.Phase = kPhaseSeek;
}

// SEEK: the next entry beyond where the ray has got, in the order of the crossings,
// starts a walk; none left, and the ray is done.
void SeekStep(inout Ray r, uint head, vec3 o, vec3 d, float tMax)
{
  uint node = CrossingAfter(head, r.LastT, r.LastNode, r.TCurrent - CrossingTolerance, true);
  if (node == 0u)
  {
    r.Phase = kPhaseDone;
    return;
  }
  float t = CrossingT(node);
  r.LastNode = node;
  r.LastT = t;
  uint cell = CrossingCellFace(node) >> 3;
  int face = int(CrossingCellFace(node) & 7u);
  // (u, v) of the entry on its face: the hit closest to the recorded t.
  Face entry = LoadFace(cell, face);
  vec3 hit0, hit1;
  int nh = IntersectFace(o, d, entry, hit0, hit1);
  if (nh == 0)
  {
    return;
  }
  vec3 h = (nh == 2 && abs(hit1.x - t) < abs(hit0.x - t)) ? hit1 : hit0;
  if (h.x >= tMax)
  {
    r.Phase = kPhaseDone;
    return;
  }
  BeginWalk(r, cell, face, h.x, FaceParametric(entry, h.yz));
}

// The ray of a new pixel: where it starts.
Ray BeginRay(uint head)
{
  Ray r;
  r.Acc = EmptyPiece();
#if HV_BLEND_MODE != HV_BLEND_COMPOSITE
  r.Blend = vec3(0.0);
#endif
  ForgetCrossings(r);
  r.TCurrent = 0.0;
  r.TFirst = 0.0;
  r.Cell = 0u;
  r.EntryFace = -1;
  r.EntryUV = vec2(0.0);
  r.T0 = 0.0;
  r.P0 = vec3(0.0);
  r.Stalled = 0;
  r.Steps = 0u;
  r.Phase = CountCrossings(head) == 0 ? kPhaseDone : kPhaseSeek;
  uint first = r.Phase == kPhaseDone ? 0u : CrossingAfter(head, r.LastT, r.LastNode, kBeforeAllCrossings, false);
  if (first != 0u && !CrossingEnters(first))
  {
    // Starting inside: the first crossing leaves the mesh.
    BeginLocate(r, first);
    r.TFirst = r.LastT;
  }
  return r;
}

void main()
{
  uint ray;
  ivec2 pixel;
  if (!ResumedRay(ray, pixel))
  {
    return;
  }
  vec2 fragCoord = Viewport.xy + vec2(pixel) + 0.5;
  uint head = imageLoad(Heads, pixel).x;
  Ray r = Resuming == 0 ? BeginRay(head) : LoadRay(ray);
  vec3 o, d;
  PixelRay(fragCoord, o, d);
  float worldLength = length(ModelToWorldLinear * d);
  float tMax = DepthLimit(fragCoord, o, d);
#ifdef HV_ERROR_CONTROL
  ErrorPerLength = RayErrorPerLength(o, d, worldLength, tMax);
  ErrorPerOpacity = 0.5 * IntegrationTolerance;
#endif
  int steps = 0;
  while (steps < StepsPerDispatch && r.Phase < kPhaseDone)
  {
    if (r.Phase == kPhaseWalk)
    {
      // The walk's own loop, so that the rays of a vector walk side by side for as long
      // as they walk (a ray done with its walk waits for the others, rather than every
      // step running the seek and locate code for whichever lane needs it).
      for (; steps < StepsPerDispatch && r.Phase == kPhaseWalk; ++steps)
      {
        WalkStep(r, o, d, worldLength, tMax);
      }
    }
    else if (r.Phase == kPhaseSeek)
    {
      SeekStep(r, head, o, d, tMax);
      ++steps;
    }
    else
    {
      LocateStep(r, head, o, d);
      ++steps;
    }
  }
  bool deferred = r.Phase == kPhaseDeferred;
  if (deferred)
  {
    r.Phase = kPhaseWalk;
  }
  if (CellSegments > 0u)
  {
    atomicAdd(Counters[HV_COUNTER_CELL_SEGMENTS], CellSegments);
  }
#ifdef HV_DEFERRING
  // Of the rays' first dispatches, counted alike by both variants where there are two
  // (the mapper chooses from them whether the deferring one pays).
  if (Resuming == 0 && (CellSegments > 0u || deferred))
  {
    atomicAdd(Counters[HV_COUNTER_WALKED_RAYS], 1u);
  }
  if (Resuming == 0 && (NeededTruePath || PieceNeedsRefinement))
  {
    atomicAdd(Counters[HV_COUNTER_FULL_VARIANT_RAYS], 1u);
  }
#endif
#ifdef HV_PROFILE
  // The profile variant's sums (vtkHexVolumeNumerics.glsl), once per invocation; a
  // pixel is covered once, by its band's first dispatch.
  atomicAdd(Counters[HV_COUNTER_INTEGRATED_PIECES], ProfilePieces);
  atomicAdd(Counters[HV_COUNTER_PATCH_TESTS], ProfilePatchTests);
  atomicAdd(Counters[HV_COUNTER_TRANSFER_FUNCTION_READS], ProfileNodeReads);
  atomicAdd(Counters[HV_COUNTER_PSI_TABLE_READS], ProfilePsiReads);
  atomicAdd(Counters[HV_COUNTER_MAPPED_POINTS], ProfileMappedPoints);
  if (Resuming == 0 && head != 0u)
  {
    atomicAdd(Counters[HV_COUNTER_COVERED_PIXELS], 1u);
  }
#endif
  if (r.Phase == kPhaseDone)
  {
    FinishRay(pixel, BlendPixel(r));
  }
  else
  {
    StoreRay(ray, r);
    if (deferred)
    {
      DeferRay(ray);
    }
    else
    {
      SuspendRay(ray);
    }
  }
}
