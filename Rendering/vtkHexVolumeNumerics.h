/**
 * @file   vtkHexVolumeNumerics.h
 * @brief  Ray-segment numerics shared by every HexVolume method.
 *
 * One formula, one place: these templates are instantiated in double by the CPU
 * code and in float by the tests that stand in for the GPU, and the GLSL in
 * Rendering/glsl implements the same functions, with the same names, taking the
 * same steps in the same order. GLM is used so that the C++ reads like the shader.
 *
 * Conventions (docs/optical-model.md, docs/hexahedral-ray-casting.md):
 * - Hexahedron corners in VTK order; parametric corner i has coordinates
 *   kCornerParametric[i] (0=(0,0,0), 1=(1,0,0), 2=(1,1,0), 3=(0,1,0), 4..7 at t=1).
 * - Optical model: emission-absorption; extinction tau(s) and colour kappa(s) are
 *   piecewise linear in the scalar s (vtkLinearizedTransferFunction). A segment of
 *   length L contributes C = int kappa tau exp(-int tau) dt and A = 1 - exp(-int tau),
 *   composited front to back.
 * - A ray segment through a cell runs over lambda in [0,1]; its scalar is the cubic
 *   f(lambda) of the trilinear field along the straight line between the entry and
 *   exit parametric coordinates (exact for parallelepipeds).
 */
#ifndef vtkHexVolumeNumerics_h
#define vtkHexVolumeNumerics_h

#include "HexVolumeModule.h" // For export macro

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace vtkHexVolumeNumerics
{
template <typename T>
using Vec3 = glm::vec<3, T, glm::defaultp>;
template <typename T>
using Mat3 = glm::mat<3, 3, T, glm::defaultp>;

/// Parametric coordinates of the eight hexahedron corners, VTK order.
extern HEXVOLUME_EXPORT const int kCornerParametric[8][3];
/// The six faces of a hexahedron as corner indices in VTK's order; each is cyclic
/// with the outward normal by the right-hand rule for a positively oriented cell.
extern HEXVOLUME_EXPORT const int kHexFaces[6][4];

//------------------------------------------------------------------------------
// Trilinear interpolation
//------------------------------------------------------------------------------

/**
 * Monomial coefficients of the trilinear interpolant of corner values f[8]:
 * F(r,s,t) = a0 + a1 r + a2 s + a3 t + a4 rs + a5 rt + a6 st + a7 rst.
 * V is a scalar or a Vec3 (for the geometric map X(r,s,t)).
 */
template <typename V>
inline void TrilinearCoefficients(const V f[8], V a[8])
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

template <typename V, typename T>
inline V EvaluateTrilinear(const V a[8], const Vec3<T>& p)
{
  return a[0] + a[1] * p.x + a[2] * p.y + a[3] * p.z + a[4] * (p.x * p.y) +
    a[5] * (p.x * p.z) + a[6] * (p.y * p.z) + a[7] * (p.x * p.y * p.z);
}

/// Gradient of a scalar trilinear interpolant with respect to (r,s,t).
template <typename T>
inline Vec3<T> TrilinearGradient(const T a[8], const Vec3<T>& p)
{
  return Vec3<T>(a[1] + a[4] * p.y + a[5] * p.z + a[7] * p.y * p.z,
    a[2] + a[4] * p.x + a[6] * p.z + a[7] * p.x * p.z,
    a[3] + a[5] * p.x + a[6] * p.y + a[7] * p.x * p.y);
}

/// Jacobian dX/d(r,s,t) of the geometric map; column j is dX/dp_j.
template <typename T>
inline Mat3<T> TrilinearJacobian(const Vec3<T> a[8], const Vec3<T>& p)
{
  return Mat3<T>(a[1] + a[4] * p.y + a[5] * p.z + a[7] * (p.y * p.z),
    a[2] + a[4] * p.x + a[6] * p.z + a[7] * (p.x * p.z),
    a[3] + a[5] * p.x + a[6] * p.y + a[7] * (p.x * p.y));
}

/**
 * Invert the geometric map: find p with X(p) = x by Newton's method from `guess`.
 * Converged when a step is at most `tolerance` (parametric units) or the residual
 * |X(p) - x| is at most `residualTolerance` (world units): in a thin cell roundoff
 * in the position makes the parametric step stall well above a tight tolerance, while
 * the point is as exact as the arithmetic allows. Returns false when neither happens
 * within `maxIterations` or the Jacobian is singular (a degenerate cell); p holds the
 * last iterate either way.
 */
template <typename T>
inline bool InvertTrilinear(const Vec3<T> a[8], const Vec3<T>& x, const Vec3<T>& guess,
  int maxIterations, T tolerance, T residualTolerance, Vec3<T>& p)
{
  p = guess;
  for (int it = 0; it < maxIterations; ++it)
  {
    const Vec3<T> residual = EvaluateTrilinear(a, p) - x;
    if (glm::length(residual) <= residualTolerance)
    {
      return true;
    }
    const Mat3<T> jacobian = TrilinearJacobian(a, p);
    const T det = glm::determinant(jacobian);
    if (!(std::abs(det) > T(0)) || !std::isfinite(det))
    {
      return false;
    }
    const Vec3<T> step = glm::inverse(jacobian) * residual;
    p -= step;
    if (std::max(std::abs(step.x), std::max(std::abs(step.y), std::abs(step.z))) <= tolerance)
    {
      return true;
    }
  }
  return glm::length(EvaluateTrilinear(a, p) - x) <= residualTolerance;
}

//------------------------------------------------------------------------------
// The cubic along a segment (linear-parametric approximation)
//------------------------------------------------------------------------------

/**
 * Coefficients c0..c3 of f(lambda) = F(p0 + lambda dp), the trilinear field a[8]
 * along the straight parametric segment from p0 (lambda = 0) to p0 + dp (lambda = 1).
 */
template <typename T>
inline void CubicAlongSegment(const T a[8], const Vec3<T>& p0, const Vec3<T>& dp, T c[4])
{
  const T r = p0.x, s = p0.y, t = p0.z;
  const T dr = dp.x, ds = dp.y, dt = dp.z;
  c[0] = EvaluateTrilinear(a, p0);
  c[1] = a[1] * dr + a[2] * ds + a[3] * dt + a[4] * (r * ds + s * dr) + a[5] * (r * dt + t * dr) +
    a[6] * (s * dt + t * ds) + a[7] * (dr * s * t + r * ds * t + r * s * dt);
  c[2] = a[4] * (dr * ds) + a[5] * (dr * dt) + a[6] * (ds * dt) +
    a[7] * (r * ds * dt + dr * s * dt + dr * ds * t);
  c[3] = a[7] * (dr * ds * dt);
}

/**
 * The cubic c[0] + c[1] l + c[2] l^2 + c[3] l^3 through the values f[k] at
 * l = k / 3 (k = 0..3). Used for a segment through a collapsed cell (a wedge, pyramid
 * or tetrahedron written as a hexahedron): there the straight ray's parametric path is
 * far from straight, so CubicAlongSegment is no approximation of the field; four
 * samples mapped back by InvertTrilinear are (and are exact for a field the cell
 * reproduces, a linear one).
 */
template <typename T>
inline void CubicThroughSamples(const T f[4], T c[4])
{
  c[0] = f[0];
  c[1] = T(0.5) * (T(-11) * f[0] + T(18) * f[1] - T(9) * f[2] + T(2) * f[3]);
  c[2] = T(4.5) * (T(2) * f[0] - T(5) * f[1] + T(4) * f[2] - f[3]);
  c[3] = T(4.5) * (-f[0] + T(3) * f[1] - T(3) * f[2] + f[3]);
}

/// Whether two of a cell's corners (VTK hexahedron order) share a point: an edge
/// collapsed. Found once at upload; the GPU reads it as a flag (Cell.Collapsed).
template <typename Id>
inline bool HasCollapsedEdge(const Id ids[8])
{
  static const int edges[12][2] = { { 0, 1 }, { 1, 2 }, { 2, 3 }, { 3, 0 }, { 4, 5 }, { 5, 6 }, { 6, 7 },
    { 7, 4 }, { 0, 4 }, { 1, 5 }, { 2, 6 }, { 3, 7 } };
  for (const auto& e : edges)
  {
    if (ids[e[0]] == ids[e[1]])
    {
      return true;
    }
  }
  return false;
}

template <typename T>
inline T EvaluateCubic(const T c[4], T lambda)
{
  return ((c[3] * lambda + c[2]) * lambda + c[1]) * lambda + c[0];
}

template <typename T>
inline T EvaluateCubicDerivative(const T c[4], T lambda)
{
  return (T(3) * c[3] * lambda + T(2) * c[2]) * lambda + c[1];
}

/// Coefficients of the same cubic in the local variable x = lambda - lambda0.
template <typename T>
inline void ShiftCubic(const T c[4], T lambda0, T g[4])
{
  g[0] = EvaluateCubic(c, lambda0);
  g[1] = EvaluateCubicDerivative(c, lambda0);
  g[2] = c[2] + T(3) * c[3] * lambda0;
  g[3] = c[3];
}

/**
 * Real roots of A x^2 + B x + C = 0 without cancellation (the root of larger
 * magnitude from q = -(B + sign(B) sqrt(B^2 - 4AC)) / 2, the other as C / q).
 * Handles A = 0 (linear) and a leading coefficient near zero (the spurious huge
 * root is returned and the caller filters by interval). Returns the count, roots sorted.
 */
template <typename T>
inline int SolveQuadratic(T A, T B, T C, T roots[2])
{
  if (A == T(0))
  {
    if (B == T(0))
    {
      return 0;
    }
    roots[0] = -C / B;
    return 1;
  }
  const T disc = B * B - T(4) * A * C;
  if (disc < T(0))
  {
    return 0;
  }
  const T sq = std::sqrt(disc);
  const T q = T(-0.5) * (B + (B >= T(0) ? sq : -sq));
  if (q == T(0))
  {
    // B = 0 and disc = 0, hence C = 0: a double root at 0.
    roots[0] = T(0);
    return 1;
  }
  T x0 = q / A;
  T x1 = C / q;
  if (x0 > x1)
  {
    std::swap(x0, x1);
  }
  roots[0] = x0;
  roots[1] = x1;
  return x0 == x1 ? 1 : 2;
}

/**
 * Critical points of the cubic strictly inside (0,1), sorted and distinct.
 * Splitting there leaves monotone pieces.
 */
template <typename T>
inline int CubicCriticalPoints(const T c[4], T critical[2])
{
  T roots[2];
  const int n = SolveQuadratic(T(3) * c[3], T(2) * c[2], c[1], roots);
  int count = 0;
  for (int i = 0; i < n; ++i)
  {
    if (roots[i] > T(0) && roots[i] < T(1) && (count == 0 || roots[i] > critical[count - 1]))
    {
      critical[count++] = roots[i];
    }
  }
  return count;
}

/// Iteration bound of FindCubicCrossing: bisection alone then reaches the resolution of T.
template <typename T>
constexpr int CrossingIterations()
{
  return std::numeric_limits<T>::digits + 2;
}

/// Relative size of a Newton step at which FindCubicCrossing has converged: two units
/// of T's resolution of x (a step that small only moves x by rounding).
template <typename T>
constexpr T CrossingResolution()
{
  return T(2) * std::numeric_limits<T>::epsilon();
}

/**
 * The lambda in [lo, hi] where the cubic, monotone there, takes `value`
 * (fLo = f(lo), fHi = f(hi), value strictly between them). Bracketed Newton: a
 * Newton step that leaves the bracket, or a zero derivative, falls back to bisection;
 * the loop has a fixed bound (CrossingIterations) and stops early once a Newton step
 * is below the resolution of x (CrossingResolution: converged; without this test a
 * converged iterate, whose Newton step rounds back onto the bracket's end, would be
 * followed by bisections until the bracket collapses) or the bracket cannot shrink.
 * The result always lies in [lo, hi].
 */
template <typename T>
inline T FindCubicCrossing(const T c[4], T lo, T hi, T fLo, T fHi, T value)
{
  const bool increasing = fHi > fLo;
  // Secant guess: exact for a linear field.
  T x = lo + (hi - lo) * ((value - fLo) / (fHi - fLo));
  x = std::min(std::max(x, lo), hi);
  for (int it = 0; it < CrossingIterations<T>(); ++it)
  {
    const T g = EvaluateCubic(c, x) - value;
    if (g == T(0))
    {
      return x;
    }
    if ((g < T(0)) == increasing)
    {
      lo = x;
    }
    else
    {
      hi = x;
    }
    const T mid = T(0.5) * (lo + hi);
    if (!(mid > lo && mid < hi))
    {
      break; // the bracket is as small as T allows
    }
    const T slope = EvaluateCubicDerivative(c, x);
    const T newton = slope != T(0) ? x - g / slope : mid;
    if (std::abs(newton - x) <= CrossingResolution<T>() * std::abs(x))
    {
      return std::min(std::max(newton, lo), hi); // converged
    }
    x = (newton > lo && newton < hi) ? newton : mid;
  }
  return x;
}

//------------------------------------------------------------------------------
// Transfer function: nodes (s_i, kappa_i RGB, tau_i), linear between nodes
//------------------------------------------------------------------------------

/**
 * A non-owning view of a piecewise-linear transfer function with n nodes sorted
 * by scalar (coincident scalars allowed: a step). Interval k in [-1, n-1] is the
 * scalar range [s_k, s_k+1]; k = -1 and k = n-1 are the constant extensions below
 * the first and above the last node. Every method samples the same table.
 */
template <typename T>
struct TransferFunctionView
{
  int NumberOfNodes = 0;
  const T* Scalars = nullptr;    // n
  const T* Colors = nullptr;     // 3n, kappa (emitted colour, RGB)
  const T* Extinctions = nullptr; // n, tau (per unit length)
};

/// Interval of the piece that starts at `s` and moves up (increasing) or down.
template <typename T>
inline int IntervalStartingAt(const TransferFunctionView<T>& tf, T s, bool increasing)
{
  const T* begin = tf.Scalars;
  const T* end = tf.Scalars + tf.NumberOfNodes;
  const T* it = increasing ? std::upper_bound(begin, end, s) : std::lower_bound(begin, end, s);
  return static_cast<int>(it - begin) - 1;
}

/// Linear colour and extinction of interval k: value = base + slope * (s - sBase).
template <typename T>
struct IntervalLinear
{
  T ScalarBase = T(0);
  Vec3<T> KappaBase = Vec3<T>(T(0));
  Vec3<T> KappaSlope = Vec3<T>(T(0));
  T TauBase = T(0);
  T TauSlope = T(0);

  T Tau(T s) const { return TauBase + TauSlope * (s - ScalarBase); }
  Vec3<T> Kappa(T s) const { return KappaBase + KappaSlope * (s - ScalarBase); }
};

/// One transfer-function node: scalar, extinction, colour.
template <typename T>
struct TransferFunctionNode
{
  T Scalar = T(0);
  T Tau = T(0);
  Vec3<T> Kappa = Vec3<T>(T(0));
};

template <typename T>
inline TransferFunctionNode<T> LoadNode(const TransferFunctionView<T>& tf, int i)
{
  TransferFunctionNode<T> node;
  node.Scalar = tf.Scalars[i];
  node.Tau = tf.Extinctions[i];
  node.Kappa = Vec3<T>(tf.Colors[3 * i], tf.Colors[3 * i + 1], tf.Colors[3 * i + 2]);
  return node;
}

/// The linear functions of the interval from node `lower` to node `upper`; an interval
/// that is not interior (below the first node, above the last) is constant.
template <typename T>
inline IntervalLinear<T> IntervalBetween(
  const TransferFunctionNode<T>& lower, const TransferFunctionNode<T>& upper, bool interior)
{
  IntervalLinear<T> f;
  f.ScalarBase = lower.Scalar;
  f.TauBase = lower.Tau;
  f.KappaBase = lower.Kappa;
  if (interior)
  {
    const T ds = upper.Scalar - lower.Scalar;
    if (ds > T(0))
    {
      f.KappaSlope = (upper.Kappa - f.KappaBase) / ds;
      f.TauSlope = (upper.Tau - f.TauBase) / ds;
    }
  }
  return f;
}

template <typename T>
inline IntervalLinear<T> IntervalFunctions(const TransferFunctionView<T>& tf, int k)
{
  const int n = tf.NumberOfNodes;
  if (n == 0)
  {
    return IntervalLinear<T>();
  }
  const int i0 = std::min(std::max(k, 0), n - 1);
  const bool interior = k >= 0 && k < n - 1;
  const TransferFunctionNode<T> lower = LoadNode(tf, i0);
  return IntervalBetween(lower, interior ? LoadNode(tf, k + 1) : lower, interior);
}

/**
 * The interval K in [-1, n - 1] that a piece walk is in, with its two nodes
 * (Lower = node max(K, 0), Upper = node min(K + 1, n - 1)): a step to the next
 * interval loads one node, the next monotone part starts from where the last ended
 * (CursorStartsAt) instead of searching, and CursorInterval is IntervalFunctions(K).
 */
template <typename T>
struct IntervalCursor
{
  int K = -1;
  TransferFunctionNode<T> Lower;
  TransferFunctionNode<T> Upper;
};

template <typename T>
inline IntervalCursor<T> CursorAt(const TransferFunctionView<T>& tf, int k)
{
  IntervalCursor<T> cursor;
  cursor.K = k;
  if (tf.NumberOfNodes > 0)
  {
    cursor.Lower = LoadNode(tf, std::max(k, 0));
    cursor.Upper = LoadNode(tf, std::min(k + 1, tf.NumberOfNodes - 1));
  }
  return cursor;
}

/// Whether IntervalStartingAt(tf, s, increasing) is the cursor's interval (it is the
/// only interval that satisfies both tests, the nodes being sorted).
template <typename T>
inline bool CursorStartsAt(
  const TransferFunctionView<T>& tf, const IntervalCursor<T>& cursor, T s, bool increasing)
{
  const bool lowerOk =
    cursor.K < 0 || (increasing ? cursor.Lower.Scalar <= s : cursor.Lower.Scalar < s);
  const bool upperOk = cursor.K + 1 >= tf.NumberOfNodes ||
    (increasing ? s < cursor.Upper.Scalar : s <= cursor.Upper.Scalar);
  return lowerOk && upperOk;
}

template <typename T>
inline IntervalLinear<T> CursorInterval(const TransferFunctionView<T>& tf, const IntervalCursor<T>& cursor)
{
  return IntervalBetween(cursor.Lower, cursor.Upper, cursor.K >= 0 && cursor.K < tf.NumberOfNodes - 1);
}

/// Move the cursor to the next interval up (increasing) or down, loading one node.
template <typename T>
inline void StepCursor(const TransferFunctionView<T>& tf, IntervalCursor<T>& cursor, bool increasing)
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
  const TransferFunctionNode<T> next = LoadNode(
    tf, increasing ? std::min(cursor.K + 1, tf.NumberOfNodes - 1) : std::max(cursor.K, 0));
  if (increasing)
  {
    cursor.Upper = next;
  }
  else
  {
    cursor.Lower = next;
  }
}

/// Evaluate the transfer function at s (right-continuous at steps).
template <typename T>
inline void EvaluateTransferFunction(const TransferFunctionView<T>& tf, T s, Vec3<T>& kappa, T& tau)
{
  const IntervalLinear<T> f = IntervalFunctions(tf, IntervalStartingAt(tf, s, true));
  kappa = f.Kappa(s);
  tau = std::max(f.Tau(s), T(0));
}

//------------------------------------------------------------------------------
// Integration of one piece (f monotone, one transfer-function interval)
//------------------------------------------------------------------------------

/// Colour (premultiplied RGB) and transmittance of a ray piece.
template <typename T>
struct PieceResult
{
  Vec3<T> Color = Vec3<T>(T(0));
  T Transmittance = T(1);
};

/// Front-to-back compositing: what lies behind is seen through the front's transmittance.
template <typename T>
inline void CompositeFrontToBack(PieceResult<T>& front, const PieceResult<T>& back)
{
  front.Color += front.Transmittance * back.Color;
  front.Transmittance *= back.Transmittance;
}

/// Gauss-Legendre rule on [-1,1] (generated by Newton on P_n, not typed in).
struct HEXVOLUME_EXPORT GaussLegendreRule
{
  std::vector<double> Nodes;
  std::vector<double> Weights;
  explicit GaussLegendreRule(int n);
};

/// Cached rules for n = 1..kMaxQuadratureOrder.
constexpr int kMaxQuadratureOrder = 16;
HEXVOLUME_EXPORT const GaussLegendreRule& GetGaussLegendreRule(int n);

/// The optical depth from the front of a piece to x (x = lambda - la), e the extinction's
/// coefficients in x: L times the integral of the cubic e (exact).
template <typename T>
inline T DepthTo(const T e[4], T x, T L)
{
  return L * x * (e[0] + x * (e[1] / T(2) + x * (e[2] / T(3) + x * e[3] / T(4))));
}

/// The extinction along the piece from la, in x = lambda - la: e0 + e1 x + e2 x^2 + e3 x^3.
template <typename T>
inline void ExtinctionCoefficients(const T g[4], const IntervalLinear<T>& tfi, T e[4])
{
  e[0] = tfi.TauBase + tfi.TauSlope * (g[0] - tfi.ScalarBase);
  e[1] = tfi.TauSlope * g[1];
  e[2] = tfi.TauSlope * g[2];
  e[3] = tfi.TauSlope * g[3];
}

/// The colour of the n-point rule over a piece of parameter length h, x = lambda - la:
/// g the cubic and e the extinction's coefficients in x (times L for depth).
template <typename T>
inline Vec3<T> QuadratureColor(const T g[4], const T e[4], T h, T L, const IntervalLinear<T>& tfi, int n,
  const T* nodes, const T* weights)
{
  Vec3<T> color(T(0));
  for (int i = 0; i < n; ++i)
  {
    const T x = T(0.5) * h * (nodes[i] + T(1));
    const T s = EvaluateCubic(g, x);
    const T tau = std::max(e[0] + x * (e[1] + x * (e[2] + x * e[3])), T(0));
    const T depthToX = DepthTo(e, x, L);
    color += (T(0.5) * h * L * weights[i] * tau * std::exp(-std::max(depthToX, T(0)))) * tfi.Kappa(s);
  }
  return color;
}

/**
 * One Gauss-Legendre rule over a piece: lambda in [la, lb] of a segment of world
 * length L, scalar f = cubic c, transfer-function interval `tfi`. tau(f(lambda)) is a
 * cubic in lambda, so the optical depth is an exact quartic; the colour integral uses
 * the n-point rule (`nodes`, `weights` on [-1,1]). Accurate while the piece's optical
 * depth stays below about n / 2 (see IntegratePieceQuadrature).
 */
template <typename T>
inline PieceResult<T> IntegrateSubPieceQuadrature(const T c[4], T la, T lb, T L,
  const IntervalLinear<T>& tfi, int n, const T* nodes, const T* weights)
{
  PieceResult<T> result;
  const T h = lb - la;
  if (!(h > T(0)))
  {
    return result;
  }
  T g[4];
  ShiftCubic(c, la, g);
  T e[4];
  ExtinctionCoefficients(g, tfi, e);
  result.Transmittance = std::exp(-std::max(DepthTo(e, h, L), T(0)));
  if (tfi.TauBase == T(0) && tfi.TauSlope == T(0))
  {
    return result; // zero extinction: no emission, no quadrature
  }
  result.Color = QuadratureColor(g, e, h, L, tfi, n, nodes, weights);
  return result;
}

/// Transmittance below which a quadrature piece stops: nothing behind can show.
constexpr double kNegligibleTransmittance = 1e-7;
/// Most sub-pieces one piece is cut into.
constexpr int kMaxQuadratureSubPieces = 4096;

/// Equal sub-pieces that keep each quadrature piece's optical depth below about n / 2.
template <typename T>
inline int QuadratureSubPieces(const T c[4], T la, T lb, T L, const IntervalLinear<T>& tfi, int n)
{
  const T tauMax = std::max(std::max(tfi.Tau(EvaluateCubic(c, la)), tfi.Tau(EvaluateCubic(c, lb))), T(0));
  const T pieces = std::ceil(tauMax * L * (lb - la) / (T(0.5) * T(n)));
  return pieces > T(1) ? static_cast<int>(std::min(pieces, T(kMaxQuadratureSubPieces))) : 1;
}

/// The n-point rule on each of `count` equal sub-pieces of [la, lb], composited front to
/// back until the transmittance is negligible.
template <typename T>
inline PieceResult<T> IntegrateSubPiecesQuadrature(const T c[4], T la, T lb, T L,
  const IntervalLinear<T>& tfi, int count, int n, const T* nodes, const T* weights)
{
  PieceResult<T> result;
  const T h = lb - la;
  for (int k = 0; k < count && result.Transmittance > T(kNegligibleTransmittance); ++k)
  {
    const T a = la + h * T(k) / T(count);
    const T b = k + 1 == count ? lb : la + h * T(k + 1) / T(count);
    CompositeFrontToBack(result, IntegrateSubPieceQuadrature(c, a, b, L, tfi, n, nodes, weights));
  }
  return result;
}

/**
 * Quadrature integration of a piece (Miranda & Celes, "Accurate volume rendering of unstructured hexahedral meshes";
 * docs/hexahedral-ray-casting.md). exp(-depth) is resolved by an
 * n-point rule only while the optical depth stays below about n / 2, so a thicker
 * piece (dense media, sharp opacity, large cells) is cut into equal sub-pieces each of
 * depth at most n / 2 (tau is monotone over a piece, so its largest value is at an
 * end), composited front to back until the transmittance is negligible.
 */
template <typename T>
inline PieceResult<T> IntegratePieceQuadrature(const T c[4], T la, T lb, T L,
  const IntervalLinear<T>& tfi, int n, const T* nodes, const T* weights)
{
  if (!(lb - la > T(0)))
  {
    return PieceResult<T>();
  }
  const int count = QuadratureSubPieces(c, la, lb, L, tfi, n);
  return IntegrateSubPiecesQuadrature(c, la, lb, L, tfi, count, n, nodes, weights);
}

//------------------------------------------------------------------------------
// Error control (docs/error-control.md)
//------------------------------------------------------------------------------

/// Most sub-pieces an error-controlled piece is cut into (chords), and most halvings
/// of an error-controlled quadrature piece.
constexpr int kMaxControlledSubPieces = 64;
constexpr int kMaxQuadratureRefinements = 6;

/**
 * The largest difference between two piece results, over the colour channels and the
 * transmittance: how far apart they are in the premultiplied RGBA image, seen with
 * nothing in front (the transmittance's difference reaches the pixel through
 * whatever lies behind, at most 1 per channel).
 */
template <typename T>
inline T PieceDifference(const PieceResult<T>& a, const PieceResult<T>& b)
{
  const Vec3<T> dc = glm::abs(a.Color - b.Color);
  return std::max(std::max(dc.x, dc.y), std::max(dc.z, std::abs(a.Transmittance - b.Transmittance)));
}

/**
 * How much a piece's result moves per unit of scalar error and of world length: in
 * interval `tfi` (kappa, tau linear in s), with tau at most tauMax and kappa at most
 * kappaMax over the piece, a scalar off by at most delta over a length D changes the
 * colour and the transmittance by at most delta D ScalarSensitivity (delta the mean
 * of the error along the piece, to first order)
 * (docs/error-control.md, section 2).
 */
template <typename T>
inline T ScalarSensitivity(const IntervalLinear<T>& tfi, T tauMax, T kappaMax)
{
  const Vec3<T> ks = glm::abs(tfi.KappaSlope);
  const T kappaSlope = std::max(ks.x, std::max(ks.y, ks.z));
  return kappaSlope * tauMax + std::abs(tfi.TauSlope) * (T(1) + T(2) * kappaMax);
}

/**
 * The error a piece may make (docs/error-control.md, section 1): a share spread along
 * the ray (errorPerLength per unit of world length, seen through the transmittance in
 * front) plus a share in proportion to the piece's opacity (the opacities of a ray's
 * pieces, each seen through its front transmittance, sum to at most 1).
 */
template <typename T>
inline T PieceBudget(T errorPerLength, T errorPerOpacity, T length, T opacity, T frontTransmittance)
{
  return errorPerLength * length / std::max(frontTransmittance, T(1e-30)) + errorPerOpacity * opacity;
}

/// The scalar error allowed along a piece of world length `length`: its budget over
/// the piece's sensitivity.
template <typename T>
inline T AllowedScalarDeviation(T budget, T length, T sensitivity)
{
  return sensitivity > T(0) && length > T(0) ? budget / (length * sensitivity) : T(1e30);
}

/**
 * Equal sub-pieces (in lambda) of [la, lb] whose chords stay within `allowed` of the
 * cubic on average: a chord over a length h is off by at most x (h - x) max|f''| / 2 at
 * x, h^2 max|f''| / 12 on average (the piece's error is, to first order, the integral of
 * the deviation times the sensitivity), and f'' is linear, so its largest magnitude is
 * at an end.
 */
template <typename T>
inline int ChordSubPieces(const T c[4], T la, T lb, T allowed)
{
  const T f2 = std::max(std::abs(T(2) * c[2] + T(6) * c[3] * la), std::abs(T(2) * c[2] + T(6) * c[3] * lb));
  const T n = std::ceil((lb - la) * std::sqrt(f2 / (T(12) * allowed)));
  return n > T(1) ? static_cast<int>(std::min(n, T(kMaxControlledSubPieces))) : 1;
}

/// (n!)^4 / ((2n + 1) ((2n)!)^2): the n-point Gauss-Legendre rule's error on [0, h] is
/// at most h M times this, M the integrand's largest modulus on the complex disk of
/// radius h about any point of [0, h] (QuadratureErrorBound).
HEXVOLUME_EXPORT double GaussLegendreErrorFactor(int n);

/**
 * A bound on the colour error of the n-point rule on `count` equal sub-pieces of the
 * monotone piece [la, lb] (docs/error-control.md, section 3), `factor` being
 * GaussLegendreErrorFactor(n). The rule's error on a sub-piece of length h is
 * h^(2n+1) (n!)^4 / ((2n+1) ((2n)!)^3) |F^(2n)| somewhere in it, and by Cauchy's estimate
 * |F^(2n)| <= (2n)! M / rho^(2n) with M the modulus of F = L tau kappa exp(-D) on the
 * disk of radius rho about that point. In x = lambda - la, tau, kappa and the depth D are
 * polynomials (ExtinctionCoefficients, the cubic's shift), so on |z| <= R their moduli are
 * at most those of their coefficients' absolute values at R (|exp(-D)| <= exp(|D|)); every
 * sub-piece's disk lies within R = (lb - la) + rho. Taken with rho = 2h (4^-n times the
 * factor: smaller than rho = h's while a sub-piece's depth is below about 2.7, as the
 * depth-limited sub-pieces of n >= 4 are); summed over the sub-pieces.
 */
template <typename T>
inline T QuadratureErrorBound(const T c[4], T la, T lb, T L, const IntervalLinear<T>& tfi, int count, int n,
  T factor)
{
  T g[4], e[4];
  ShiftCubic(c, la, g);
  ExtinctionCoefficients(g, tfi, e);
  const T absE[4] = { std::abs(e[0]), std::abs(e[1]), std::abs(e[2]), std::abs(e[3]) };
  const Vec3<T> k0 = tfi.Kappa(g[0]);
  const T h = (lb - la) / T(count);
  auto majorant = [&](T R) {
    const T sHat = R * (std::abs(g[1]) + R * (std::abs(g[2]) + R * std::abs(g[3])));
    const T tauHat = absE[0] + R * (absE[1] + R * (absE[2] + R * absE[3]));
    const T kappaHat = std::max(std::max(std::abs(k0.x) + std::abs(tfi.KappaSlope.x) * sHat,
                                  std::abs(k0.y) + std::abs(tfi.KappaSlope.y) * sHat),
      std::abs(k0.z) + std::abs(tfi.KappaSlope.z) * sHat);
    return L * tauHat * kappaHat * std::exp(DepthTo(absE, R, L));
  };
  return T(count) * h * factor * majorant(lb - la + T(2) * h) / std::pow(T(4), T(n));
}

/**
 * Quadrature to a budget (`lengthBudget`, the share spread along the ray, plus
 * `errorPerOpacity` times the piece's opacity): where QuadratureErrorBound is within it,
 * the piece is integrated on its depth-limited sub-pieces with the n-point rule alone;
 * otherwise also with the rule of `estimateOrder` < n points (half the order), and if
 * the two agree within the budget, the n-point result is kept (the lower order's error
 * bounds it). Otherwise the sub-pieces are halved until two successive results are
 * within `budget` (the finer is kept), at most kMaxQuadratureRefinements times. The
 * passes are one loop around one application of a rule, as in the shader (where each
 * inlined copy of the rule costs time in every lane).
 */
template <typename T>
inline PieceResult<T> IntegratePieceQuadratureControlled(const T c[4], T la, T lb, T L,
  const IntervalLinear<T>& tfi, int n, const T* nodes, const T* weights, int estimateOrder,
  const T* estimateNodes, const T* estimateWeights, T lengthBudget, T errorPerOpacity)
{
  if (!(lb - la > T(0)))
  {
    return PieceResult<T>();
  }
  int count = QuadratureSubPieces(c, la, lb, L, tfi, n);
  PieceResult<T> result;
  T budget = T(0);
  bool estimate = false;
  int refinements = 0;
  for (int pass = 0; pass < 2 + kMaxQuadratureRefinements; ++pass)
  {
    const PieceResult<T> r = IntegrateSubPiecesQuadrature(c, la, lb, L, tfi, count, estimate ? estimateOrder : n,
      estimate ? estimateNodes : nodes, estimate ? estimateWeights : weights);
    if (pass == 0)
    {
      result = r;
      if (tfi.TauBase == T(0) && tfi.TauSlope == T(0))
      {
        break;
      }
      // The optical depth is exact, so the opacity share of the budget is known here.
      budget = lengthBudget + errorPerOpacity * (T(1) - result.Transmittance);
      if (QuadratureErrorBound(c, la, lb, L, tfi, count, n, T(GaussLegendreErrorFactor(n))) <= budget)
      {
        break;
      }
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
      const T difference = PieceDifference(result, r);
      result = r;
      if (difference <= budget)
      {
        break;
      }
    }
    // The next pass: the estimate after the first (where there is one), else a halving.
    estimate = pass == 0 && estimateOrder < n;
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

/**
 * Partial pre-integration (Moreland & Angel, "A fast high accuracy volume renderer
 * for unstructured data"; docs/partial-pre-integration.md) of a piece of length D whose
 * extinction and colour vary linearly from front (f) to back (b); psi is
 * int_0^1 exp(-tauF D x - (tauB - tauF) D x^2 / 2) dx (exact or from the table).
 */
template <typename T>
inline PieceResult<T> PartialPreIntegration(
  const Vec3<T>& kappaF, const Vec3<T>& kappaB, T tauF, T tauB, T D, T psi)
{
  PieceResult<T> result;
  const T zeta = std::exp(-D * (tauF + tauB) * T(0.5));
  result.Color = kappaF * (T(1) - psi) + kappaB * (psi - zeta);
  result.Transmittance = zeta;
  return result;
}

/**
 * psi(a, b) = int_0^1 exp(-a x - (b - a) x^2 / 2) dx for a = tauF D >= 0, b = tauB D >= 0,
 * to about 1e-13 (adaptive Gauss-Legendre); +inf arguments give the limit 0.
 */
HEXVOLUME_EXPORT double ExactPsi(double tauFrontTimesD, double tauBackTimesD);

/**
 * Table coordinate of tau D in [0, inf): u = 1 - 1/sqrt(1 + tau D) in [0, 1), i.e.
 * gamma = tau D / (1 + tau D) (docs/partial-pre-integration.md) sampled at gamma = 1 - (1 - u)^2, which is
 * denser towards gamma = 1: there psi behaves like sqrt(1 - gamma_back), which a
 * uniform gamma grid interpolates badly (errors near 1e-2), and like (1 - u) in u.
 */
template <typename T>
inline T PsiTableCoordinate(T tauD)
{
  return T(1) - T(1) / std::sqrt(T(1) + tauD);
}

/// tau D of table coordinate u (inverse of PsiTableCoordinate; u = 1 is infinity).
inline double PsiTableTauD(double u)
{
  return u >= 1.0 ? std::numeric_limits<double>::infinity() : 1.0 / ((1.0 - u) * (1.0 - u)) - 1.0;
}

/**
 * Bilinear lookup in a psi table of size x size entries sampled at u = i/(size-1)
 * (row index = back, column = front), with the lookup done by hand so that it takes
 * the same steps on the CPU and in the shader (no hardware filtering precision).
 */
template <typename T>
inline T LookupPsi(const float* table, int size, T tauFrontTimesD, T tauBackTimesD)
{
  const T scale = T(size - 1);
  const T gf = PsiTableCoordinate(std::max(tauFrontTimesD, T(0))) * scale;
  const T gb = PsiTableCoordinate(std::max(tauBackTimesD, T(0))) * scale;
  const int i0 = std::min(static_cast<int>(gf), size - 2);
  const int j0 = std::min(static_cast<int>(gb), size - 2);
  const T u = gf - T(i0);
  const T v = gb - T(j0);
  const T p00 = T(table[j0 * size + i0]);
  const T p10 = T(table[j0 * size + i0 + 1]);
  const T p01 = T(table[(j0 + 1) * size + i0]);
  const T p11 = T(table[(j0 + 1) * size + i0 + 1]);
  return (T(1) - v) * ((T(1) - u) * p00 + u * p10) + v * ((T(1) - u) * p01 + u * p11);
}

//------------------------------------------------------------------------------
// Splitting a segment and integrating it piece by piece
//------------------------------------------------------------------------------

enum class IntegrationMethod
{
  Quadrature = 0,
  AdaptiveLinear = 1
};

/// What IntegrateSegment needs besides the cubic: how to integrate a piece.
template <typename T>
struct SegmentIntegrator
{
  IntegrationMethod Method = IntegrationMethod::Quadrature;
  int QuadratureOrder = 4;
  const T* Nodes = nullptr;   // Gauss-Legendre nodes on [-1,1], QuadratureOrder of them
  const T* Weights = nullptr;
  /// Error control's estimate for Quadrature: the rule of half the order (EstimateOrder
  /// = max(QuadratureOrder / 2, 1) points; none: refinement only).
  int EstimateOrder = 0;
  const T* EstimateNodes = nullptr;
  const T* EstimateWeights = nullptr;
  const float* PsiTable = nullptr; // AdaptiveLinear with a table; nullptr: exact psi
  int PsiTableSize = 0;
  /// Error control: the error the ray may gather per unit of world length (0: none,
  /// the fixed rule and whole chords), and the ray's transmittance in front of the
  /// segment (docs/error-control.md).
  T ErrorPerLength = T(0);
  T ErrorPerOpacity = T(0); // the share of the budget in proportion to opacity (PieceBudget)
  T FrontTransmittance = T(1);
};

/// The chord's piece from its end values, partial pre-integration.
template <typename T>
inline PieceResult<T> LinearPieceFromEnds(const Vec3<T>& kappaF, const Vec3<T>& kappaB, T tauF, T tauB, T D,
  const SegmentIntegrator<T>& integrator)
{
  if (tauF == T(0) && tauB == T(0))
  {
    return PieceResult<T>();
  }
  const T psi = integrator.PsiTable
    ? LookupPsi(integrator.PsiTable, integrator.PsiTableSize, tauF * D, tauB * D)
    : T(ExactPsi(double(tauF * D), double(tauB * D)));
  return PartialPreIntegration(kappaF, kappaB, tauF, tauB, D, psi);
}

/// Adaptive linear: f taken linear over [la, lb] (its chord), partial pre-integration.
template <typename T>
inline PieceResult<T> IntegratePieceLinear(const T c[4], T la, T lb, T L, const IntervalLinear<T>& tfi,
  const SegmentIntegrator<T>& integrator)
{
  const T sF = EvaluateCubic(c, la);
  const T sB = EvaluateCubic(c, lb);
  return LinearPieceFromEnds(tfi.Kappa(sF), tfi.Kappa(sB), std::max(tfi.Tau(sF), T(0)), std::max(tfi.Tau(sB), T(0)),
    L * (lb - la), integrator);
}

/**
 * Adaptive linear to a budget: the piece is cut into ChordSubPieces, so that each
 * chord is within the scalar error the ray's budget allows here, and each sub-piece
 * is pre-integrated (both shares of the budget at once; a piece that needs no cut is
 * the whole chord, integrated from the end values at hand).
 */
template <typename T>
inline PieceResult<T> IntegratePieceLinearControlled(const T c[4], T la, T lb, T L, const IntervalLinear<T>& tfi,
  const SegmentIntegrator<T>& integrator, T frontTransmittance)
{
  const T sF = EvaluateCubic(c, la);
  const T sB = EvaluateCubic(c, lb);
  const T tauF = std::max(tfi.Tau(sF), T(0));
  const T tauB = std::max(tfi.Tau(sB), T(0));
  const T tauMax = std::max(tauF, tauB);
  if (!(tauMax > T(0)))
  {
    return PieceResult<T>(); // tau is monotone over the piece: zero at both ends, zero
  }
  const Vec3<T> kF = tfi.Kappa(sF);
  const Vec3<T> kB = tfi.Kappa(sB);
  const T kappaMax = std::max(std::max(std::max(kF.x, kF.y), kF.z), std::max(std::max(kB.x, kB.y), kB.z));
  const T D = L * (lb - la);
  const T sensitivity = ScalarSensitivity(tfi, tauMax, kappaMax);
  // The chord's opacity for the opacity share: the shader runs this for every piece
  // anyway (llvmpipe runs both sides of a branch), so it is not put behind a first
  // test with the length share alone (which gives the same count wherever it gives 1).
  const T opacity = T(1) - std::exp(-D * (tauF + tauB) * T(0.5));
  const T budget = PieceBudget(integrator.ErrorPerLength, integrator.ErrorPerOpacity, D, opacity, frontTransmittance);
  const int count = ChordSubPieces(c, la, lb, AllowedScalarDeviation(budget, D, sensitivity));
  // Sub-pieces share their ends: each end is evaluated once, and the chord is
  // integrated in one place (one copy in the shader).
  PieceResult<T> result;
  const T h = lb - la;
  T front = la;
  Vec3<T> kFront = kF;
  T tauFront = tauF;
  for (int k = 0; k < count && result.Transmittance > T(kNegligibleTransmittance); ++k)
  {
    const T back = k + 1 == count ? lb : la + h * T(k + 1) / T(count);
    Vec3<T> kBack = kB;
    T tauBack = tauB;
    if (k + 1 < count)
    {
      const T s = EvaluateCubic(c, back);
      kBack = tfi.Kappa(s);
      tauBack = std::max(tfi.Tau(s), T(0));
    }
    CompositeFrontToBack(result, LinearPieceFromEnds(kFront, kBack, tauFront, tauBack, L * (back - front), integrator));
    front = back;
    kFront = kBack;
    tauFront = tauBack;
  }
  return result;
}

/// One piece with the integrator's method; `frontTransmittance` is the ray's in front
/// of the piece (used by error control only).
template <typename T>
inline PieceResult<T> IntegratePiece(const T c[4], T la, T lb, T L, const IntervalLinear<T>& tfi,
  const SegmentIntegrator<T>& integrator, T frontTransmittance = T(1))
{
  const bool controlled = integrator.ErrorPerLength > T(0) || integrator.ErrorPerOpacity > T(0);
  if (integrator.Method == IntegrationMethod::Quadrature)
  {
    if (controlled)
    {
      const T lengthBudget = PieceBudget(integrator.ErrorPerLength, T(0), L * (lb - la), T(0), frontTransmittance);
      const bool estimate = integrator.EstimateNodes && integrator.EstimateOrder > 0;
      return IntegratePieceQuadratureControlled(c, la, lb, L, tfi, integrator.QuadratureOrder, integrator.Nodes,
        integrator.Weights, estimate ? integrator.EstimateOrder : integrator.QuadratureOrder,
        integrator.EstimateNodes, integrator.EstimateWeights, lengthBudget, integrator.ErrorPerOpacity);
    }
    return IntegratePieceQuadrature(
      c, la, lb, L, tfi, integrator.QuadratureOrder, integrator.Nodes, integrator.Weights);
  }
  if (controlled)
  {
    return IntegratePieceLinearControlled(c, la, lb, L, tfi, integrator, frontTransmittance);
  }
  return IntegratePieceLinear(c, la, lb, L, tfi, integrator);
}

/**
 * Visit the pieces of one monotone part [la, lb] of the cubic: walk the
 * transfer-function nodes crossed between f(la) and f(lb) in ray order and call
 * visit(start, end, k) for each piece, k being its transfer-function interval.
 * Coincident nodes (steps) give zero-length pieces, which are visited too.
 * `cursor` carries the interval from one part to the next: the first part (`first`)
 * searches for its interval, a later one only where the cursor is not already there
 * (f(la) is the previous part's f(lb); only ties with a node differ).
 */
template <typename T, typename Visitor>
inline void ForEachMonotonePiece(const T c[4], T la, T lb, const TransferFunctionView<T>& tf,
  bool first, IntervalCursor<T>& cursor, Visitor&& visit)
{
  const T fa = EvaluateCubic(c, la);
  const T fb = EvaluateCubic(c, lb);
  const bool increasing = fb >= fa;
  if (first || !CursorStartsAt(tf, cursor, fa, increasing))
  {
    cursor = CursorAt(tf, IntervalStartingAt(tf, fa, increasing));
  }
  T start = la;
  const int n = tf.NumberOfNodes;
  // Increasing: nodes K+1, K+2, ... with f(la) < node < f(lb) (node > f(la) by the
  // choice of K); decreasing: nodes K, K-1, ... with f(lb) < node < f(la). One loop for
  // both directions, so that the shader's lanes going up and down run it together, and
  // one visit in it, the part's last piece (to lb) its last pass: the shader inlines
  // the visit (the piece's integration) once, not twice.
  for (bool last = false; !last;)
  {
    last = !(increasing ? (cursor.K + 1 < n && cursor.Upper.Scalar < fb)
                        : (cursor.K >= 0 && cursor.Lower.Scalar > fb));
    T end = lb;
    if (!last)
    {
      const T node = increasing ? cursor.Upper.Scalar : cursor.Lower.Scalar;
      end = std::max(start, FindCubicCrossing(c, la, lb, fa, fb, node));
    }
    visit(start, end, cursor.K);
    start = end;
    if (!last)
    {
      StepCursor(tf, cursor, increasing);
    }
  }
}

/**
 * The interval where the last segment of a ray ended, carried to the ray's next
 * segment (the shader's SegmentCursor, one per invocation): the next cell starts at
 * about the same scalar, so mostly in the same interval, which CursorStartsAt confirms
 * without a search. A hint only: the pieces are the same with or without it.
 */
template <typename T>
struct SegmentCursor
{
  IntervalCursor<T> Cursor;
  bool Set = false;
};

/**
 * Visit the pieces of a whole cell segment (lambda in [0,1]) in ray order: split at
 * the critical points of the cubic (monotone parts), then at every transfer-function
 * node crossed. `carried` (optional) is the ray's SegmentCursor.
 */
template <typename T, typename Visitor>
inline void ForEachPiece(const T c[4], const TransferFunctionView<T>& tf, Visitor&& visit,
  SegmentCursor<T>* carried = nullptr)
{
  T critical[2];
  const int nc = CubicCriticalPoints(c, critical);
  SegmentCursor<T> local;
  SegmentCursor<T>& segment = carried ? *carried : local;
  T start = T(0);
  for (int i = 0; i <= nc; ++i)
  {
    const T end = i < nc ? critical[i] : T(1);
    ForEachMonotonePiece(c, start, end, tf, i == 0 && !segment.Set, segment.Cursor, visit);
    start = end;
  }
  segment.Set = true;
}

/**
 * Integrate a whole cell segment of world length L whose scalar is the cubic c over
 * lambda in [0,1], piece by piece (ForEachPiece), with the chosen method; `carried`
 * (optional) is the ray's SegmentCursor, passed from segment to segment. The GLSL
 * IntegrateSegment runs the same loops inline, with its SegmentCursor a global.
 */
template <typename T>
inline PieceResult<T> IntegrateSegment(const T c[4], T L, const TransferFunctionView<T>& tf,
  const SegmentIntegrator<T>& integrator, SegmentCursor<T>* carried = nullptr)
{
  PieceResult<T> acc;
  if (tf.NumberOfNodes == 0 || !(L > T(0)))
  {
    return acc;
  }
  ForEachPiece(
    c, tf,
    [&](T la, T lb, int k) {
      CompositeFrontToBack(acc,
        IntegratePiece(c, la, lb, L, IntervalFunctions(tf, k), integrator,
          integrator.FrontTransmittance * acc.Transmittance));
    },
    carried);
  return acc;
}

//------------------------------------------------------------------------------
// Blend modes other than composite (docs/blend-modes.md)
//------------------------------------------------------------------------------

/// The smallest and largest value of the cubic over [0, 1]: at an end or a critical point.
template <typename T>
inline void CubicRange(const T c[4], T& lo, T& hi)
{
  const T f1 = EvaluateCubic(c, T(1));
  lo = std::min(c[0], f1);
  hi = std::max(c[0], f1);
  T critical[2];
  const int nc = CubicCriticalPoints(c, critical);
  for (int i = 0; i < nc; ++i)
  {
    const T f = EvaluateCubic(c, critical[i]);
    lo = std::min(lo, f);
    hi = std::max(hi, f);
  }
}

/// A surface (or a pixel) of premultiplied colour Color and opacity Alpha.
template <typename T>
struct SurfaceColor
{
  Vec3<T> Color = Vec3<T>(T(0));
  T Alpha = T(0);
};

/// The opacity function's value at s, clamp(u tau(s), 0, 1) (the opacity of the
/// non-composite modes), and the premultiplied colour of a surface of that opacity.
template <typename T>
inline SurfaceColor<T> ValueColor(const TransferFunctionView<T>& tf, T s, T unitDistance)
{
  const IntervalLinear<T> tfi = IntervalFunctions(tf, IntervalStartingAt(tf, s, true));
  SurfaceColor<T> surface;
  surface.Alpha = std::min(std::max(unitDistance * tfi.Tau(s), T(0)), T(1));
  surface.Color = surface.Alpha * tfi.Kappa(s);
  return surface;
}

/// The integral over lambda in [la, lb] of tau(s) s, s = c(lambda): tau is linear in s
/// within the interval, so the integrand is of degree 6, which the 4-point
/// Gauss-Legendre rule integrates exactly.
template <typename T>
inline T WeightedScalarIntegral(const T c[4], T la, T lb, const IntervalLinear<T>& tfi)
{
  static const T nodes[4] = { T(0.0694318442029737), T(0.330009478207572), T(0.669990521792428),
    T(0.930568155797026) };
  static const T weights[4] = { T(0.173927422568727), T(0.326072577431273), T(0.326072577431273),
    T(0.173927422568727) };
  T sum = T(0);
  for (int i = 0; i < 4; ++i)
  {
    const T s = EvaluateCubic(c, la + (lb - la) * nodes[i]);
    sum += weights[i] * tfi.Tau(s) * s;
  }
  return (lb - la) * sum;
}

/// The part [enter, leave] of the monotone piece [la, lb] where the scalar is in
/// [lo, hi]; false if there is none.
template <typename T>
inline bool ClipToScalarRange(const T c[4], T la, T lb, T lo, T hi, T& enter, T& leave)
{
  const T fa = EvaluateCubic(c, la);
  const T fb = EvaluateCubic(c, lb);
  const bool increasing = fb >= fa;
  const T sLow = std::min(fa, fb);
  const T sHigh = std::max(fa, fb);
  if (sHigh < lo || sLow > hi)
  {
    return false;
  }
  // Where the clipped part has its low and its high scalar.
  const T atLow = sLow >= lo ? (increasing ? la : lb) : FindCubicCrossing(c, la, lb, fa, fb, lo);
  const T atHigh = sHigh <= hi ? (increasing ? lb : la) : FindCubicCrossing(c, la, lb, fa, fb, hi);
  enter = increasing ? atLow : atHigh;
  leave = increasing ? atHigh : atLow;
  return leave > enter;
}

/**
 * The moments of a cell segment of world length L for average and additive blending:
 * moments[0] += the integral of tau(s) s over the world length, moments[1] += the
 * length; with a `range` (average), both only where the scalar is in [range[0],
 * range[1]]. The GLSL IntegrateSegment computes them in these modes (its VisitPiece).
 */
template <typename T>
inline void SegmentMoments(const T c[4], T L, const TransferFunctionView<T>& tf, const T* range, T moments[2])
{
  if (tf.NumberOfNodes == 0 || !(L > T(0)))
  {
    return;
  }
  ForEachPiece(c, tf, [&](T la, T lb, int k) {
    T enter = la, leave = lb;
    if (range && !ClipToScalarRange(c, la, lb, range[0], range[1], enter, leave))
    {
      return;
    }
    if (leave > enter)
    {
      moments[0] += L * WeightedScalarIntegral(c, enter, leave, IntervalFunctions(tf, k));
      moments[1] += L * (leave - enter);
    }
  });
}

/// Iso-values, ascending, without repeats.
template <typename T>
struct IsoValuesView
{
  int NumberOfValues = 0;
  const T* Values = nullptr;
};

/// The iso-value interval of s: the number of values <= s.
template <typename T>
inline int IsoIndex(const IsoValuesView<T>& iso, T s)
{
  int index = 0;
  for (int i = 0; i < iso.NumberOfValues; ++i)
  {
    index += iso.Values[i] <= s ? 1 : 0;
  }
  return index;
}

/// Surfaces unlit: the colour a surface of emitted colour kappa at lambda shows.
template <typename T>
struct Unlit
{
  Vec3<T> operator()(const Vec3<T>& kappa, T) const { return kappa; }
};

/// The field went from iso-value interval `index` to `target` over the monotone piece
/// [la, lb] of the cubic c (la = lb: a jump): each value passed is a surface,
/// composited front to back in the order passed; shade(kappa, lambda) lights it where
/// it is crossed (the shader's ShadedKappa).
template <typename T, typename Shade = Unlit<T>>
inline void CrossIsoValues(const IsoValuesView<T>& iso, const TransferFunctionView<T>& tf, T unitDistance,
  int& index, int target, const T c[4], T la, T lb, PieceResult<T>& acc, const Shade& shade = Shade())
{
  while (index != target && acc.Transmittance > T(0))
  {
    const T v = iso.Values[index < target ? index : index - 1];
    index += index < target ? 1 : -1;
    SurfaceColor<T> surface = ValueColor(tf, v, unitDistance);
    const T lambda = lb > la ? FindCubicCrossing(c, la, lb, EvaluateCubic(c, la), EvaluateCubic(c, lb), v) : la;
    surface.Color = surface.Alpha > T(0) ? surface.Alpha * shade(surface.Color / surface.Alpha, lambda) : Vec3<T>(T(0));
    acc.Color += acc.Transmittance * surface.Color;
    acc.Transmittance *= T(1) - surface.Alpha;
  }
}

/// One segment's surfaces: the field's interval changes where the segment starts (a
/// jump from where the last one ended) and at the end of each monotone piece.
template <typename T, typename Shade = Unlit<T>>
inline void CrossIsoValuesAlong(const T c[4], const IsoValuesView<T>& iso, const TransferFunctionView<T>& tf,
  T unitDistance, int& index, PieceResult<T>& acc, const Shade& shade = Shade())
{
  CrossIsoValues(iso, tf, unitDistance, index, IsoIndex(iso, c[0]), c, T(0), T(0), acc, shade);
  T critical[2];
  const int nc = CubicCriticalPoints(c, critical);
  T start = T(0);
  for (int i = 0; i <= nc; ++i)
  {
    const T end = i < nc ? critical[i] : T(1);
    CrossIsoValues(iso, tf, unitDistance, index, IsoIndex(iso, EvaluateCubic(c, end)), c, start, end, acc, shade);
    start = end;
  }
}

//------------------------------------------------------------------------------
// Shading (docs/blend-modes.md, section Shading): VTK's volume lighting model
//------------------------------------------------------------------------------

/// One light, in world coordinates, its colours scaled by its intensity.
template <typename T>
struct Light
{
  Vec3<T> Direction = Vec3<T>(T(0), T(0), T(-1)); // the way the light travels (a spot's axis)
  Vec3<T> Position = Vec3<T>(T(0));               // positional lights
  Vec3<T> Ambient = Vec3<T>(T(0));
  Vec3<T> Diffuse = Vec3<T>(T(1));
  Vec3<T> Specular = Vec3<T>(T(1));
  Vec3<T> Attenuation = Vec3<T>(T(1), T(0), T(0)); // constant, linear, quadratic
  T ConeAngle = T(180);                             // degrees; <= 90: a spot
  T Exponent = T(1);
  bool Positional = false;
};

constexpr int kMaxLights = 8;

/// The volume property's material and the renderer's lights.
template <typename T>
struct LightingModel
{
  T Ambient = T(0.1);
  T Diffuse = T(0.7);
  T Specular = T(0.2);
  T SpecularPower = T(10);
  bool TwoSided = true;
  bool Headlight = false; // one light, a headlight: VTK's default lighting
  int NumberOfLights = 0;
  Light<T> Lights[kMaxLights];
};

/// The model in another precision (the GPU's float from the CPU's double).
template <typename T, typename U>
inline LightingModel<T> CastLightingModel(const LightingModel<U>& m)
{
  LightingModel<T> out;
  out.Ambient = T(m.Ambient);
  out.Diffuse = T(m.Diffuse);
  out.Specular = T(m.Specular);
  out.SpecularPower = T(m.SpecularPower);
  out.TwoSided = m.TwoSided;
  out.Headlight = m.Headlight;
  out.NumberOfLights = m.NumberOfLights;
  for (int i = 0; i < m.NumberOfLights; ++i)
  {
    const Light<U>& l = m.Lights[i];
    Light<T>& o = out.Lights[i];
    o.Direction = Vec3<T>(l.Direction);
    o.Position = Vec3<T>(l.Position);
    o.Ambient = Vec3<T>(l.Ambient);
    o.Diffuse = Vec3<T>(l.Diffuse);
    o.Specular = Vec3<T>(l.Specular);
    o.Attenuation = Vec3<T>(l.Attenuation);
    o.ConeAngle = T(l.ConeAngle);
    o.Exponent = T(l.Exponent);
    o.Positional = l.Positional;
  }
  return out;
}

/**
 * The colour of a sample of emitted colour `kappa` lit as vtkGPUVolumeRayCastMapper
 * lights it (vtkVolumeShaderComposer's computeLighting): `normal` is the unit gradient
 * of the field in world coordinates (zero where there is none), `ray` the unit
 * direction from the eye through the sample, `position` the sample (world). With one
 * headlight, ambient * kappa + diffuse |N.L| Ld kappa + specular (V.R)^p Ls; with other
 * lights, the sum over them of their ambient, diffuse and specular terms, positional
 * lights attenuated and coned.
 */
template <typename T>
inline Vec3<T> ShadeColor(
  const LightingModel<T>& m, const Vec3<T>& kappa, const Vec3<T>& normal, const Vec3<T>& ray, const Vec3<T>& position)
{
  if (m.Headlight)
  {
    T nDotL = glm::dot(normal, -ray);
    const Vec3<T> r = glm::normalize(T(2) * nDotL * normal + ray);
    const T vDotR = glm::dot(r, -ray);
    if (nDotL < T(0) && m.TwoSided)
    {
      nDotL = -nDotL;
    }
    Vec3<T> color = m.Ambient * kappa;
    if (nDotL > T(0))
    {
      color += nDotL * m.Diffuse * m.Lights[0].Diffuse * kappa;
      color += std::pow(std::max(vDotR, T(0)), m.SpecularPower) * m.Specular * m.Lights[0].Specular;
    }
    return color;
  }
  Vec3<T> ambient(T(0)), diffuse(T(0)), specular(T(0));
  for (int i = 0; i < m.NumberOfLights; ++i)
  {
    const Light<T>& light = m.Lights[i];
    T attenuation = T(1);
    Vec3<T> toward = light.Direction; // the way the light travels at the sample
    if (light.Positional)
    {
      const Vec3<T> fromLight = position - light.Position;
      const T distance = glm::length(fromLight);
      toward = distance > T(0) ? fromLight / distance : light.Direction;
      attenuation = T(1) /
        (light.Attenuation.x + light.Attenuation.y * distance + light.Attenuation.z * distance * distance);
      if (light.ConeAngle <= T(90))
      {
        const T coneDot = glm::dot(toward, light.Direction);
        attenuation = coneDot >= std::cos(light.ConeAngle * T(0.017453292519943295))
          ? attenuation * std::pow(coneDot, light.Exponent)
          : T(0);
      }
    }
    T nDotL = glm::dot(normal, toward);
    if (nDotL < T(0) && m.TwoSided)
    {
      nDotL = -nDotL;
    }
    if (nDotL > T(0))
    {
      diffuse += std::max(T(0), attenuation * nDotL) * light.Diffuse;
      const Vec3<T> r = glm::normalize(T(2) * nDotL * normal - toward);
      T rDotV = glm::dot(ray, r);
      if (rDotV < T(0) && m.TwoSided && light.Positional)
      {
        rDotV = -rDotV;
      }
      if (rDotV > T(0))
      {
        specular += attenuation * std::pow(rDotV, m.SpecularPower) * light.Specular;
      }
    }
    ambient += light.Ambient;
  }
  return m.Ambient * ambient + m.Diffuse * diffuse * kappa + m.Specular * specular;
}

/// The world normal of the trilinear field `a` of a cell of corner coefficients `ax`
/// at parametric p: the gradient J^-T grad_p f, mapped by `normalMatrix` (the inverse
/// transpose of the model-to-world matrix) and normalized; zero where the gradient
/// vanishes or the cell is singular there.
template <typename T>
inline Vec3<T> FieldNormal(const T a[8], const Vec3<T> ax[8], const Vec3<T>& p, const Mat3<T>& normalMatrix)
{
  const Mat3<T> J = TrilinearJacobian(ax, p);
  const T det = glm::determinant(J);
  const T scale = glm::length(J[0]) * glm::length(J[1]) * glm::length(J[2]);
  if (!(std::abs(det) > T(1e-6) * scale))
  {
    return Vec3<T>(T(0));
  }
  const Vec3<T> g = normalMatrix * (glm::inverse(glm::transpose(J)) * TrilinearGradient(a, p));
  const T length = glm::length(g);
  return length > T(0) && std::isfinite(length) ? g / length : Vec3<T>(T(0));
}

//------------------------------------------------------------------------------
// Ray / bilinear patch intersection
//------------------------------------------------------------------------------

/// A ray hit on a bilinear patch: ray parameter t and patch coordinates (u, v).
template <typename T>
struct PatchHit
{
  T t;
  T u;
  T v;
};

/**
 * Intersections of the line o + t d (all t) with the bilinear patch
 * P(u,v) = (1-u)(1-v) q00 + u(1-v) q10 + (1-u)v q01 + uv q11, u, v in [0,1]
 * (widened by `slack` so that rays through shared edges are not lost to roundoff).
 * Reshetov's formulation ("Cool Patches", Ray Tracing Gems, 2019): the coplanarity of
 * the ray with the patch's u-isoline is a quadratic in u, solved without cancellation;
 * then t and v follow from the closest points of two lines. Robust for planar patches
 * (the quadratic degenerates to linear) and strongly twisted ones. Returns 0, 1 or 2
 * hits, sorted by t.
 */
template <typename T>
inline int IntersectRayBilinearPatch(const Vec3<T>& o, const Vec3<T>& d, const Vec3<T>& q00,
  const Vec3<T>& q10, const Vec3<T>& q11, const Vec3<T>& q01, T slack, PatchHit<T> hits[2])
{
  const Vec3<T> e10 = q10 - q00;
  const Vec3<T> e11 = q11 - q10;
  const Vec3<T> e00 = q01 - q00;
  const Vec3<T> qn = glm::cross(e10, q01 - q11);
  const Vec3<T> p00 = q00 - o;
  const Vec3<T> p10 = q10 - o;
  // Coplanarity of the ray with the isoline u: a + b u + c u^2 = 0.
  const T a = glm::dot(glm::cross(p00, d), e00);
  const T c = glm::dot(qn, d);
  const T b = glm::dot(glm::cross(p10, d), e11) - a - c;
  T roots[2];
  const int nroots = SolveQuadratic(c, b, a, roots);
  int count = 0;
  for (int i = 0; i < nroots; ++i)
  {
    const T u = roots[i];
    if (!(u >= -slack && u <= T(1) + slack))
    {
      continue;
    }
    const Vec3<T> pa = p00 + u * e10;                 // isoline start, relative to o
    const Vec3<T> pb = e00 + u * (e11 - e00);         // isoline direction
    const Vec3<T> n = glm::cross(d, pb);
    const T det = glm::dot(n, n);
    if (!(det > T(0)))
    {
      continue; // ray parallel to the isoline
    }
    const Vec3<T> m = glm::cross(n, pa);
    const T v = glm::dot(m, d) / det;
    if (!(v >= -slack && v <= T(1) + slack))
    {
      continue;
    }
    hits[count].t = glm::dot(m, pb) / det;
    hits[count].u = std::min(std::max(u, T(0)), T(1));
    hits[count].v = std::min(std::max(v, T(0)), T(1));
    ++count;
  }
  if (count == 2 && hits[1].t < hits[0].t)
  {
    std::swap(hits[0], hits[1]);
  }
  return count;
}

/// Point of the bilinear patch at (u, v).
template <typename T>
inline Vec3<T> BilinearPatchPoint(const Vec3<T>& q00, const Vec3<T>& q10, const Vec3<T>& q11,
  const Vec3<T>& q01, T u, T v)
{
  return (T(1) - v) * ((T(1) - u) * q00 + u * q10) + v * ((T(1) - u) * q01 + u * q11);
}

/// Unnormalised normal dP/du x dP/dv of the bilinear patch at (u, v).
template <typename T>
inline Vec3<T> BilinearPatchNormal(const Vec3<T>& q00, const Vec3<T>& q10, const Vec3<T>& q11,
  const Vec3<T>& q01, T u, T v)
{
  const Vec3<T> du = (T(1) - v) * (q10 - q00) + v * (q11 - q01);
  const Vec3<T> dv = (T(1) - u) * (q01 - q00) + u * (q11 - q10);
  return glm::cross(du, dv);
}

} // namespace vtkHexVolumeNumerics

#endif
// VTK-HeaderTest-Exclude: vtkHexVolumeNumerics.h
