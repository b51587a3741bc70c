// The reference renderer's blend modes (docs/blend-modes.md) against closed forms.
// Meshes of axis-aligned box cells, where the exact field along a ray is, in each cell,
// a polynomial of degree <= 3 in the length along the ray, expanded here from the
// field's trilinear coefficients:
// - a 2x2x2 box with s linear along x;
// - two cells along x whose shared face carries the maximum (a value just below it
//   lies between the samples a uniform 8-step march would take);
// - one cell with s = 0.1 + 2.4 xyz, whose cubic has an interior maximum along oblique
//   rays (seen from outside, where the cubic's critical point is a probe, and from a
//   camera inside the cell, where the extremum is found by refinement);
// - three cells along x with cell scalars (jumps at the faces);
// - two cells along x with a gap between them (the iso-value index restarts behind it).
// Per pixel the truth is computed from these polynomials: extrema at the ends or the
// roots of the derivative; the integrals split at the roots of s - kink (found by
// bisection on monotone pieces) and integrated by Gauss-Legendre (exact for the
// polynomial integrands); iso-values crossed counted on the monotone pieces. The
// transfer function is evaluated from VTK's functions directly: alpha = clamp of the
// opacity value, tau = opacity value / unit distance. Max error per pixel <= 1e-6.
// Also: an unsupported mode (6) is an error with an all-zero image; iso mode with no
// iso-values warns and draws nothing.
#include "HexVolumeTestUtilities.h"
#include "vtkCellData.h"
#include "vtkContourValues.h"
#include "vtkHexahedralReferenceRenderer.h"
#include "vtkVolumeMapper.h"

#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

namespace
{
using Poly = std::array<double, 4>; // c0 + c1 t + c2 t^2 + c3 t^3

double Eval(const Poly& p, double t) { return p[0] + t * (p[1] + t * (p[2] + t * p[3])); }

Poly Mul(const Poly& a, const Poly& b)
{
  Poly r = { 0, 0, 0, 0 };
  for (int i = 0; i < 4; ++i)
    for (int j = 0; i + j < 4; ++j)
      r[i + j] += a[i] * b[j];
  return r;
}

Poly Add(const Poly& a, const Poly& b, double w = 1.0)
{
  return { a[0] + w * b[0], a[1] + w * b[1], a[2] + w * b[2], a[3] + w * b[3] };
}

/// Roots of p' in (lo, hi), sorted (quadratic formula, cancellation-free).
std::vector<double> CriticalPoints(const Poly& p, double lo, double hi)
{
  const double a = 3 * p[3], b = 2 * p[2], c = p[1];
  std::vector<double> roots;
  if (a == 0.0)
  {
    if (b != 0.0)
      roots.push_back(-c / b);
  }
  else
  {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0.0)
    {
      const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
      roots.push_back(q / a);
      if (q != 0.0)
        roots.push_back(c / q);
    }
  }
  std::vector<double> inside;
  for (double r : roots)
    if (r > lo && r < hi)
      inside.push_back(r);
  std::sort(inside.begin(), inside.end());
  return inside;
}

/// One cell of the ray: world length [X0, X1] along it, s = S(x - X0).
struct Segment
{
  double X0, X1;
  Poly S;
};

/// Trilinear field c0 + c1 x + c2 y + c3 z + c4 xy + c5 xz + c6 yz + c7 xyz on x in [XLo, XHi].
struct Slab
{
  double XLo, XHi;
  double C[8];
  bool Hole = false; // no cell: the ray leaves the mesh and enters it again behind
};

struct TestMesh
{
  const char* Name;
  std::vector<double> Xs, Ys, Zs;
  std::vector<Slab> Slabs; // one per x cell
  bool CellScalars;
  std::vector<double> IsoValues; // empty: chosen per view just below the centre pixel's maximum
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  double Range[2];
};

double EvaluateSlab(const Slab& s, double x, double y, double z)
{
  const double* c = s.C;
  return c[0] + c[1] * x + c[2] * y + c[3] * z + c[4] * x * y + c[5] * x * z + c[6] * y * z + c[7] * x * y * z;
}

void BuildGrid(TestMesh& m)
{
  const int nx = static_cast<int>(m.Xs.size()), ny = static_cast<int>(m.Ys.size()), nz = static_cast<int>(m.Zs.size());
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  vtkNew<vtkDoubleArray> scalars;
  scalars->SetName("Scalar");
  m.Range[0] = 1e300;
  m.Range[1] = -1e300;
  for (int k = 0; k < nz; ++k)
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i)
      {
        points->InsertNextPoint(m.Xs[i], m.Ys[j], m.Zs[k]);
        if (!m.CellScalars)
        {
          int slab = std::min(i, nx - 2);
          if (m.Slabs[slab].Hole)
            --slab;
          const double v = EvaluateSlab(m.Slabs[slab], m.Xs[i], m.Ys[j], m.Zs[k]);
          scalars->InsertNextValue(v);
          m.Range[0] = std::min(m.Range[0], v);
          m.Range[1] = std::max(m.Range[1], v);
        }
      }
  m.Grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  m.Grid->SetPoints(points);
  auto id = [&](int i, int j, int k) { return vtkIdType(i + nx * (j + ny * k)); };
  for (int k = 0; k + 1 < nz; ++k)
    for (int j = 0; j + 1 < ny; ++j)
      for (int i = 0; i + 1 < nx; ++i)
      {
        if (m.Slabs[i].Hole)
          continue;
        const vtkIdType ids[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k), id(i, j + 1, k),
          id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1), id(i, j + 1, k + 1) };
        m.Grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
        if (m.CellScalars)
        {
          const double v = m.Slabs[i].C[0];
          scalars->InsertNextValue(v);
          m.Range[0] = std::min(m.Range[0], v);
          m.Range[1] = std::max(m.Range[1], v);
        }
      }
  if (m.CellScalars)
    m.Grid->GetCellData()->SetScalars(scalars);
  else
    m.Grid->GetPointData()->SetScalars(scalars);
}

/// The ray's cells as polynomial segments (empty where it misses the box).
std::vector<Segment> RaySegments(const TestMesh& m, const hvtest::Ray& ray)
{
  const double bounds[6] = { m.Xs.front(), m.Xs.back(), m.Ys.front(), m.Ys.back(), m.Zs.front(), m.Zs.back() };
  std::vector<Segment> out;
  double t0, t1;
  if (!hvtest::BoxInterval(bounds, ray, t0, t1))
    return out;
  std::vector<double> ts = { t0, t1 };
  for (size_t i = 1; i + 1 < m.Xs.size(); ++i)
  {
    if (ray.Direction[0] != 0.0)
    {
      const double t = (m.Xs[i] - ray.Origin[0]) / ray.Direction[0];
      if (t > t0 && t < t1)
        ts.push_back(t);
    }
  }
  std::sort(ts.begin(), ts.end());
  const double len = hvtest::Norm(ray.Direction);
  const hvtest::V3 unit = hvtest::Scale(ray.Direction, 1.0 / len);
  for (size_t k = 0; k + 1 < ts.size(); ++k)
  {
    const hvtest::V3 pa = hvtest::Add(ray.Origin, hvtest::Scale(ray.Direction, ts[k]));
    const double xm = ray.Origin[0] + 0.5 * (ts[k] + ts[k + 1]) * ray.Direction[0];
    size_t cell = 0;
    while (cell + 1 < m.Slabs.size() && xm > m.Slabs[cell].XHi)
      ++cell;
    if (m.Slabs[cell].Hole)
      continue;
    const double* c = m.Slabs[cell].C;
    Segment seg;
    seg.X0 = ts[k] * len;
    seg.X1 = ts[k + 1] * len;
    if (m.CellScalars)
    {
      seg.S = { c[0], 0, 0, 0 };
    }
    else
    {
      const Poly x = { pa[0], unit[0], 0, 0 }, y = { pa[1], unit[1], 0, 0 }, z = { pa[2], unit[2], 0, 0 };
      Poly s = { c[0], 0, 0, 0 };
      s = Add(s, x, c[1]);
      s = Add(s, y, c[2]);
      s = Add(s, z, c[3]);
      s = Add(s, Mul(x, y), c[4]);
      s = Add(s, Mul(x, z), c[5]);
      s = Add(s, Mul(y, z), c[6]);
      s = Add(s, Mul(Mul(x, y), z), c[7]);
      seg.S = s;
    }
    out.push_back(seg);
  }
  return out;
}

/// Ends and critical points of a segment's polynomial (local length), sorted: the
/// polynomial is monotone between consecutive entries.
std::vector<double> MonotonePieces(const Segment& seg)
{
  const double len = seg.X1 - seg.X0;
  std::vector<double> b = { 0.0 };
  for (double r : CriticalPoints(seg.S, 0.0, len))
    b.push_back(r);
  b.push_back(len);
  return b;
}

/// Root of p - v on [a, b] where p is monotone and brackets v (bisection to the end).
double Root(const Poly& p, double a, double b, double v)
{
  double fa = Eval(p, a) - v;
  for (int it = 0; it < 200 && b - a > 0.0; ++it)
  {
    const double m = 0.5 * (a + b);
    if (!(m > a && m < b))
      break;
    const double fm = Eval(p, m) - v;
    if ((fm < 0.0) == (fa < 0.0))
    {
      a = m;
      fa = fm;
    }
    else
      b = m;
  }
  return 0.5 * (a + b);
}

struct Truth
{
  vtkColorTransferFunction* Color;
  vtkPiecewiseFunction* Opacity;
  double UnitDistance;
  std::vector<double> Kinks; // opacity and colour nodes, opacity = 1 crossings
  double Range[2];
  double AverageRange[2];

  double Alpha(double s) const { return std::min(std::max(this->Opacity->GetValue(s), 0.0), 1.0); }
  double Tau(double s) const { return std::max(this->Opacity->GetValue(s), 0.0) / this->UnitDistance; }
  double N(double s) const
  {
    return this->Range[1] > this->Range[0] ? (s - this->Range[0]) / (this->Range[1] - this->Range[0]) : 0.0;
  }
  std::array<double, 4> Surface(double s) const
  {
    double rgb[3];
    this->Color->GetColor(s, rgb);
    const double a = this->Alpha(s);
    return { a * rgb[0], a * rgb[1], a * rgb[2], a };
  }

  std::array<double, 4> Extremum(const std::vector<Segment>& segs, double sign) const
  {
    if (segs.empty())
      return { 0, 0, 0, 0 };
    double best = -1e300;
    for (const Segment& seg : segs)
      for (double t : MonotonePieces(seg))
        best = std::max(best, sign * Eval(seg.S, t));
    return this->Surface(sign * best);
  }

  std::array<double, 4> Integral(const std::vector<Segment>& segs, bool average) const
  {
    static const double gx[8] = { -0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
      -0.1834346424956498, 0.1834346424956498, 0.5255324099163290, 0.7966664774136267, 0.9602898564975363 };
    static const double gw[8] = { 0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
      0.3626837833783620, 0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763 };
    std::vector<double> kinks = this->Kinks;
    if (average)
    {
      kinks.push_back(this->AverageRange[0]);
      kinks.push_back(this->AverageRange[1]);
    }
    double integral = 0.0, length = 0.0;
    for (const Segment& seg : segs)
    {
      const std::vector<double> mono = MonotonePieces(seg);
      std::vector<double> cuts = mono;
      for (size_t i = 0; i + 1 < mono.size(); ++i)
      {
        const double fa = Eval(seg.S, mono[i]), fb = Eval(seg.S, mono[i + 1]);
        for (double v : kinks)
          if (v > std::min(fa, fb) && v < std::max(fa, fb))
            cuts.push_back(Root(seg.S, mono[i], mono[i + 1], v));
      }
      std::sort(cuts.begin(), cuts.end());
      for (size_t i = 0; i + 1 < cuts.size(); ++i)
      {
        const double a = cuts[i], b = cuts[i + 1];
        if (!(b > a))
          continue;
        const double mid = Eval(seg.S, 0.5 * (a + b));
        if (average && !(mid >= this->AverageRange[0] && mid <= this->AverageRange[1]))
          continue;
        // Polynomial pieces of degree <= 6 (<= 15 is exact with 8 points); 4 panels anyway.
        for (int p = 0; p < 4; ++p)
        {
          const double pa = a + (b - a) * p / 4, h = (b - a) / 4;
          for (int q = 0; q < 8; ++q)
          {
            const double s = Eval(seg.S, pa + 0.5 * h * (gx[q] + 1.0));
            // The average weighs by the opacity value unclamped (docs/blend-modes.md).
            integral += 0.5 * h * gw[q] * (average ? this->UnitDistance * this->Tau(s) : this->Tau(s)) * this->N(s);
          }
        }
        length += b - a;
      }
    }
    if (average)
    {
      if (!(length > 0.0))
        return { 0, 0, 0, 0 };
      const double g = std::min(std::max(integral / length, 0.0), 1.0);
      return { g, g, g, 1.0 };
    }
    if (segs.empty())
      return { 0, 0, 0, 0 };
    const double g = std::min(std::max(integral, 0.0), 1.0);
    return { g, g, g, 1.0 };
  }

  /// Iso-values crossed in order along the ray (sorted distinct `iso`), composited.
  std::array<double, 4> Isosurfaces(
    const std::vector<Segment>& segs, const std::vector<double>& iso, int* crossings) const
  {
    std::array<double, 4> acc = { 0, 0, 0, 0 };
    double T = 1.0;
    *crossings = 0;
    auto index = [&](double s) { return static_cast<int>(std::upper_bound(iso.begin(), iso.end(), s) - iso.begin()); };
    auto cross = [&](double v) {
      const std::array<double, 4> c = this->Surface(v);
      for (int k = 0; k < 3; ++k)
        acc[k] += T * c[k];
      T *= 1.0 - c[3];
      ++*crossings;
    };
    int I = 0;
    double previousX1 = -1e300;
    for (const Segment& seg : segs)
    {
      if (seg.X0 > previousX1 + 1e-12)
        I = index(Eval(seg.S, 0.0)); // entering the mesh: no crossing
      previousX1 = seg.X1;
      for (double t : MonotonePieces(seg))
      {
        const int J = index(Eval(seg.S, t));
        for (; I < J; ++I)
          cross(iso[I]);
        for (; I > J; --I)
          cross(iso[I - 1]);
      }
    }
    acc[3] = 1.0 - T;
    return acc;
  }
};

struct View
{
  const char* Name;
  hvtest::V3 Position, Focal, Up;
  bool Parallel;
  double Scale;
};

vtkSmartPointer<vtkImageData> Render(vtkUnstructuredGrid* grid, vtkVolumeProperty* property, vtkCamera* camera,
  int size, int mode, const double averageRange[2])
{
  vtkNew<vtkHexahedralReferenceRenderer> renderer;
  renderer->SetInputData(grid);
  renderer->SetVolumeProperty(property);
  renderer->SetCamera(camera);
  renderer->SetImageSize(size, size);
  renderer->SetErrorTolerance(1e-8);
  renderer->SetBlendMode(mode);
  renderer->SetAverageIPScalarRange(averageRange[0], averageRange[1]);
  renderer->Update();
  vtkSmartPointer<vtkImageData> image = renderer->GetOutput();
  return image;
}

double MaxAbs(vtkImageData* image)
{
  float* px = static_cast<float*>(image->GetScalarPointer());
  const vtkIdType n = 4 * image->GetNumberOfPoints();
  double worst = 0.0;
  for (vtkIdType i = 0; i < n; ++i)
    worst = std::max(worst, static_cast<double>(std::abs(px[i])));
  return worst;
}
}

int TestReferenceBlendModes(int, char*[])
{
  // Transfer function: RGB colour (linear between nodes), an opacity above 1 on part of
  // the range (so alpha = clamp(opacity), the opacity of maxima, minima and surfaces,
  // has kinks between nodes; the average weighs by the value unclamped).
  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(0.0, 0.2, 0.3, 1.0);
  color->AddRGBPoint(0.4, 0.1, 0.9, 0.4);
  color->AddRGBPoint(0.7, 1.0, 0.8, 0.1);
  color->AddRGBPoint(1.0, 0.9, 0.1, 0.2);
  vtkNew<vtkPiecewiseFunction> opacity;
  const double opacityNodes[][2] = { { 0.0, 0.05 }, { 0.3, 0.6 }, { 0.6, 1.5 }, { 1.0, 0.4 } };
  for (const auto& node : opacityNodes)
    opacity->AddPoint(node[0], node[1]);
  const double unitDistance = 4.0;
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  property->SetScalarOpacityUnitDistance(unitDistance);

  Truth truth{ color, opacity, unitDistance, {}, { 0, 1 }, { 0, 0 } };
  truth.Kinks = { 0.0, 0.3, 0.4, 0.6, 0.7, 1.0 };
  for (int k = 0; k + 1 < 4; ++k)
  {
    const double s0 = opacityNodes[k][0], s1 = opacityNodes[k + 1][0];
    const double a0 = opacityNodes[k][1] - 1.0, a1 = opacityNodes[k + 1][1] - 1.0;
    if (a0 * a1 < 0.0)
      truth.Kinks.push_back(s0 + (s1 - s0) * a0 / (a0 - a1)); // opacity = 1: 0.4333, 0.7818
  }

  std::vector<TestMesh> meshes(5);
  meshes[0] = { "linear s = 0.2 + 0.5 x, 2x2x2 cells", { 0, 0.6, 1.2 }, { 0, 0.5, 1 }, { 0, 0.5, 1 },
    { { 0, 0.6, { 0.2, 0.5, 0, 0, 0, 0, 0, 0 } }, { 0.6, 1.2, { 0.2, 0.5, 0, 0, 0, 0, 0, 0 } } }, false,
    { 0.5, 0.3, 0.5, 0.95 }, nullptr, { 0, 0 } };
  const double slope0 = 0.7 / 0.55, slope1 = -0.5 / 0.65;
  meshes[1] = { "two cells, maximum 0.9 on the shared face x = 0.55", { 0, 0.55, 1.2 }, { 0, 1 }, { 0, 1 },
    { { 0, 0.55, { 0.2, slope0, 0, 0, 0, 0, 0, 0 } }, { 0.55, 1.2, { 0.9 - slope1 * 0.55, slope1, 0, 0, 0, 0, 0, 0 } } },
    false, { 0.5, 0.89 }, nullptr, { 0, 0 } };
  meshes[2] = { "one cell, s = 0.1 + 2.4 xyz", { 0, 1 }, { 0, 1 }, { 0, 1 },
    { { 0, 1, { 0.1, 0, 0, 0, 0, 0, 0, 2.4 } } }, false, {}, nullptr, { 0, 0 } };
  meshes[3] = { "three cells, cell scalars 0.3 0.7 0.45", { 0, 0.4, 0.8, 1.2 }, { 0, 1 }, { 0, 1 },
    { { 0, 0.4, { 0.3 } }, { 0.4, 0.8, { 0.7 } }, { 0.8, 1.2, { 0.45 } } }, true, { 0.6, 0.5 }, nullptr, { 0, 0 } };
  meshes[4] = { "two cells with a gap along x (0.4 to 0.8)", { 0, 0.4, 0.8, 1.2 }, { 0, 1 }, { 0, 1 },
    { { 0, 0.4, { 0.2, 1.0 } }, { 0.4, 0.8, { 0 }, true }, { 0.8, 1.2, { 0.95 + 0.5 * 0.8, -0.5 } } }, false,
    { 0.85, 0.35 }, nullptr, { 0, 0 } };
  for (TestMesh& m : meshes)
    BuildGrid(m);

  const View alongX = { "parallel along +x", { -3, 0.47, 0.52 }, { 0.6, 0.47, 0.52 }, { 0, 0, 1 }, true, 0.7 };
  const View oblique = { "perspective, oblique", { 2.2, -1.4, 1.9 }, { 0.6, 0.5, 0.5 }, { 0, 0, 1 }, false, 1 };
  const double k3 = 3.0 / std::sqrt(3.0);
  const View diagonal = { "parallel along (1,-1,1)", { 0.52 - k3, 0.47 + k3, 0.5 - k3 }, { 0.52, 0.47, 0.5 },
    { 0, 0, 1 }, true, 0.5 };
  const View inside = { "perspective, camera inside the cell", { 0.3, 0.72, 0.28 }, { 0.7, 0.32, 0.68 }, { 0, 0, 1 },
    false, 1 };
  const std::vector<std::vector<View>> viewsOf = { { alongX, oblique }, { alongX, oblique },
    { oblique, diagonal, inside }, { alongX, oblique }, { alongX, oblique } };

  const int size = 24;
  const double bound = 1e-6;
  int isoMissedBySamples = 0;
  for (size_t mi = 0; mi < meshes.size(); ++mi)
  {
    const TestMesh& mesh = meshes[mi];
    truth.Range[0] = mesh.Range[0];
    truth.Range[1] = mesh.Range[1];
    for (const View& view : viewsOf[mi])
    {
      vtkNew<vtkCamera> camera;
      hvtest::SetCamera(camera, view.Position, view.Focal, view.Up, 40.0, 0.01, 10.0);
      camera->SetParallelProjection(view.Parallel);
      camera->SetParallelScale(view.Scale);
      std::vector<std::vector<Segment>> rays(size * size);
      int hit = 0;
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i)
        {
          rays[j * size + i] = RaySegments(mesh, hvtest::PixelRay(camera, size, size, i, j));
          hit += rays[j * size + i].empty() ? 0 : 1;
        }
      HV_CHECK(hit > size * size / 8, mesh.Name << ", " << view.Name << ": only " << hit << " pixels see the mesh");
      const std::vector<Segment>& centre = rays[(size / 2) * size + size / 2];
      HV_CHECK(!centre.empty(), mesh.Name << ", " << view.Name << ": the centre pixel misses the mesh");

      // Iso-values: the mesh's, or one just below the centre ray's interior maximum.
      std::vector<double> iso = mesh.IsoValues;
      if (iso.empty())
      {
        const Segment& seg = centre.front();
        const std::vector<double> crit = CriticalPoints(seg.S, 0.0, seg.X1 - seg.X0);
        double tmax = -1, smax = -1e300;
        for (double t : crit)
          if (Eval(seg.S, t) > smax)
          {
            smax = Eval(seg.S, t);
            tmax = t;
          }
        const double ends = std::max(Eval(seg.S, 0.0), Eval(seg.S, seg.X1 - seg.X0));
        HV_CHECK(centre.size() == 1 && tmax > 0 && smax > ends + 1e-3,
          mesh.Name << ", " << view.Name << ": the centre ray has no interior maximum (max " << smax << ", ends "
                    << ends << ")");
        iso = { smax - 1e-4 };
        // What 8 uniform steps through the cell would see.
        double sampled = -1e300;
        for (int k = 0; k <= 8; ++k)
          sampled = std::max(sampled, Eval(seg.S, (seg.X1 - seg.X0) * k / 8.0));
        std::cout << mesh.Name << ", " << view.Name << ": centre ray max " << smax << " at x = " << tmax << " of "
                  << seg.X1 - seg.X0 << "; iso-value " << iso[0] << "; 9 uniform samples reach " << sampled << "\n";
        isoMissedBySamples += sampled < iso[0] ? 1 : 0;
      }
      // The property's values as given (unsorted, with duplicates); the truth sorts them.
      property->GetIsoSurfaceValues()->SetNumberOfContours(static_cast<int>(iso.size()));
      for (size_t k = 0; k < iso.size(); ++k)
        property->GetIsoSurfaceValues()->SetValue(static_cast<int>(k), iso[k]);
      std::sort(iso.begin(), iso.end());
      iso.erase(std::unique(iso.begin(), iso.end()), iso.end());

      struct ModeCase
      {
        const char* Name;
        int Mode;
        double AverageRange[2];
      };
      const ModeCase cases[] = {
        { "maximum", vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND, { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX } },
        { "minimum", vtkVolumeMapper::MINIMUM_INTENSITY_BLEND, { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX } },
        { "average", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX } },
        { "average over [0.35, 0.72]", vtkVolumeMapper::AVERAGE_INTENSITY_BLEND, { 0.35, 0.72 } },
        { "additive", vtkVolumeMapper::ADDITIVE_BLEND, { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX } },
        { "isosurface", vtkVolumeMapper::ISOSURFACE_BLEND, { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX } },
      };
      for (const ModeCase& c : cases)
      {
        truth.AverageRange[0] = c.AverageRange[0];
        truth.AverageRange[1] = c.AverageRange[1];
        std::vector<std::array<double, 4>> expected(size * size);
        int centreCrossings = 0;
        for (size_t p = 0; p < rays.size(); ++p)
        {
          int crossings = 0;
          switch (c.Mode)
          {
            case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
              expected[p] = truth.Extremum(rays[p], 1.0);
              break;
            case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
              expected[p] = truth.Extremum(rays[p], -1.0);
              break;
            case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
              expected[p] = truth.Integral(rays[p], true);
              break;
            case vtkVolumeMapper::ADDITIVE_BLEND:
              expected[p] = truth.Integral(rays[p], false);
              break;
            default:
              expected[p] = truth.Isosurfaces(rays[p], iso, &crossings);
              break;
          }
          if (p == static_cast<size_t>((size / 2) * size + size / 2))
            centreCrossings = crossings;
        }
        vtkSmartPointer<vtkImageData> image = Render(mesh.Grid, property, camera, size, c.Mode, c.AverageRange);
        int where = 0;
        const double error = hvtest::MaxDifference(image, expected, &where);
        const float* px = static_cast<float*>(image->GetScalarPointer()) + 4 * ((size / 2) * size + size / 2);
        const std::array<double, 4>& want = expected[(size / 2) * size + size / 2];
        std::cout << mesh.Name << ", " << view.Name << ", " << c.Name << ": max error " << error << " (pixel "
                  << where % size << "," << where / size << "); centre (" << px[0] << ", " << px[1] << ", " << px[2]
                  << ", " << px[3] << ") vs (" << want[0] << ", " << want[1] << ", " << want[2] << ", " << want[3]
                  << ")";
        if (c.Mode == vtkVolumeMapper::ISOSURFACE_BLEND)
          std::cout << ", " << centreCrossings << " crossings";
        std::cout << "\n";
        HV_CHECK(error <= bound, mesh.Name << ", " << view.Name << ", " << c.Name << ": max error " << error
                                           << " > " << bound << " at pixel " << where);
      }
      // The closed-form counts this mesh was built for (seen along x; the cell's in every view).
      int crossings = 0;
      truth.Isosurfaces(centre, iso, &crossings);
      // The gap: 0.2 to 0.6 crosses 0.35 (alpha 0.75); behind it the ray restarts at 0.95 (above 0.85,
      // no crossing) and crosses 0.85 on the way down to 0.75 (alpha(0.85) = 0.8125).
      const int wanted[] = { 2, 4, 2, 4, 2 };
      HV_CHECK(crossings == wanted[mi] || (mi != 2 && &view != &viewsOf[mi].front()),
        mesh.Name << ", " << view.Name << ": centre ray crosses " << crossings << " iso-values, built for "
                  << wanted[mi]);
    }
  }
  // The value just below the interior maximum lies between uniform samples in some views.
  HV_CHECK(isoMissedBySamples >= 1, "no view where 9 uniform samples miss the iso-value below the maximum");
  {
    // The two-cell mesh seen along x: 0.89 is reached (max 0.9 at x = 0.55) but not at
    // the 9 samples x = 0, 0.15, ..., 1.2 (largest 0.8615 at x = 0.6).
    double sampled = -1e300;
    for (int k = 0; k <= 8; ++k)
    {
      const double x = 1.2 * k / 8.0;
      sampled = std::max(sampled, EvaluateSlab(meshes[1].Slabs[x <= 0.55 ? 0 : 1], x, 0.5, 0.5));
    }
    std::cout << "two cells along x: 9 uniform samples reach " << sampled << " < 0.89 < 0.9\n";
    HV_CHECK(sampled < 0.89, "the samples reach 0.89: " << sampled);
  }

  // Unsupported mode: an error, an all-zero image of the right size, no crash.
  {
    vtkNew<vtkCamera> camera;
    hvtest::SetCamera(camera, oblique.Position, oblique.Focal, oblique.Up, 40.0, 0.01, 10.0);
    for (int mode : { static_cast<int>(vtkVolumeMapper::SLICE_BLEND), -1, 42 })
    {
      vtkNew<hvtest::WarningCounter> errors;
      vtkNew<vtkHexahedralReferenceRenderer> renderer;
      renderer->AddObserver(vtkCommand::ErrorEvent, errors);
      renderer->SetInputData(meshes[0].Grid);
      renderer->SetVolumeProperty(property);
      renderer->SetCamera(camera);
      renderer->SetImageSize(size, size);
      renderer->SetBlendMode(mode);
      renderer->Update();
      int dims[3];
      renderer->GetOutput()->GetDimensions(dims);
      const double worst = renderer->GetOutput()->GetScalarPointer() ? MaxAbs(renderer->GetOutput()) : -1.0;
      std::cout << "blend mode " << mode << ": " << errors->Count() << " error(s) (\"" << errors->Last()
                << "\"), image " << dims[0] << " x " << dims[1] << ", max |value| " << worst << "\n";
      HV_CHECK(errors->Count() == 1 && errors->Has("not supported"), "mode " << mode << ": errors " << errors->Count());
      HV_CHECK(dims[0] == size && dims[1] == size && worst == 0.0,
        "mode " << mode << ": image " << dims[0] << " x " << dims[1] << ", max " << worst);
    }
  }
  // Isosurface mode without iso-values: a warning and nothing drawn.
  {
    vtkNew<vtkCamera> camera;
    hvtest::SetCamera(camera, oblique.Position, oblique.Focal, oblique.Up, 40.0, 0.01, 10.0);
    property->GetIsoSurfaceValues()->SetNumberOfContours(0);
    vtkNew<hvtest::WarningCounter> warnings;
    vtkNew<vtkHexahedralReferenceRenderer> renderer;
    renderer->AddObserver(vtkCommand::WarningEvent, warnings);
    renderer->SetInputData(meshes[0].Grid);
    renderer->SetVolumeProperty(property);
    renderer->SetCamera(camera);
    renderer->SetImageSize(size, size);
    renderer->SetBlendMode(vtkVolumeMapper::ISOSURFACE_BLEND);
    renderer->Update();
    const double worst = MaxAbs(renderer->GetOutput());
    std::cout << "isosurface without values: " << warnings->Count() << " warning(s) (\"" << warnings->Last()
              << "\"), max |value| " << worst << "\n";
    HV_CHECK(warnings->Count() == 1 && warnings->Has("no iso-values"), "warnings " << warnings->Count());
    HV_CHECK(worst == 0.0, "isosurface without values drew " << worst);
    // A value set afterwards is seen (the iso-values are part of the modified time).
    property->GetIsoSurfaceValues()->SetValue(0, 0.5);
    renderer->Update();
    const double drawn = MaxAbs(renderer->GetOutput());
    std::cout << "after SetValue(0, 0.5): max |value| " << drawn << "\n";
    HV_CHECK(drawn > 0.1, "the iso-value set after the first update was not rendered: " << drawn);
  }
  return EXIT_SUCCESS;
}
