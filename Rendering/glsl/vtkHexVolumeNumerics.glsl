// Ray-segment numerics of HexVolume, in GLSL: the twin of vtkHexVolumeNumerics.h.
// Same functions, same names, same steps in the same order (the C++ templates are
// run in float by the tests to stand in for this file). Included into the shaders
// at //VTK::HexVolumeNumerics::Dec. Needs, declared by the including shader:
//   TFNodes (SSBO: per node s, tau, r, g, b), NumberOfNodes, PsiTable (SSBO), PsiTableSize;
//   or, where it reads them otherwise, HV_TF_FLOAT(k) and HV_PSI_ENTRY(k) for their k-th floats.
// Compiled features, #defined by the mapper (vtkHexahedralRayCastMapper): the
// integration method HV_INTEGRATION_METHOD (HV_QUADRATURE or HV_ADAPTIVE_LINEAR) and
// the Gauss-Legendre rule HV_QUADRATURE_ORDER, HV_QUADRATURE_NODES and
// HV_QUADRATURE_WEIGHTS (comma-separated, from the C++ table). A shader that
// integrates no cubic piece gets the one-point rule (and its error factor, 1/12).
#ifndef HV_TF_FLOAT
#define HV_TF_FLOAT(k) TFNodes[k]
#define HV_PSI_ENTRY(k) PsiTable[k]
#endif
#ifndef HV_QUADRATURE_ORDER
#define HV_QUADRATURE_ORDER 1
#define HV_QUADRATURE_NODES 0.0
#define HV_QUADRATURE_WEIGHTS 2.0
#define HV_QUADRATURE_ERROR_FACTOR 0.0833333333
#endif
#ifndef HV_INTEGRATION_METHOD
#define HV_QUADRATURE 0
#define HV_ADAPTIVE_LINEAR 1
#define HV_INTEGRATION_METHOD HV_ADAPTIVE_LINEAR
#endif
#ifdef HV_PROFILE
// The profile variant's counts of this invocation (vtkMeshRayCastMapper::SetProfile):
// plain sums, which the including shader adds into Counters once at its end (an atomic
// per piece would cost more than the piece). Not compiled otherwise.
uint ProfilePieces = 0u;       // (sub-)pieces integrated: rule applications, pre-integrations
uint ProfilePatchTests = 0u;   // ray/patch tests, counted by the including shader
uint ProfileNodeReads = 0u;    // floats read from TFNodes
uint ProfilePsiReads = 0u;     // floats read from PsiTable
uint ProfileMappedPoints = 0u; // ray points mapped back into curved cells, counted by the including shader
#endif
// The blend mode (vtkVolumeMapper's values; docs/blend-modes.md): a shader that does
// not define it composites.
#ifndef HV_BLEND_MODE
#define HV_BLEND_COMPOSITE 0
#define HV_BLEND_MAXIMUM 1
#define HV_BLEND_MINIMUM 2
#define HV_BLEND_AVERAGE 3
#define HV_BLEND_ADDITIVE 4
#define HV_BLEND_ISOSURFACE 5
#define HV_BLEND_MODE HV_BLEND_COMPOSITE
#endif
#ifndef HV_ESTIMATE_ORDER
#define HV_ESTIMATE_ORDER 1
#define HV_ESTIMATE_NODES 0.0
#define HV_ESTIMATE_WEIGHTS 2.0
#endif
const float QuadratureNodes[HV_QUADRATURE_ORDER] = float[HV_QUADRATURE_ORDER](HV_QUADRATURE_NODES);
const float QuadratureWeights[HV_QUADRATURE_ORDER] = float[HV_QUADRATURE_ORDER](HV_QUADRATURE_WEIGHTS);
// Error control's estimate: the rule of half the order (HV_ESTIMATE_ORDER points).
const float EstimateNodes[HV_ESTIMATE_ORDER] = float[HV_ESTIMATE_ORDER](HV_ESTIMATE_NODES);
const float EstimateWeights[HV_ESTIMATE_ORDER] = float[HV_ESTIMATE_ORDER](HV_ESTIMATE_WEIGHTS);

const int kCornerParametric[24] = int[24](0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
  0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1);
// vtkHexahedron's faces: r=0, r=1, s=0, s=1, t=0, t=1 (outward for positive cells).
const int kHexFaces[24] = int[24](0, 4, 7, 3, 1, 2, 6, 5, 0, 1, 5, 4, 3, 7, 6, 2,
  0, 3, 2, 1, 4, 5, 6, 7);

vec3 CornerParametric(int corner)
{
  return vec3(float(kCornerParametric[3 * corner]), float(kCornerParametric[3 * corner + 1]),
    float(kCornerParametric[3 * corner + 2]));
}

//------------------------------------------------------------------------------
// Trilinear interpolation
//------------------------------------------------------------------------------
void TrilinearCoefficients(float f[8], out float a[8])
{
  a[0] = f[0];
  a[1] = f[1] - f[0];
  a[2] = f[3] - f[0];
  a[3] = f[4] - f[0];
  a[4] = f[2] - f[1] - f[3] + f[0];
  a[5] = f[5] - f[1] - f[4] + f[0];
  a[6] = f[7] - f[3] - f[4] + f[0];
  a[7] = f[6] - f[2] - f[5] - f[7] + f[1] + f[3] + f[4] - f[0];
}

void TrilinearCoefficientsVec(vec3 f[8], out vec3 a[8])
{
  a[0] = f[0];
  a[1] = f[1] - f[0];
  a[2] = f[3] - f[0];
  a[3] = f[4] - f[0];
  a[4] = f[2] - f[1] - f[3] + f[0];
  a[5] = f[5] - f[1] - f[4] + f[0];
  a[6] = f[7] - f[3] - f[4] + f[0];
  a[7] = f[6] - f[2] - f[5] - f[7] + f[1] + f[3] + f[4] - f[0];
}

float EvaluateTrilinear(float a[8], vec3 p)
{
  return a[0] + a[1] * p.x + a[2] * p.y + a[3] * p.z + a[4] * (p.x * p.y) + a[5] * (p.x * p.z) +
    a[6] * (p.y * p.z) + a[7] * (p.x * p.y * p.z);
}

vec3 EvaluateTrilinearVec(vec3 a[8], vec3 p)
{
  return a[0] + a[1] * p.x + a[2] * p.y + a[3] * p.z + a[4] * (p.x * p.y) + a[5] * (p.x * p.z) +
    a[6] * (p.y * p.z) + a[7] * (p.x * p.y * p.z);
}

mat3 TrilinearJacobian(vec3 a[8], vec3 p)
{
  return mat3(a[1] + a[4] * p.y + a[5] * p.z + a[7] * (p.y * p.z),
    a[2] + a[4] * p.x + a[6] * p.z + a[7] * (p.x * p.z),
    a[3] + a[5] * p.x + a[6] * p.y + a[7] * (p.x * p.y));
}

bool InvertTrilinear(vec3 a[8], vec3 x, vec3 guess, int maxIterations, float tolerance,
  float residualTolerance, out vec3 p)
{
  p = guess;
  for (int it = 0; it < maxIterations; ++it)
  {
    vec3 residual = EvaluateTrilinearVec(a, p) - x;
    if (length(residual) <= residualTolerance)
    {
      return true;
    }
    mat3 jacobian = TrilinearJacobian(a, p);
    float det = determinant(jacobian);
    if (!(abs(det) > 0.0) || isinf(det) || isnan(det))
    {
      return false;
    }
    vec3 step = inverse(jacobian) * residual;
    p -= step;
    if (max(abs(step.x), max(abs(step.y), abs(step.z))) <= tolerance)
    {
      return true;
    }
  }
  return length(EvaluateTrilinearVec(a, p) - x) <= residualTolerance;
}

//------------------------------------------------------------------------------
// The cubic along a segment (c.x = c0 ... c.w = c3)
//------------------------------------------------------------------------------
vec4 CubicAlongSegment(float a[8], vec3 p0, vec3 dp)
{
  float r = p0.x, s = p0.y, t = p0.z;
  float dr = dp.x, ds = dp.y, dt = dp.z;
  vec4 c;
  c.x = EvaluateTrilinear(a, p0);
  c.y = a[1] * dr + a[2] * ds + a[3] * dt + a[4] * (r * ds + s * dr) + a[5] * (r * dt + t * dr) +
    a[6] * (s * dt + t * ds) + a[7] * (dr * s * t + r * ds * t + r * s * dt);
  c.z = a[4] * (dr * ds) + a[5] * (dr * dt) + a[6] * (ds * dt) +
    a[7] * (r * ds * dt + dr * s * dt + dr * ds * t);
  c.w = a[7] * (dr * ds * dt);
  return c;
}

// The cubic through f[k] at lambda = k / 3 (segments through collapsed cells).
vec4 CubicThroughSamples(float f[4])
{
  vec4 c;
  c.x = f[0];
  c.y = 0.5 * (-11.0 * f[0] + 18.0 * f[1] - 9.0 * f[2] + 2.0 * f[3]);
  c.z = 4.5 * (2.0 * f[0] - 5.0 * f[1] + 4.0 * f[2] - f[3]);
  c.w = 4.5 * (-f[0] + 3.0 * f[1] - 3.0 * f[2] + f[3]);
  return c;
}

float EvaluateCubic(vec4 c, float lambda)
{
  return ((c.w * lambda + c.z) * lambda + c.y) * lambda + c.x;
}

float EvaluateCubicDerivative(vec4 c, float lambda)
{
  return (3.0 * c.w * lambda + 2.0 * c.z) * lambda + c.y;
}

vec4 ShiftCubic(vec4 c, float lambda0)
{
  return vec4(EvaluateCubic(c, lambda0), EvaluateCubicDerivative(c, lambda0),
    c.z + 3.0 * c.w * lambda0, c.w);
}

int SolveQuadratic(float A, float B, float C, out vec2 roots)
{
  roots = vec2(0.0);
  if (A == 0.0)
  {
    if (B == 0.0)
    {
      return 0;
    }
    roots.x = -C / B;
    return 1;
  }
  float disc = B * B - 4.0 * A * C;
  if (disc < 0.0)
  {
    return 0;
  }
  float sq = sqrt(disc);
  float q = -0.5 * (B + (B >= 0.0 ? sq : -sq));
  if (q == 0.0)
  {
    roots.x = 0.0;
    return 1;
  }
  float x0 = q / A;
  float x1 = C / q;
  roots = vec2(min(x0, x1), max(x0, x1));
  return x0 == x1 ? 1 : 2;
}

// The C++ loop over the roots unrolled (no dynamic index into a vector).
int CubicCriticalPoints(vec4 c, out vec2 critical)
{
  vec2 roots;
  int n = SolveQuadratic(3.0 * c.w, 2.0 * c.z, c.y, roots);
  int count = 0;
  critical = vec2(0.0);
  if (n > 0 && roots.x > 0.0 && roots.x < 1.0)
  {
    critical.x = roots.x;
    count = 1;
  }
  if (n > 1 && roots.y > 0.0 && roots.y < 1.0 && (count == 0 || roots.y > critical.x))
  {
    if (count == 0)
    {
      critical.x = roots.y;
    }
    else
    {
      critical.y = roots.y;
    }
    ++count;
  }
  return count;
}

// Bracketed Newton with the fixed bound of CrossingIterations<float>() = 26, stopped
// once a Newton step is below the resolution of x (CrossingResolution<float>()).
const float kCrossingResolution = 2.0 * 1.1920929e-7;
float FindCubicCrossing(vec4 c, float lo, float hi, float fLo, float fHi, float value)
{
  bool increasing = fHi > fLo;
  float x = lo + (hi - lo) * ((value - fLo) / (fHi - fLo));
  x = min(max(x, lo), hi);
  for (int it = 0; it < 26; ++it)
  {
    float g = EvaluateCubic(c, x) - value;
    if (g == 0.0)
    {
      return x;
    }
    if ((g < 0.0) == increasing)
    {
      lo = x;
    }
    else
    {
      hi = x;
    }
    float mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi))
    {
      break;
    }
    float slope = EvaluateCubicDerivative(c, x);
    float newton = slope != 0.0 ? x - g / slope : mid;
    if (abs(newton - x) <= kCrossingResolution * abs(x))
    {
      return min(max(newton, lo), hi);
    }
    x = (newton > lo && newton < hi) ? newton : mid;
  }
  return x;
}

//------------------------------------------------------------------------------
// Transfer function: node i is TFNodes[5 i .. 5 i + 4] = (s, tau, r, g, b)
//------------------------------------------------------------------------------
float NodeScalar(int i)
{
#ifdef HV_PROFILE
  ProfileNodeReads += 1u;
#endif
  return HV_TF_FLOAT(5 * i);
}

int IntervalStartingAt(float s, bool increasing)
{
  // upper_bound (increasing) or lower_bound: first node > s (>= s), minus one.
  int lo = 0;
  int hi = NumberOfNodes;
  while (lo < hi)
  {
    int mid = (lo + hi) / 2;
    bool before = increasing ? (NodeScalar(mid) <= s) : (NodeScalar(mid) < s);
    if (before)
    {
      lo = mid + 1;
    }
    else
    {
      hi = mid;
    }
  }
  return lo - 1;
}

struct IntervalLinear
{
  float ScalarBase;
  vec3 KappaBase;
  vec3 KappaSlope;
  float TauBase;
  float TauSlope;
};

float IntervalTau(IntervalLinear f, float s)
{
  return f.TauBase + f.TauSlope * (s - f.ScalarBase);
}

vec3 IntervalKappa(IntervalLinear f, float s)
{
  return f.KappaBase + f.KappaSlope * (s - f.ScalarBase);
}

struct TransferFunctionNode
{
  float Scalar;
  float Tau;
  vec3 Kappa;
};

TransferFunctionNode LoadNode(int i)
{
#ifdef HV_PROFILE
  ProfileNodeReads += 5u;
#endif
  TransferFunctionNode node;
  node.Scalar = HV_TF_FLOAT(5 * i);
  node.Tau = HV_TF_FLOAT(5 * i + 1);
  node.Kappa = vec3(HV_TF_FLOAT(5 * i + 2), HV_TF_FLOAT(5 * i + 3), HV_TF_FLOAT(5 * i + 4));
  return node;
}

IntervalLinear IntervalBetween(TransferFunctionNode lower, TransferFunctionNode upper, bool interior)
{
  IntervalLinear f;
  f.ScalarBase = lower.Scalar;
  f.TauBase = lower.Tau;
  f.KappaBase = lower.Kappa;
  f.KappaSlope = vec3(0.0);
  f.TauSlope = 0.0;
  if (interior)
  {
    float ds = upper.Scalar - lower.Scalar;
    if (ds > 0.0)
    {
      f.KappaSlope = (upper.Kappa - f.KappaBase) / ds;
      f.TauSlope = (upper.Tau - f.TauBase) / ds;
    }
  }
  return f;
}

IntervalLinear IntervalFunctions(int k)
{
  int n = NumberOfNodes;
  if (n == 0)
  {
    TransferFunctionNode none;
    none.Scalar = 0.0;
    none.Tau = 0.0;
    none.Kappa = vec3(0.0);
    return IntervalBetween(none, none, false);
  }
  int i0 = min(max(k, 0), n - 1);
  bool interior = k >= 0 && k < n - 1;
  TransferFunctionNode lower = LoadNode(i0);
  return IntervalBetween(lower, interior ? LoadNode(k + 1) : lower, interior);
}

// The interval K in [-1, NumberOfNodes - 1] that a piece walk is in, with its two nodes
// loaded (Lower = node max(K, 0), Upper = node min(K + 1, NumberOfNodes - 1)), so that a
// step to the next interval loads one node, not two.
struct IntervalCursor
{
  int K;
  TransferFunctionNode Lower;
  TransferFunctionNode Upper;
};

IntervalCursor CursorAt(int k)
{
  IntervalCursor cursor;
  cursor.K = k;
  cursor.Lower.Scalar = 0.0;
  cursor.Lower.Tau = 0.0;
  cursor.Lower.Kappa = vec3(0.0);
  cursor.Upper = cursor.Lower;
  if (NumberOfNodes > 0)
  {
    cursor.Lower = LoadNode(max(k, 0));
    cursor.Upper = LoadNode(min(k + 1, NumberOfNodes - 1));
  }
  return cursor;
}

// Whether IntervalStartingAt(s, increasing) is the cursor's interval.
bool CursorStartsAt(IntervalCursor cursor, float s, bool increasing)
{
  bool lowerOk = cursor.K < 0 || (increasing ? cursor.Lower.Scalar <= s : cursor.Lower.Scalar < s);
  bool upperOk = cursor.K + 1 >= NumberOfNodes || (increasing ? s < cursor.Upper.Scalar : s <= cursor.Upper.Scalar);
  return lowerOk && upperOk;
}

IntervalLinear CursorInterval(IntervalCursor cursor)
{
  return IntervalBetween(cursor.Lower, cursor.Upper, cursor.K >= 0 && cursor.K < NumberOfNodes - 1);
}

void StepCursor(inout IntervalCursor cursor, bool increasing)
{
  if (increasing)
  {
    cursor.K += 1;
    cursor.Lower = cursor.Upper;
  }
  else
  {
    cursor.K -= 1;
    cursor.Upper = cursor.Lower;
  }
  TransferFunctionNode next = LoadNode(increasing ? min(cursor.K + 1, NumberOfNodes - 1) : max(cursor.K, 0));
  if (increasing)
  {
    cursor.Upper = next;
  }
  else
  {
    cursor.Lower = next;
  }
}

//------------------------------------------------------------------------------
// Shading (vtkVolumeProperty::ShadeOn; docs/blend-modes.md): VTK's volume lighting
//------------------------------------------------------------------------------
#ifdef HV_SHADE
const int kMaxLights = 8;
uniform vec4 Material; // the property's ambient, diffuse, specular, specular power
uniform int TwoSidedLighting;
uniform int Headlight; // one light, a headlight: VTK's default lighting
uniform int NumberOfLights;
uniform vec3 LightDirection[kMaxLights]; // world; the way the light travels
uniform vec3 LightPosition[kMaxLights];
uniform vec3 LightAmbient[kMaxLights];   // colours times intensity
uniform vec3 LightDiffuse[kMaxLights];
uniform vec3 LightSpecular[kMaxLights];
uniform vec3 LightAttenuation[kMaxLights];
uniform float LightConeAngle[kMaxLights];
uniform float LightExponent[kMaxLights];
uniform int LightPositional[kMaxLights];
uniform mat3 WorldNormalMatrix; // inverse transpose of ModelToWorldLinear
uniform mat4 ModelToWorld;      // centred model coordinates to world

vec3 TrilinearGradient(float a[8], vec3 p)
{
  return vec3(a[1] + a[4] * p.y + a[5] * p.z + a[7] * p.y * p.z, a[2] + a[4] * p.x + a[6] * p.z + a[7] * p.x * p.z,
    a[3] + a[5] * p.x + a[6] * p.y + a[7] * p.x * p.y);
}

// ShadeColor of the C++ (the lighting model of vtkGPUVolumeRayCastMapper).
vec3 ShadeColor(vec3 kappa, vec3 normal, vec3 ray, vec3 position)
{
  if (Headlight != 0)
  {
    float nDotL = dot(normal, -ray);
    vec3 r = normalize(2.0 * nDotL * normal + ray);
    float vDotR = dot(r, -ray);
    if (nDotL < 0.0 && TwoSidedLighting != 0)
    {
      nDotL = -nDotL;
    }
    vec3 color = Material.x * kappa;
    if (nDotL > 0.0)
    {
      color += nDotL * Material.y * LightDiffuse[0] * kappa;
      color += pow(max(vDotR, 0.0), Material.w) * Material.z * LightSpecular[0];
    }
    return color;
  }
  vec3 ambient = vec3(0.0);
  vec3 diffuse = vec3(0.0);
  vec3 specular = vec3(0.0);
  for (int i = 0; i < NumberOfLights; ++i)
  {
    float attenuation = 1.0;
    vec3 toward = LightDirection[i];
    bool positional = LightPositional[i] != 0;
    if (positional)
    {
      vec3 fromLight = position - LightPosition[i];
      float distance = length(fromLight);
      toward = distance > 0.0 ? fromLight / distance : LightDirection[i];
      vec3 k = LightAttenuation[i];
      attenuation = 1.0 / (k.x + k.y * distance + k.z * distance * distance);
      if (LightConeAngle[i] <= 90.0)
      {
        float coneDot = dot(toward, LightDirection[i]);
        attenuation = coneDot >= cos(radians(LightConeAngle[i])) ? attenuation * pow(coneDot, LightExponent[i]) : 0.0;
      }
    }
    float nDotL = dot(normal, toward);
    if (nDotL < 0.0 && TwoSidedLighting != 0)
    {
      nDotL = -nDotL;
    }
    if (nDotL > 0.0)
    {
      diffuse += max(0.0, attenuation * nDotL) * LightDiffuse[i];
      vec3 r = normalize(2.0 * nDotL * normal - toward);
      float rDotV = dot(ray, r);
      if (rDotV < 0.0 && TwoSidedLighting != 0 && positional)
      {
        rDotV = -rDotV;
      }
      if (rDotV > 0.0)
      {
        specular += attenuation * pow(rDotV, Material.w) * LightSpecular[i];
      }
    }
    ambient += LightAmbient[i];
  }
  return Material.x * ambient + Material.y * diffuse * kappa + Material.z * specular;
}

// FieldNormal of the C++.
vec3 FieldNormal(float a[8], vec3 ax[8], vec3 p)
{
  mat3 J = TrilinearJacobian(ax, p);
  float det = determinant(J);
  float scale = length(J[0]) * length(J[1]) * length(J[2]);
  if (!(abs(det) > 1e-6 * scale))
  {
    return vec3(0.0);
  }
  vec3 g = WorldNormalMatrix * (inverse(transpose(J)) * TrilinearGradient(a, p));
  float len = length(g);
  return len > 0.0 && !isinf(len) ? g / len : vec3(0.0);
}

// The segment being integrated, for the normals of its samples: the field and corner
// coefficients of its cell, its straight parametric path P0 + lambda DP, its model
// points X0 + lambda DX, and the ray's world direction (set by the including shader).
struct ShadedSegment
{
  float A[8];
  vec3 AX[8];
  vec3 P0;
  vec3 DP;
  vec3 X0;
  vec3 DX;
  vec3 Ray;
};
ShadedSegment Shading;
#endif

// The colour a sample of emitted colour kappa at lambda of the segment shows: lit, with
// shading, else kappa itself.
vec3 ShadedKappa(vec3 kappa, float lambda)
{
#ifdef HV_SHADE
  vec3 p = clamp(Shading.P0 + lambda * Shading.DP, vec3(0.0), vec3(1.0));
  // The sample's world point: only positional lights use it, never the headlight path.
  vec3 position = Headlight != 0 ? vec3(0.0) : (ModelToWorld * vec4(Shading.X0 + lambda * Shading.DX, 1.0)).xyz;
  return ShadeColor(kappa, FieldNormal(Shading.A, Shading.AX, p), Shading.Ray, position);
#else
  return kappa;
#endif
}

//------------------------------------------------------------------------------
// Integration of one piece
//------------------------------------------------------------------------------
struct PieceResult
{
  vec3 Color;
  float Transmittance;
};

PieceResult EmptyPiece()
{
  PieceResult r;
  r.Color = vec3(0.0);
  r.Transmittance = 1.0;
  return r;
}

void CompositeFrontToBack(inout PieceResult front, PieceResult back)
{
  front.Color += front.Transmittance * back.Color;
  front.Transmittance *= back.Transmittance;
}

// The optical depth from the front of a piece to x (x = lambda - la), e the extinction's
// coefficients in x: L times the integral of the cubic e (exact).
float DepthTo(vec4 e, float x, float L)
{
  return L * x * (e.x + x * (e.y / 2.0 + x * (e.z / 3.0 + x * e.w / 4.0)));
}

// The extinction along the piece from la, in x = lambda - la: e.x + e.y x + e.z x^2 + e.w x^3.
vec4 ExtinctionCoefficients(vec4 g, IntervalLinear tfi)
{
  return vec4(tfi.TauBase + tfi.TauSlope * (g.x - tfi.ScalarBase), tfi.TauSlope * g.yzw);
}

// The colour of one Gauss-Legendre rule over a piece of parameter length h, x = lambda
// - la: the compiled order's, or (estimate) the rule of half the order; g the cubic and
// e the extinction's coefficients in x (times L for depth).
vec3 QuadratureColor(vec4 g, vec4 e, float la, float h, float L, IntervalLinear tfi, bool estimate)
{
#ifdef HV_PROFILE
  ++ProfilePieces;
#endif
  vec3 color = vec3(0.0);
  int order = estimate ? HV_ESTIMATE_ORDER : HV_QUADRATURE_ORDER;
  for (int i = 0; i < order; ++i)
  {
    float x = 0.5 * h * ((estimate ? EstimateNodes[i] : QuadratureNodes[i]) + 1.0);
    float s = EvaluateCubic(g, x);
    float tau = max(e.x + x * (e.y + x * (e.z + x * e.w)), 0.0);
    float depthToX = DepthTo(e, x, L);
    float weight = estimate ? EstimateWeights[i] : QuadratureWeights[i];
    color += (0.5 * h * L * weight * tau * exp(-max(depthToX, 0.0))) * ShadedKappa(IntervalKappa(tfi, s), la + x);
  }
  return color;
}

// One Gauss-Legendre rule over the piece (accurate while its depth is below about
// HV_QUADRATURE_ORDER / 2): the compiled order's, or (estimate) the rule of half the
// order.
PieceResult IntegrateSubPieceQuadrature(vec4 c, float la, float lb, float L, IntervalLinear tfi, bool estimate)
{
  PieceResult result = EmptyPiece();
  float h = lb - la;
  if (!(h > 0.0))
  {
    return result;
  }
  vec4 g = ShiftCubic(c, la);
  vec4 e = ExtinctionCoefficients(g, tfi);
  result.Transmittance = exp(-max(DepthTo(e, h, L), 0.0));
  if (tfi.TauBase == 0.0 && tfi.TauSlope == 0.0)
  {
#ifdef HV_PROFILE
    ++ProfilePieces; // a rule applied to nothing, counted as before
#endif
    return result;
  }
  result.Color = QuadratureColor(g, e, la, h, L, tfi, estimate);
  return result;
}

const float kNegligibleTransmittance = 1e-7;
const int kMaxQuadratureSubPieces = 4096;

// Equal sub-pieces that keep each quadrature piece's optical depth below about
// HV_QUADRATURE_ORDER / 2 (tau is monotone over a piece).
int QuadratureSubPieces(vec4 c, float la, float lb, float L, IntervalLinear tfi)
{
  float tauMax = max(max(IntervalTau(tfi, EvaluateCubic(c, la)), IntervalTau(tfi, EvaluateCubic(c, lb))), 0.0);
  float pieces = ceil(tauMax * L * (lb - la) / (0.5 * float(HV_QUADRATURE_ORDER)));
  return pieces > 1.0 ? int(min(pieces, float(kMaxQuadratureSubPieces))) : 1;
}

PieceResult IntegrateSubPiecesQuadrature(vec4 c, float la, float lb, float L, IntervalLinear tfi, int count,
  bool estimate)
{
  PieceResult result = EmptyPiece();
  float h = lb - la;
  for (int k = 0; k < count && result.Transmittance > kNegligibleTransmittance; ++k)
  {
    float a = la + h * float(k) / float(count);
    float b = k + 1 == count ? lb : la + h * float(k + 1) / float(count);
    CompositeFrontToBack(result, IntegrateSubPieceQuadrature(c, a, b, L, tfi, estimate));
  }
  return result;
}

// Thick pieces cut into equal sub-pieces (QuadratureSubPieces), composited until the
// transmittance is negligible.
PieceResult IntegratePieceQuadrature(vec4 c, float la, float lb, float L, IntervalLinear tfi)
{
  if (!(lb - la > 0.0))
  {
    return EmptyPiece();
  }
  return IntegrateSubPiecesQuadrature(c, la, lb, L, tfi, QuadratureSubPieces(c, la, lb, L, tfi), false);
}

PieceResult PartialPreIntegration(vec3 kappaF, vec3 kappaB, float tauF, float tauB, float D, float psi)
{
  PieceResult result;
  float zeta = exp(-D * (tauF + tauB) * 0.5);
  result.Color = kappaF * (1.0 - psi) + kappaB * (psi - zeta);
  result.Transmittance = zeta;
  return result;
}

float PsiTableCoordinate(float tauD)
{
  return 1.0 - 1.0 / sqrt(1.0 + tauD);
}

float LookupPsi(float tauFrontTimesD, float tauBackTimesD)
{
  int size = PsiTableSize;
  float scale = float(size - 1);
  float gf = PsiTableCoordinate(max(tauFrontTimesD, 0.0)) * scale;
  float gb = PsiTableCoordinate(max(tauBackTimesD, 0.0)) * scale;
  int i0 = min(int(gf), size - 2);
  int j0 = min(int(gb), size - 2);
  float u = gf - float(i0);
  float v = gb - float(j0);
#ifdef HV_PROFILE
  ProfilePsiReads += 4u;
#endif
  float p00 = HV_PSI_ENTRY(j0 * size + i0);
  float p10 = HV_PSI_ENTRY(j0 * size + i0 + 1);
  float p01 = HV_PSI_ENTRY((j0 + 1) * size + i0);
  float p11 = HV_PSI_ENTRY((j0 + 1) * size + i0 + 1);
  return (1.0 - v) * ((1.0 - u) * p00 + u * p10) + v * ((1.0 - u) * p01 + u * p11);
}

// The chord's piece from its end values (kappa unshaded), partial pre-integration.
PieceResult LinearPieceFromEnds(vec3 kappaF, vec3 kappaB, float tauF, float tauB, float la, float lb, float D)
{
#ifdef HV_PROFILE
  ++ProfilePieces;
#endif
  if (tauF == 0.0 && tauB == 0.0)
  {
    return EmptyPiece();
  }
  float psi = LookupPsi(tauF * D, tauB * D);
  return PartialPreIntegration(ShadedKappa(kappaF, la), ShadedKappa(kappaB, lb), tauF, tauB, D, psi);
}

// Adaptive linear: f taken linear over [la, lb] (its chord), partial pre-integration.
PieceResult IntegratePieceLinear(vec4 c, float la, float lb, float L, IntervalLinear tfi)
{
  float sF = EvaluateCubic(c, la);
  float sB = EvaluateCubic(c, lb);
  return LinearPieceFromEnds(IntervalKappa(tfi, sF), IntervalKappa(tfi, sB), max(IntervalTau(tfi, sF), 0.0),
    max(IntervalTau(tfi, sB), 0.0), la, lb, L * (lb - la));
}

#ifdef HV_ERROR_CONTROL
// Error control (vtkHexahedralRayCastMapper::ErrorTolerance > 0; docs/error-control.md).
// The ray's budget per unit of world length and its transmittance in front of the
// segment being integrated, set by the including shader.
float ErrorPerLength = 0.0;
float ErrorPerOpacity = 0.0;
float FrontTransmittance = 1.0;
const int kMaxControlledSubPieces = 64;
// A piece the quadrature's bound did not clear at once: refined by the full variant (in
// the deferring one, HV_QUADRATURE_DEFERRED, the ray is deferred to it instead).
bool PieceNeedsRefinement = false;
const int kMaxQuadratureRefinements = 6;

float PieceDifference(PieceResult a, PieceResult b)
{
  vec3 dc = abs(a.Color - b.Color);
  return max(max(dc.x, dc.y), max(dc.z, abs(a.Transmittance - b.Transmittance)));
}

float ScalarSensitivity(IntervalLinear tfi, float tauMax, float kappaMax)
{
  vec3 ks = abs(tfi.KappaSlope);
  float kappaSlope = max(ks.x, max(ks.y, ks.z));
  return kappaSlope * tauMax + abs(tfi.TauSlope) * (1.0 + 2.0 * kappaMax);
}

float PieceBudget(float errorPerLength, float errorPerOpacity, float len, float opacity, float frontTransmittance)
{
  return errorPerLength * len / max(frontTransmittance, 1e-30) + errorPerOpacity * opacity;
}

float AllowedScalarDeviation(float budget, float len, float sensitivity)
{
  return sensitivity > 0.0 && len > 0.0 ? budget / (len * sensitivity) : 1e30;
}

int ChordSubPieces(vec4 c, float la, float lb, float allowed)
{
  float f2 = max(abs(2.0 * c.z + 6.0 * c.w * la), abs(2.0 * c.z + 6.0 * c.w * lb));
  float n = ceil((lb - la) * sqrt(f2 / (12.0 * allowed)));
  return n > 1.0 ? int(min(n, float(kMaxControlledSubPieces))) : 1;
}

// The C++ QuadratureErrorBound (Cauchy's estimate of the rule's error on the piece's
// `count` sub-pieces). Shaded colours are not the interval's linear kappa: no bound
// there (the estimate decides).
float QuadratureErrorBound(vec4 c, float la, float lb, float L, IntervalLinear tfi, int count)
{
#ifdef HV_SHADE
  return 1e30;
#else
  vec4 g = ShiftCubic(c, la);
  vec4 absE = abs(ExtinctionCoefficients(g, tfi));
  vec3 k0 = IntervalKappa(tfi, g.x);
  vec3 absSlope = abs(tfi.KappaSlope);
  float h = (lb - la) / float(count);
  float R = lb - la + 2.0 * h;
  float sHat = R * (abs(g.y) + R * (abs(g.z) + R * abs(g.w)));
  float tauHat = absE.x + R * (absE.y + R * (absE.z + R * absE.w));
  float kappaHat = max(max(abs(k0.x) + absSlope.x * sHat, abs(k0.y) + absSlope.y * sHat), abs(k0.z) + absSlope.z * sHat);
  float majorant = L * tauHat * kappaHat * exp(DepthTo(absE, R, L));
  return float(count) * h * HV_QUADRATURE_ERROR_FACTOR * majorant / exp2(2.0 * float(HV_QUADRATURE_ORDER));
#endif
}

// The C++ IntegratePieceQuadratureControlled: one loop of passes around one
// application of a rule (each inlined copy of the rule costs llvmpipe time in every lane).
PieceResult IntegratePieceQuadratureControlled(vec4 c, float la, float lb, float L, IntervalLinear tfi,
  float lengthBudget, float errorPerOpacity)
{
  if (!(lb - la > 0.0))
  {
    return EmptyPiece();
  }
  int count = QuadratureSubPieces(c, la, lb, L, tfi);
  PieceResult result = EmptyPiece();
  float budget = 0.0;
  bool estimate = false;
  int refinements = 0;
  for (int pass = 0; pass < 2 + kMaxQuadratureRefinements; ++pass)
  {
    PieceResult r = IntegrateSubPiecesQuadrature(c, la, lb, L, tfi, count, estimate);
    if (pass == 0)
    {
      result = r;
      if (tfi.TauBase == 0.0 && tfi.TauSlope == 0.0)
      {
        break;
      }
      budget = lengthBudget + errorPerOpacity * (1.0 - result.Transmittance);
      if (QuadratureErrorBound(c, la, lb, L, tfi, count) <= budget)
      {
        break;
      }
      PieceNeedsRefinement = true;
    }
    else if (estimate)
    {
      if (PieceDifference(result, r) <= budget)
      {
        break;
      }
    }
    else
    {
      float difference = PieceDifference(result, r);
      result = r;
      if (difference <= budget)
      {
        break;
      }
    }
    // The next pass: the estimate after the first (where there is one), else a halving.
    estimate = pass == 0 && HV_ESTIMATE_ORDER < HV_QUADRATURE_ORDER;
    if (!estimate)
    {
      if (refinements == kMaxQuadratureRefinements || 2 * count > kMaxQuadratureSubPieces)
      {
        break;
      }
      count *= 2;
      ++refinements;
    }
  }
  return result;
}

PieceResult IntegratePieceLinearControlled(vec4 c, float la, float lb, float L, IntervalLinear tfi,
  float frontTransmittance)
{
  float sF = EvaluateCubic(c, la);
  float sB = EvaluateCubic(c, lb);
  float tauF = max(IntervalTau(tfi, sF), 0.0);
  float tauB = max(IntervalTau(tfi, sB), 0.0);
  float tauMax = max(tauF, tauB);
  if (!(tauMax > 0.0))
  {
#ifdef HV_PROFILE
    ++ProfilePieces; // counted as IntegratePieceLinear counts it
#endif
    return EmptyPiece();
  }
  vec3 kF = IntervalKappa(tfi, sF);
  vec3 kB = IntervalKappa(tfi, sB);
  float kappaMax = max(max(max(kF.x, kF.y), kF.z), max(max(kB.x, kB.y), kB.z));
  float D = L * (lb - la);
  float sensitivity = ScalarSensitivity(tfi, tauMax, kappaMax);
  // Both shares at once (the C++ IntegratePieceLinearControlled): a test of the length
  // share alone first would run its exp and second count in every lane anyway.
  float opacity = 1.0 - exp(-D * (tauF + tauB) * 0.5);
  float budget = PieceBudget(ErrorPerLength, ErrorPerOpacity, D, opacity, frontTransmittance);
  int count = ChordSubPieces(c, la, lb, AllowedScalarDeviation(budget, D, sensitivity));
  // Sub-pieces share their ends (the C++'s loop): one copy of the chord's integration.
  PieceResult result = EmptyPiece();
  float h = lb - la;
  float front = la;
  vec3 kFront = kF;
  float tauFront = tauF;
  for (int k = 0; k < count && result.Transmittance > kNegligibleTransmittance; ++k)
  {
    float back = k + 1 == count ? lb : la + h * float(k + 1) / float(count);
    vec3 kBack = kB;
    float tauBack = tauB;
    if (k + 1 < count)
    {
      float s = EvaluateCubic(c, back);
      kBack = IntervalKappa(tfi, s);
      tauBack = max(IntervalTau(tfi, s), 0.0);
    }
    CompositeFrontToBack(result, LinearPieceFromEnds(kFront, kBack, tauFront, tauBack, front, back, L * (back - front)));
    front = back;
    kFront = kBack;
    tauFront = tauBack;
  }
  return result;
}
#endif

// One piece with the compiled method; `frontTransmittance` is the ray's in front of
// the piece (used by error control only).
PieceResult IntegratePiece(vec4 c, float la, float lb, float L, IntervalLinear tfi, float frontTransmittance)
{
#if HV_INTEGRATION_METHOD == HV_QUADRATURE
#ifdef HV_QUADRATURE_DEFERRED
  // IntegratePieceQuadratureControlled's first pass alone: the rule's result where its
  // bound clears the budget; else the ray goes to the full variant (PieceNeedsRefinement).
  // Written out rather than that function with one pass: so compiled, office took 5%
  // longer (quadrature, 1/512, 256x256, 6 interleaved rounds; presumably its rule is
  // then not unrolled).
  if (!(lb - la > 0.0))
  {
    return EmptyPiece();
  }
  int count = QuadratureSubPieces(c, la, lb, L, tfi);
  PieceResult result = IntegrateSubPiecesQuadrature(c, la, lb, L, tfi, count, false);
  float budget = PieceBudget(ErrorPerLength, 0.0, L * (lb - la), 0.0, frontTransmittance) +
    ErrorPerOpacity * (1.0 - result.Transmittance);
  if (!(tfi.TauBase == 0.0 && tfi.TauSlope == 0.0) && QuadratureErrorBound(c, la, lb, L, tfi, count) > budget)
  {
    PieceNeedsRefinement = true;
  }
  return result;
#elif defined(HV_ERROR_CONTROL)
  float lengthBudget = PieceBudget(ErrorPerLength, 0.0, L * (lb - la), 0.0, frontTransmittance);
  return IntegratePieceQuadratureControlled(c, la, lb, L, tfi, lengthBudget, ErrorPerOpacity);
#else
  return IntegratePieceQuadrature(c, la, lb, L, tfi);
#endif
#else
#ifdef HV_ERROR_CONTROL
  return IntegratePieceLinearControlled(c, la, lb, L, tfi, frontTransmittance);
#else
  return IntegratePieceLinear(c, la, lb, L, tfi);
#endif
#endif
}

// The ray's transmittance in front of a piece, acc being the segment's so far.
float PieceFront(PieceResult acc)
{
#ifdef HV_ERROR_CONTROL
  return FrontTransmittance * acc.Transmittance;
#else
  return acc.Transmittance;
#endif
}

#if HV_BLEND_MODE == HV_BLEND_AVERAGE || HV_BLEND_MODE == HV_BLEND_ADDITIVE
uniform vec2 AverageScalarRange; // AverageIPScalarRange, mapped as the scalars are

// Gauss-Legendre, 4 points on [0, 1]: exact to degree 7.
const float kMomentNodes[4] = float[4](0.0694318442029737, 0.330009478207572, 0.669990521792428, 0.930568155797026);
const float kMomentWeights[4] = float[4](0.173927422568727, 0.326072577431273, 0.326072577431273, 0.173927422568727);

// The integral over lambda in [la, lb] of tau(s) s, s = c(lambda): tau is linear in s
// within the interval, so the integrand is of degree 6 and the rule is exact.
float WeightedScalarIntegral(vec4 c, float la, float lb, IntervalLinear tfi)
{
  float sum = 0.0;
  for (int i = 0; i < 4; ++i)
  {
    float s = EvaluateCubic(c, mix(la, lb, kMomentNodes[i]));
    sum += kMomentWeights[i] * IntervalTau(tfi, s) * s;
  }
  return (lb - la) * sum;
}

// The part of the monotone piece [la, lb] where the scalar is in [lo, hi]: x > y if none.
vec2 ClipToScalarRange(vec4 c, float la, float lb, float lo, float hi)
{
  float fa = EvaluateCubic(c, la);
  float fb = EvaluateCubic(c, lb);
  bool increasing = fb >= fa;
  float sLow = min(fa, fb);
  float sHigh = max(fa, fb);
  if (sHigh < lo || sLow > hi)
  {
    return vec2(1.0, 0.0);
  }
  // Where the clipped part has its low and its high scalar.
  float atLow = sLow >= lo ? (increasing ? la : lb) : FindCubicCrossing(c, la, lb, fa, fb, lo);
  float atHigh = sHigh <= hi ? (increasing ? lb : la) : FindCubicCrossing(c, la, lb, fa, fb, hi);
  return increasing ? vec2(atLow, atHigh) : vec2(atHigh, atLow);
}
#endif

// What the piece walk does with each piece [la, lb] within one transfer-function
// interval: integrate and composite it, or (average and additive blending) add the
// moments of docs/blend-modes.md to acc.Color: x the integral of tau(s) s over the
// world length, y the length (average: both within AverageScalarRange), the visit of
// the C++ SegmentMoments.
void VisitPiece(vec4 c, float la, float lb, float L, IntervalLinear tfi, inout PieceResult acc)
{
#if HV_BLEND_MODE == HV_BLEND_AVERAGE || HV_BLEND_MODE == HV_BLEND_ADDITIVE
#if HV_BLEND_MODE == HV_BLEND_AVERAGE
  vec2 inside = ClipToScalarRange(c, la, lb, AverageScalarRange.x, AverageScalarRange.y);
#else
  vec2 inside = vec2(la, lb);
#endif
  if (inside.y > inside.x)
  {
    acc.Color.x += L * WeightedScalarIntegral(c, inside.x, inside.y, tfi);
    acc.Color.y += L * (inside.y - inside.x);
  }
#else
  CompositeFrontToBack(acc, IntegratePiece(c, la, lb, L, tfi, PieceFront(acc)));
#endif
}

// ForEachMonotonePiece of the C++, with the visit (integrate and composite) inlined and
// the visit's IntervalFunctions(k) taken from the cursor's nodes (the same values).
void IntegrateMonotonePiece(vec4 c, float la, float lb, float L, bool first,
  inout IntervalCursor cursor, inout PieceResult acc)
{
  float fa = EvaluateCubic(c, la);
  float fb = EvaluateCubic(c, lb);
  bool increasing = fb >= fa;
  if (first || !CursorStartsAt(cursor, fa, increasing))
  {
    cursor = CursorAt(IntervalStartingAt(fa, increasing));
  }
  float start = la;
  int n = NumberOfNodes;
  // One VisitPiece, the part's last piece its last pass (the C++'s loop): each inlined
  // copy of the integration costs llvmpipe time in every lane, taken or not.
  for (bool last = false; !last;)
  {
    last = !(increasing ? (cursor.K + 1 < n && cursor.Upper.Scalar < fb)
                        : (cursor.K >= 0 && cursor.Lower.Scalar > fb));
    float end = lb;
    if (!last)
    {
      float node = increasing ? cursor.Upper.Scalar : cursor.Lower.Scalar;
      end = max(start, FindCubicCrossing(c, la, lb, fa, fb, node));
    }
    VisitPiece(c, start, end, L, CursorInterval(cursor), acc);
    start = end;
    if (!last)
    {
      StepCursor(cursor, increasing);
    }
  }
}

// The interval where this invocation's last IntegrateSegment ended (the C++
// SegmentCursor): the next cell of the ray starts at about the same scalar, so mostly
// in the same interval, which CursorStartsAt confirms without a search. A hint only:
// where it is not the interval, the search runs as without it.
IntervalCursor SegmentCursor;
bool SegmentCursorSet = false;

// ForEachPiece + IntegrateSegment of the C++.
PieceResult IntegrateSegment(vec4 c, float L)
{
  PieceResult acc = EmptyPiece();
  if (NumberOfNodes == 0 || !(L > 0.0))
  {
    return acc;
  }
  vec2 critical;
  int nc = CubicCriticalPoints(c, critical);
  float start = 0.0;
  for (int i = 0; i <= nc; ++i)
  {
    float end = i < nc ? (i == 0 ? critical.x : critical.y) : 1.0;
    IntegrateMonotonePiece(c, start, end, L, i == 0 && !SegmentCursorSet, SegmentCursor, acc);
    start = end;
  }
  SegmentCursorSet = true;
  return acc;
}

//------------------------------------------------------------------------------
// Blend modes other than composite (docs/blend-modes.md)
//------------------------------------------------------------------------------
// The smallest and largest value of the cubic over [0, 1]: at an end or a critical point.
vec2 CubicRange(vec4 c)
{
  float f1 = EvaluateCubic(c, 1.0);
  vec2 range = vec2(min(c.x, f1), max(c.x, f1));
  vec2 critical;
  int nc = CubicCriticalPoints(c, critical);
  if (nc > 0)
  {
    float f = EvaluateCubic(c, critical.x);
    range = vec2(min(range.x, f), max(range.y, f));
  }
  if (nc > 1)
  {
    float f = EvaluateCubic(c, critical.y);
    range = vec2(min(range.x, f), max(range.y, f));
  }
  return range;
}

// The opacity function's value at s (the opacity of the non-composite modes), and the
// premultiplied colour of a surface of that opacity.
vec4 ValueColor(float s, float unitDistance)
{
  IntervalLinear tfi = IntervalFunctions(IntervalStartingAt(s, true));
  float alpha = clamp(unitDistance * IntervalTau(tfi, s), 0.0, 1.0);
  return vec4(alpha * IntervalKappa(tfi, s), alpha);
}

#if HV_BLEND_MODE == HV_BLEND_ISOSURFACE
const int kMaxIsoValues = 32;
uniform float IsoValues[kMaxIsoValues]; // ascending, mapped as the scalars are
uniform int NumberOfIsoValues;

// The iso-value interval of s: the number of values <= s.
int IsoIndex(float s)
{
  int index = 0;
  for (int i = 0; i < NumberOfIsoValues; ++i)
  {
    index += IsoValues[i] <= s ? 1 : 0;
  }
  return index;
}

// The field went from iso-value interval `index` to `target` over the monotone piece
// [la, lb] of the cubic c (la = lb: a jump): each value passed is a surface,
// composited front to back in the order passed, lit (shading) where it is crossed.
void CrossIsoValues(inout int index, int target, vec4 c, float la, float lb, float unitDistance,
  inout PieceResult acc)
{
  for (; index != target && acc.Transmittance > 0.0;)
  {
    float v = IsoValues[index < target ? index : index - 1];
    index += index < target ? 1 : -1;
    vec4 surface = ValueColor(v, unitDistance);
#ifdef HV_SHADE
    float lambda = lb > la ? FindCubicCrossing(c, la, lb, EvaluateCubic(c, la), EvaluateCubic(c, lb), v) : la;
    surface.rgb = surface.a > 0.0 ? surface.a * ShadedKappa(surface.rgb / surface.a, lambda) : vec3(0.0);
#endif
    acc.Color += acc.Transmittance * surface.rgb;
    acc.Transmittance *= 1.0 - surface.a;
  }
}

// One segment's surfaces: the field's interval changes where the segment starts (a jump
// from where the last one ended) and at the end of each monotone piece.
void CrossIsoValuesAlong(vec4 c, inout int index, float unitDistance, inout PieceResult acc)
{
  CrossIsoValues(index, IsoIndex(c.x), c, 0.0, 0.0, unitDistance, acc);
  vec2 critical;
  int nc = CubicCriticalPoints(c, critical);
  float start = 0.0;
  for (int i = 0; i <= nc; ++i)
  {
    float end = i < nc ? (i == 0 ? critical.x : critical.y) : 1.0;
    CrossIsoValues(index, IsoIndex(EvaluateCubic(c, end)), c, start, end, unitDistance, acc);
    start = end;
  }
}
#endif

//------------------------------------------------------------------------------
// Ray / bilinear patch intersection; a hit is vec3(t, u, v)
//------------------------------------------------------------------------------
int IntersectRayBilinearPatch(vec3 o, vec3 d, vec3 q00, vec3 q10, vec3 q11, vec3 q01, float slack,
  out vec3 hit0, out vec3 hit1)
{
  hit0 = vec3(0.0);
  hit1 = vec3(0.0);
  vec3 e10 = q10 - q00;
  vec3 e11 = q11 - q10;
  vec3 e00 = q01 - q00;
  vec3 qn = cross(e10, q01 - q11);
  vec3 p00 = q00 - o;
  vec3 p10 = q10 - o;
  float a = dot(cross(p00, d), e00);
  float c = dot(qn, d);
  float b = dot(cross(p10, d), e11) - a - c;
  vec2 roots;
  int nroots = SolveQuadratic(c, b, a, roots);
  int count = 0;
  for (int i = 0; i < nroots; ++i)
  {
    float u = roots[i];
    if (!(u >= -slack && u <= 1.0 + slack))
    {
      continue;
    }
    vec3 pa = p00 + u * e10;
    vec3 pb = e00 + u * (e11 - e00);
    vec3 n = cross(d, pb);
    float det = dot(n, n);
    if (!(det > 0.0))
    {
      continue;
    }
    vec3 m = cross(n, pa);
    float v = dot(m, d) / det;
    if (!(v >= -slack && v <= 1.0 + slack))
    {
      continue;
    }
    vec3 hit = vec3(dot(m, pb) / det, clamp(u, 0.0, 1.0), clamp(v, 0.0, 1.0));
    if (count == 0)
    {
      hit0 = hit;
    }
    else
    {
      hit1 = hit;
    }
    ++count;
  }
  if (count == 2 && hit1.x < hit0.x)
  {
    vec3 tmp = hit0;
    hit0 = hit1;
    hit1 = tmp;
  }
  return count;
}

vec3 BilinearPatchPoint(vec3 q00, vec3 q10, vec3 q11, vec3 q01, float u, float v)
{
  return (1.0 - v) * ((1.0 - u) * q00 + u * q10) + v * ((1.0 - u) * q01 + u * q11);
}

vec3 BilinearPatchNormal(vec3 q00, vec3 q10, vec3 q11, vec3 q01, float u, float v)
{
  vec3 du = (1.0 - v) * (q10 - q00) + v * (q11 - q01);
  vec3 dv = (1.0 - u) * (q01 - q00) + u * (q11 - q10);
  return cross(du, dv);
}
