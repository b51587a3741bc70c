// Resolve pass of the tetrahedral ray caster: from each entry, walk from tetrahedron
// to tetrahedron (exit = the nearest plane the ray leaves through:
// docs/tetrahedral-path.md), integrating
// the linear scalar of each with every node it crosses.

// The resolve reads the tetrahedra and the points, not the boundary faces: their blocks
// are not declared here.
#define HV_RESOLVE_PASS
//VTK::TetrahedralRayCastCommon::Dec

uniform float MinimumTransmittance;
uniform float CrossingTolerance; // for crossings of the boundary at one t

layout(location = 0) out vec4 fragOutput0;

// One candidate of NextFace: face f with its outward plane.
void ConsiderFace(int f, vec4 plane, int entryFace, vec3 o, vec3 d, bool forward, inout int face, inout float best)
{
  if (f == entryFace)
  {
    return;
  }
  float facing;
  float t = PlaneHit(plane, o, d, facing);
  if (forward ? (facing > 0.0 && t < best) : (facing < 0.0 && t > best))
  {
    best = t;
    face = f;
  }
}

// The face the ray leaves tetrahedron T through (forward), or enters it through
// (backward), other than `entryFace`. A tetrahedron is convex: the ray leaves at the
// smallest plane parameter among the faces it leaves through (docs/tetrahedral-path.md) and enters at the
// largest among those it enters through, whatever t0 is; rounding can only put that
// before t0 (a ray grazing an edge), and the result is clamped to t0. Returns the
// face, or -1 (a ray parallel to every candidate).
int NextFace(Tetrahedron T, int entryFace, vec3 o, vec3 d, float t0, bool forward, out float best)
{
  int face = -1;
  best = forward ? 1e30 : -1e30;
  ConsiderFace(0, T.Plane[0], entryFace, o, d, forward, face, best);
  ConsiderFace(1, T.Plane[1], entryFace, o, d, forward, face, best);
  ConsiderFace(2, T.Plane[2], entryFace, o, d, forward, face, best);
  ConsiderFace(3, T.Plane[3], entryFace, o, d, forward, face, best);
  if (face >= 0)
  {
    best = forward ? max(best, t0) : min(best, t0);
  }
  return face;
}

uint CellSegments = 0u; // tetrahedra this pixel's ray crossed, summed into Counters[HV_COUNTER_CELL_SEGMENTS] once

float Traverse(uint tet, int entryFace, float t0, vec3 o, vec3 d, float worldLength, float tMax,
  inout PieceResult acc)
{
  Tetrahedron T = LoadTetrahedron(tet);
  for (int step = 0; step < MaxSteps; ++step)
  {
    ++CellSegments;
    float t1;
    int face = NextFace(T, entryFace, o, d, t0, true, t1);
    if (face < 0)
    {
      if (step > 0)
      {
        atomicAdd(Counters[HV_COUNTER_LOST_RAYS], 1u);
      }
      return t0;
    }
    bool clipped = t1 > tMax;
    t1 = min(t1, tMax);
    float sF = FieldAt(T, o + t0 * d);
    float sB = FieldAt(T, o + t1 * d);
    if (!(isnan(sF) || isnan(sB))) // NaN scalars: transparent
    {
      CompositeFrontToBack(acc, IntegrateLinearSegment(sF, sB, (t1 - t0) * worldLength));
    }
    if (clipped || acc.Transmittance <= MinimumTransmittance)
    {
      return tMax;
    }
    int neighbor = NeighborWord(tet, uint(face));
    if (neighbor < 0)
    {
      return t1;
    }
    tet = uint(neighbor) >> 2;
    entryFace = neighbor & 3;
    T = EnterTetrahedron(T, face, tet, entryFace);
    t0 = t1;
  }
  atomicAdd(Counters[HV_COUNTER_STEP_LIMIT_HITS], 1u);
  return t0;
}

// The ray starts inside the mesh: walk back from its first crossing to the
// tetrahedron containing the origin.
bool LocateOrigin(uint tet, int face, float t, vec3 o, vec3 d, out uint originTet)
{
  Tetrahedron T = LoadTetrahedron(tet);
  for (int step = 0; step < MaxSteps; ++step)
  {
    float previousT;
    int previous = NextFace(T, face, o, d, t, false, previousT);
    if (previous < 0)
    {
      return false;
    }
    if (previousT <= 0.0)
    {
      originTet = tet;
      return true;
    }
    int neighbor = NeighborWord(tet, uint(previous));
    if (neighbor < 0)
    {
      return false;
    }
    tet = uint(neighbor) >> 2;
    face = neighbor & 3;
    T = EnterTetrahedron(T, previous, tet, face);
    t = previousT;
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
  for (int k = 0; k < n && (crossingFace[k] & kEnteringBit) == 0u &&
       crossingT[k] <= crossingT[0] + CrossingTolerance; ++k)
  {
    uint tet;
    if (LocateOrigin(crossingFace[k] >> 2, int(crossingFace[k] & 3u), crossingT[k], o, d, tet))
    {
      tCurrent = Traverse(tet, -1, 0.0, o, d, worldLength, tMax, acc);
      break;
    }
  }
  for (int k = 0; k < n && tCurrent < tMax && acc.Transmittance > MinimumTransmittance; ++k)
  {
    uint cellFace = crossingFace[k];
    if ((cellFace & kEnteringBit) == 0u || crossingT[k] < tCurrent - CrossingTolerance)
    {
      continue;
    }
    cellFace &= ~kEnteringBit;
    if (crossingT[k] >= tMax)
    {
      break;
    }
    tCurrent = Traverse(cellFace >> 2, int(cellFace & 3u), crossingT[k], o, d, worldLength, tMax, acc);
  }
  atomicAdd(Counters[HV_COUNTER_CELL_SEGMENTS], CellSegments);
  fragOutput0 = vec4(acc.Color, 1.0 - acc.Transmittance);
}
