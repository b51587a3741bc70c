// Resolve pass: per pixel, sort the boundary crossings, then for every entry into the
// mesh walk the ray from cell to cell through the face adjacency (exit = nearest
// bilinear-patch hit beyond the entry), integrating each cell segment, until the ray
// leaves the mesh; the next entry beyond that point continues it (non-convex meshes).
// A ray whose first crossing leaves the mesh starts inside it (camera or near plane
// inside): its first cell is found by walking back from that crossing.

//VTK::HexahedralRayCastCommon::Dec

uniform float MinimumTransmittance;
uniform float CrossingTolerance;

layout(location = 0) out vec4 fragOutput0;


// The scalar field of a cell along the ray from t0 (parametric p0) to t1 (p1), as a
// cubic in lambda = (t - t0) / (t1 - t0): along the straight parametric segment, or in
// a collapsed cell through samples at lambda = 1/3, 2/3 mapped back to the cell.
bool SegmentCubic(uint cell, Cell c, vec3 o, vec3 d, float t0, float t1, vec3 p0, vec3 p1, out vec4 cubic)
{
  if (CellScalars != 0)
  {
    float s = Scalars[cell];
    cubic = vec4(s, 0.0, 0.0, 0.0);
    return !(isnan(s) || isinf(s));
  }
  float f[8];
  bool finite = true;
  for (int k = 0; k < 8; ++k)
  {
    f[k] = Scalars[c.Ids[k]];
    finite = finite && !(isnan(f[k]) || isinf(f[k]));
  }
  float a[8];
  TrilinearCoefficients(f, a);
  cubic = CubicAlongSegment(a, p0, p1 - p0);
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
  return finite;
}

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
// and takes no fallback. Returns the face, or -1.
// The running choice of NextCrossing: the best crossing so far and the fallback.
struct CrossingChoice
{
  vec3 Best; // (t, u, v)
  int BestIndex;
  vec3 BestParametric; // the hit in the cell's parametric coordinates
  vec3 Fallback;
  int FallbackIndex;
  vec3 FallbackParametric;
};

void ConsiderHit(inout CrossingChoice choice, vec3 h, int f, Face face, float outward, float slack, int entryFace,
  vec3 d, float t0, bool forward, float fallbackWindow)
{
  float facing = dot(d, BilinearPatchNormal(face.Q[0], face.Q[1], face.Q[2], face.Q[3], h.y, h.z)) * outward;
  if (!(forward ? facing >= 0.0 : facing <= 0.0))
  {
    return;
  }
  bool candidate =
    forward ? (h.x >= t0 - slack && h.x < choice.Best.x) : (h.x <= t0 + slack && h.x > choice.Best.x);
  if (candidate)
  {
    choice.Best = h;
    choice.BestIndex = f;
    choice.BestParametric = FaceParametric(face, h.yz);
  }
  else if (f != entryFace && (forward ? h.x > choice.Fallback.x : h.x < choice.Fallback.x) &&
    abs(h.x - t0) <= fallbackWindow)
  {
    choice.Fallback = h;
    choice.FallbackIndex = f;
    choice.FallbackParametric = FaceParametric(face, h.yz);
  }
}

// One face of NextCrossing; called with a constant `f` for each face, so that the
// face's corners are registers (see CellFace).
void ConsiderFace(inout CrossingChoice choice, Cell c, int f, int entryFace, vec3 o, vec3 d, float t0,
  bool forward, bool strict, float fallbackWindow)
{
  Face face = CellFace(c, f);
  vec3 hit0, hit1;
  int n = IntersectFace(o, d, face, hit0, hit1);
  float outward = (face.Reversed ? -1.0 : 1.0) * c.Orientation;
  float slack = (f == entryFace || strict) ? -CrossingTolerance : CrossingTolerance;
  if (n > 0)
  {
    ConsiderHit(choice, hit0, f, face, outward, slack, entryFace, d, t0, forward, fallbackWindow);
  }
  if (n > 1)
  {
    ConsiderHit(choice, hit1, f, face, outward, slack, entryFace, d, t0, forward, fallbackWindow);
  }
}

int NextCrossing(Cell c, int entryFace, vec3 o, vec3 d, float t0, bool forward, bool strict, out vec3 best,
  out vec3 bestParametric)
{
  float extent = (length(c.X[6] - c.X[0]) + length(c.X[7] - c.X[1])) / max(length(d), 1e-30);
  float fallbackWindow = strict ? -1.0 : min(1e3 * CrossingTolerance, max(1e-2 * extent, 16.0 * CrossingTolerance));
  CrossingChoice choice;
  choice.BestIndex = -1;
  choice.FallbackIndex = -1;
  choice.Fallback = vec3(forward ? -1e30 : 1e30, 0.0, 0.0);
  choice.Best = vec3(forward ? 1e30 : -1e30, 0.0, 0.0);
  ConsiderFace(choice, c, 0, entryFace, o, d, t0, forward, strict, fallbackWindow);
  ConsiderFace(choice, c, 1, entryFace, o, d, t0, forward, strict, fallbackWindow);
  ConsiderFace(choice, c, 2, entryFace, o, d, t0, forward, strict, fallbackWindow);
  ConsiderFace(choice, c, 3, entryFace, o, d, t0, forward, strict, fallbackWindow);
  ConsiderFace(choice, c, 4, entryFace, o, d, t0, forward, strict, fallbackWindow);
  ConsiderFace(choice, c, 5, entryFace, o, d, t0, forward, strict, fallbackWindow);
  best = choice.Best;
  bestParametric = choice.BestParametric;
  int bestIndex = choice.BestIndex;
  if (bestIndex < 0 && choice.FallbackIndex >= 0)
  {
    best = choice.Fallback;
    bestIndex = choice.FallbackIndex;
    bestParametric = choice.FallbackParametric;
  }
  if (bestIndex >= 0)
  {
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

// Walk and integrate from (cell, entryFace, t0, p0) until the ray leaves the mesh,
// reaches tMax or becomes opaque. Returns the ray parameter where it stopped.
const int kMaxStalledSteps = 64;
uint CellSegments = 0u; // cells this pixel's ray crossed, summed into Counters[HV_COUNTER_CELL_SEGMENTS] once

float Traverse(uint cell, int entryFace, float t0, vec3 p0, vec3 o, vec3 d, float worldLength,
  float tMax, inout PieceResult acc)
{
  // Steps that made no progress in t in a row: a ray through an edge shared by several
  // cells can be handed round the edge at one t; after a few such steps only crossings
  // beyond t0 count, which one cell round the edge (the one the ray enters) has.
  int stalled = 0;
  vec2 entryUV = vec2(0.0); // where the walk entered the current cell, on entryFace
  for (int step = 0; step < MaxSteps; ++step)
  {
    ++CellSegments;
    Cell c = LoadCell(cell);
    if (step > 0)
    {
      // The shared face in canonical order gives the same (u, v) from both sides. A
      // triangle's canonical order can differ between its two cells
      // (docs/hexahedral-ray-casting.md, section 3): there the entry is found again on
      // this cell's own parametrisation of the face, at the hit nearest t0.
      Face entry = CellFace(c, entryFace);
      vec2 uv = entryUV;
      if (c.Collapsed && FaceHasRepeatedCorner(c, entryFace))
      {
        vec3 hit0, hit1;
        int hits = IntersectFace(o, d, entry, hit0, hit1);
        if (hits > 0)
        {
          uv = hits > 1 && abs(hit1.x - t0) < abs(hit0.x - t0) ? hit1.yz : hit0.yz;
        }
      }
      p0 = FaceParametric(entry, uv);
    }
    vec3 exitHit, p1;
    int face = -1;
    if (stalled > kMaxStalledSteps)
    {
      // Handed round an edge or a vertex without end: give this walk up (counted as
      // lost) rather than spend MaxSteps on it; the next entry continues the ray.
      atomicAdd(Counters[HV_COUNTER_LOST_RAYS], 1u);
      return t0;
    }
    if (stalled > 4)
    {
      face = NextCrossing(c, entryFace, o, d, t0, true, true, exitHit, p1);
    }
    if (face < 0)
    {
      face = NextCrossing(c, entryFace, o, d, t0, true, false, exitHit, p1);
    }
    if (face < 0)
    {
      // No way out. Right at a boundary entry this is an entry the exact test
      // accepted within its slack on the wrong side of an edge; the face on the right
      // side has its own entry at the same t, tried next. Further in, the ray is lost.
      if (step > 0)
      {
        atomicAdd(Counters[HV_COUNTER_LOST_RAYS], 1u);
      }
      return t0;
    }
    float t1 = exitHit.x;
    if (step == 0 && entryFace >= 0 && !InsideCell(c, o, d, t0, t1, p0, p1))
    {
      return t0; // not an entry after all
    }
    bool clipped = t1 > tMax;
    if (clipped)
    {
      // Stop at the opaque geometry (or far plane) inside this cell.
      p1 = mix(p0, p1, (tMax - t0) / max(t1 - t0, 1e-30));
      t1 = tMax;
    }
    vec4 cubic;
    if (SegmentCubic(cell, c, o, d, t0, t1, p0, p1, cubic))
    {
      CompositeFrontToBack(acc, IntegrateSegment(cubic, (t1 - t0) * worldLength));
    }
    if (clipped || acc.Transmittance <= MinimumTransmittance)
    {
      return tMax;
    }
    int neighbor = Neighbors[6u * cell + uint(face)];
    if (neighbor < 0)
    {
      return t1; // left the mesh
    }
    entryFace = neighbor & 7;
    entryUV = exitHit.yz;
    stalled = t1 <= t0 + CrossingTolerance ? stalled + 1 : 0;
    cell = uint(neighbor) >> 3;
    t0 = t1;
  }
  atomicAdd(Counters[HV_COUNTER_STEP_LIMIT_HITS], 1u);
  return t0;
}

// The ray starts inside the mesh: its first crossing (t, cell, face) leaves it. Walk
// backwards to the cell containing the ray origin, and find the origin's parametric
// coordinates there. False when the walk finds the ray entering the mesh after all
// (or finds no way back: a crossing that only grazed an edge of the mesh).
bool LocateOrigin(uint cell, int face, float t, vec3 o, vec3 d, out uint originCell, out vec3 origin)
{
  for (int step = 0; step < MaxSteps; ++step)
  {
    Cell c = LoadCell(cell);
    vec3 hit, hitParametric;
    int previous = NextCrossing(c, face, o, d, t, false, false, hit, hitParametric);
    if (previous < 0)
    {
      return false;
    }
    if (hit.x <= 0.0)
    {
      // The ray entered this cell behind the origin: the origin lies in it.
      vec3 a[8];
      TrilinearCoefficientsVec(c.X, a);
      float size = length(c.X[6] - c.X[0]) + length(c.X[7] - c.X[1]);
      originCell = cell;
      InvertTrilinear(a, o, vec3(0.5), 12, 1e-6, 1e-6 * size, origin);
      bool inside = all(greaterThanEqual(origin, vec3(-1e-3))) && all(lessThanEqual(origin, vec3(1.0 + 1e-3)));
      origin = clamp(origin, vec3(0.0), vec3(1.0));
      return inside;
    }
    int neighbor = Neighbors[6u * cell + uint(previous)];
    if (neighbor < 0)
    {
      return false; // the ray enters the mesh in front of the origin
    }
    cell = uint(neighbor) >> 3;
    face = neighbor & 7;
    t = hit.x;
  }
  return false;
}

void main()
{
  ivec2 pixel = ViewportPixel(gl_FragCoord.xy);
  float crossingT[kMaxCrossings];
  uint crossingFace[kMaxCrossings];
  int n = SortedCrossings(pixel, crossingT, crossingFace);
  if (n == 0)
  {
    discard;
  }
  vec3 o, d;
  PixelRay(gl_FragCoord.xy, o, d);
  float worldLength = length(ModelToWorldLinear * d);
  float tMax = DepthLimit(gl_FragCoord.xy, o, d);

  PieceResult acc = EmptyPiece();
  float tCurrent = 0.0;
  // Starting inside: the first crossing leaves the mesh. A ray through an edge of the
  // boundary can have that exit recorded on two faces; the walk back works from the
  // face it really crosses.
  for (int k = 0; k < n && (crossingFace[k] & kEnteringBit) == 0u &&
       crossingT[k] <= crossingT[0] + CrossingTolerance; ++k)
  {
    uint cellFace = crossingFace[k];
    uint cell;
    vec3 origin;
    if (LocateOrigin(cellFace >> 3, int(cellFace & 7u), crossingT[k], o, d, cell, origin))
    {
      tCurrent = Traverse(cell, -1, 0.0, origin, o, d, worldLength, tMax, acc);
      break;
    }
  }
  for (int k = 0; k < n && tCurrent < tMax && acc.Transmittance > MinimumTransmittance; ++k)
  {
    uint cellFace = crossingFace[k];
    if ((cellFace & kEnteringBit) == 0u || crossingT[k] < tCurrent - CrossingTolerance)
    {
      continue; // a crossing out of the mesh, or one already passed
    }
    cellFace &= ~kEnteringBit;
    uint cell = cellFace >> 3;
    int face = int(cellFace & 7u);
    // (u, v) of the entry on its face: the hit closest to the recorded t.
    Face entry = CellFace(LoadCell(cell), face);
    vec3 hits[2];
    int nh = IntersectFace(o, d, entry, hits[0], hits[1]);
    if (nh == 0)
    {
      continue;
    }
    vec3 h = (nh == 2 && abs(hits[1].x - crossingT[k]) < abs(hits[0].x - crossingT[k])) ? hits[1] : hits[0];
    if (h.x >= tMax)
    {
      break;
    }
    tCurrent = Traverse(cell, face, h.x, FaceParametric(entry, h.yz), o, d, worldLength, tMax, acc);
  }
  atomicAdd(Counters[HV_COUNTER_CELL_SEGMENTS], CellSegments);
  fragOutput0 = vec4(acc.Color, 1.0 - acc.Transmittance);
}
