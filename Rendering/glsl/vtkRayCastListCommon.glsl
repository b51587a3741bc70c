// Declarations shared by the ray-casting passes of HexVolume's mesh mappers
// (vtkHexVolumeRayCastPasses): the per-pixel lists of boundary crossings, the
// counters, the camera and the viewport.
//
// Per frame: the crossings of each pixel's ray with the mesh boundary, 3 words each
// (t, cell face | entering << 31, next + 1), their heads (0 = empty), and counters
// (crossings, lost rays, truncated lists, step-limit hits).
layout(std430, binding = HV_FRAGMENTS_BINDING) coherent buffer FragmentBuffer { uint Fragments[]; };
layout(std430, binding = HV_COUNTERS_BINDING) coherent buffer CounterBuffer { uint Counters[]; };
layout(r32ui, binding = 0) coherent uniform uimage2D Heads;

uniform mat4 ModelToNDC;          // centred model coordinates to NDC
uniform mat4 NDCToModel;
uniform mat3 ModelToWorldLinear;  // lengths in world units
uniform vec4 Viewport;            // lower-left x, y and size in window pixels
uniform int FragmentCapacity;
uniform int MaxSteps;

const uint kEnteringBit = 0x80000000u;
const int kMaxCrossings = 64;

// The ray of a pixel centre, in centred model coordinates: o at the near plane
// (t = 0), o + d at the far plane (t = 1).
void PixelRay(vec2 fragCoord, out vec3 o, out vec3 d)
{
  vec2 ndc = 2.0 * (fragCoord - Viewport.xy) / Viewport.zw - 1.0;
  vec4 nearPoint = NDCToModel * vec4(ndc, -1.0, 1.0);
  vec4 farPoint = NDCToModel * vec4(ndc, 1.0, 1.0);
  o = nearPoint.xyz / nearPoint.w;
  d = farPoint.xyz / farPoint.w - o;
}

ivec2 ViewportPixel(vec2 fragCoord)
{
  return ivec2(fragCoord - Viewport.xy);
}

// Boundary pass: record a crossing of the pixel's ray with the mesh boundary.
void AppendCrossing(ivec2 pixel, float t, uint cellFace, bool entering)
{
  uint index = atomicAdd(Counters[HV_COUNTER_CROSSINGS], 1u);
  if (index < uint(FragmentCapacity))
  {
    uint previous = imageAtomicExchange(Heads, pixel, index + 1u);
    Fragments[3u * index] = floatBitsToUint(t);
    Fragments[3u * index + 1u] = cellFace | (entering ? kEnteringBit : 0u);
    Fragments[3u * index + 2u] = previous;
  }
}

// Resolve pass: the pixel's crossings sorted by t (insertion sort; lists are short).
int SortedCrossings(ivec2 pixel, out float crossingT[kMaxCrossings], out uint crossingFace[kMaxCrossings])
{
  uint node = imageLoad(Heads, pixel).x;
  int n = 0;
  bool truncated = false;
  while (node != 0u)
  {
    uint i = node - 1u;
    float t = uintBitsToFloat(Fragments[3u * i]);
    uint cellFace = Fragments[3u * i + 1u];
    node = Fragments[3u * i + 2u];
    if (n == kMaxCrossings)
    {
      truncated = true;
      continue;
    }
    int j = n++;
    while (j > 0 && crossingT[j - 1] > t)
    {
      crossingT[j] = crossingT[j - 1];
      crossingFace[j] = crossingFace[j - 1];
      --j;
    }
    crossingT[j] = t;
    crossingFace[j] = cellFace;
  }
  if (truncated)
  {
    atomicAdd(Counters[HV_COUNTER_TRUNCATED_PIXELS], 1u);
  }
  return n;
}

// The crossings of a list node (1-based).
float CrossingT(uint node)
{
  return uintBitsToFloat(Fragments[3u * (node - 1u)]);
}

uint CrossingCellFace(uint node)
{
  return Fragments[3u * (node - 1u) + 1u] & ~kEnteringBit;
}

bool CrossingEnters(uint node)
{
  return (Fragments[3u * (node - 1u) + 1u] & kEnteringBit) != 0u;
}

uint CrossingNext(uint node)
{
  return Fragments[3u * (node - 1u) + 2u];
}

// A resumable resolve keeps no sorted copy of a list: it takes the crossings in the
// order of (t, node) by scanning for the one after the last it looked at. Lists are
// short (2 crossings on a convex mesh), and nothing is sorted in local arrays, which
// some drivers (llvmpipe's compute shaders) keep in slow per-lane scratch memory.
// Returns the node after (lastT, lastNode) with t >= tMin (an entry when
// `enteringOnly`), 0 if none. At most kMaxScannedCrossings nodes are looked at.
const int kMaxScannedCrossings = 4096;
const float kBeforeAllCrossings = -3.0e38;

uint CrossingAfter(uint head, float lastT, uint lastNode, float tMin, bool enteringOnly)
{
  uint best = 0u;
  float bestT = 3.0e38;
  uint node = head;
  for (int i = 0; i < kMaxScannedCrossings && node != 0u; ++i)
  {
    uint base = 3u * (node - 1u);
    float t = uintBitsToFloat(Fragments[base]);
    bool entering = (Fragments[base + 1u] & kEnteringBit) != 0u;
    bool after = t > lastT || (t == lastT && node > lastNode);
    bool before = t < bestT || (t == bestT && node < best);
    if (after && before && t >= tMin && (entering || !enteringOnly))
    {
      best = node;
      bestT = t;
    }
    node = Fragments[base + 2u];
  }
  return best;
}

// The length of a list, counted up to kMaxScannedCrossings (a longer one is counted as
// truncated).
int CountCrossings(uint head)
{
  int n = 0;
  uint node = head;
  for (; n < kMaxScannedCrossings && node != 0u; ++n)
  {
    node = CrossingNext(node);
  }
  if (node != 0u)
  {
    atomicAdd(Counters[HV_COUNTER_TRUNCATED_PIXELS], 1u);
  }
  return n;
}

uniform sampler2D DepthTexture;
uniform int UseDepthTexture;

// Ray parameter at which opaque geometry already drawn stops the ray (1: none).
float DepthLimit(vec2 fragCoord, vec3 o, vec3 d)
{
  if (UseDepthTexture == 0)
  {
    return 1.0;
  }
  float depth = texelFetch(DepthTexture, ViewportPixel(fragCoord), 0).r;
  if (!(depth < 1.0))
  {
    return 1.0;
  }
  vec2 ndc = 2.0 * (fragCoord - Viewport.xy) / Viewport.zw - 1.0;
  vec4 p = NDCToModel * vec4(ndc, 2.0 * depth - 1.0, 1.0);
  return clamp(dot(p.xyz / p.w - o, d) / dot(d, d), 0.0, 1.0);
}
