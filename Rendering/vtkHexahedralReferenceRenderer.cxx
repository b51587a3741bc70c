#include "vtkHexahedralReferenceRenderer.h"

#include "vtkCamera.h"
#include "vtkCellArray.h"
#include "vtkContourValues.h"
#include "vtkDataArray.h"
#include "vtkFloatArray.h"
#include "vtkHexVolumeBlending.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkLight.h"
#include "vtkHexahedralMesh.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTimerLog.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeMapper.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

namespace hvn = vtkHexVolumeNumerics;
using Vec3 = hvn::Vec3<double>;
using Result = hvn::PieceResult<double>;

namespace
{
//------------------------------------------------------------------------------
// Bounding-volume hierarchy over the cells: which cells a ray may cross.
//------------------------------------------------------------------------------
struct BVHNode
{
  double Lo[3];
  double Hi[3];
  vtkIdType First; // leaf: first index into Order; inner: index of the left child
  int Count;       // leaf: number of cells; inner: 0 (right child = First + 1... see Build)
  vtkIdType Right;
};

class CellBVH
{
public:
  void Build(const vtkHexahedralMesh& mesh)
  {
    const vtkIdType n = mesh.GetNumberOfCells();
    const std::vector<double>& points = mesh.GetPoints();
    const std::vector<vtkIdType>& cells = mesh.GetCellPoints();
    const double pad = 1e-9 * std::max(mesh.GetSize(), 1e-300);
    this->Boxes.assign(6 * static_cast<size_t>(n), 0.0);
    this->Centroids.assign(3 * static_cast<size_t>(n), 0.0);
    for (vtkIdType c = 0; c < n; ++c)
    {
      double* box = &this->Boxes[6 * c];
      box[0] = box[2] = box[4] = 1e300;
      box[1] = box[3] = box[5] = -1e300;
      for (int k = 0; k < 8; ++k)
      {
        const double* p = &points[3 * cells[8 * c + k]];
        for (int a = 0; a < 3; ++a)
        {
          box[2 * a] = std::min(box[2 * a], p[a] - pad);
          box[2 * a + 1] = std::max(box[2 * a + 1], p[a] + pad);
        }
      }
      for (int a = 0; a < 3; ++a)
      {
        this->Centroids[3 * c + a] = 0.5 * (box[2 * a] + box[2 * a + 1]);
      }
    }
    this->Order.resize(static_cast<size_t>(n));
    std::iota(this->Order.begin(), this->Order.end(), vtkIdType(0));
    this->Nodes.clear();
    this->Nodes.reserve(2 * static_cast<size_t>(n));
    this->BuildNode(0, n);
  }

  /// Calls visit(cell) for every cell whose box meets the segment o + t d, t in [t0, t1].
  template <typename F>
  void Traverse(const Vec3& o, const Vec3& d, double t0, double t1, std::vector<vtkIdType>& stack,
    F&& visit) const
  {
    if (this->Nodes.empty())
    {
      return;
    }
    stack.clear();
    stack.push_back(0);
    while (!stack.empty())
    {
      const BVHNode& node = this->Nodes[stack.back()];
      stack.pop_back();
      if (!SegmentMeetsBox(node.Lo, node.Hi, o, d, t0, t1))
      {
        continue;
      }
      if (node.Count > 0)
      {
        for (int k = 0; k < node.Count; ++k)
        {
          const vtkIdType cell = this->Order[node.First + k];
          const double* box = &this->Boxes[6 * cell];
          const double lo[3] = { box[0], box[2], box[4] };
          const double hi[3] = { box[1], box[3], box[5] };
          if (SegmentMeetsBox(lo, hi, o, d, t0, t1))
          {
            visit(cell);
          }
        }
      }
      else
      {
        stack.push_back(node.First);
        stack.push_back(node.Right);
      }
    }
  }

private:
  static bool SegmentMeetsBox(
    const double lo[3], const double hi[3], const Vec3& o, const Vec3& d, double t0, double t1)
  {
    for (int a = 0; a < 3; ++a)
    {
      if (d[a] == 0.0)
      {
        if (o[a] < lo[a] || o[a] > hi[a])
        {
          return false;
        }
        continue;
      }
      const double inv = 1.0 / d[a];
      double ta = (lo[a] - o[a]) * inv;
      double tb = (hi[a] - o[a]) * inv;
      if (ta > tb)
      {
        std::swap(ta, tb);
      }
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
      if (t0 > t1)
      {
        return false;
      }
    }
    return true;
  }

  vtkIdType BuildNode(vtkIdType begin, vtkIdType end)
  {
    const vtkIdType index = static_cast<vtkIdType>(this->Nodes.size());
    this->Nodes.push_back(BVHNode());
    BVHNode node;
    double clo[3] = { 1e300, 1e300, 1e300 }, chi[3] = { -1e300, -1e300, -1e300 };
    for (int a = 0; a < 3; ++a)
    {
      node.Lo[a] = 1e300;
      node.Hi[a] = -1e300;
    }
    for (vtkIdType i = begin; i < end; ++i)
    {
      const vtkIdType c = this->Order[i];
      for (int a = 0; a < 3; ++a)
      {
        node.Lo[a] = std::min(node.Lo[a], this->Boxes[6 * c + 2 * a]);
        node.Hi[a] = std::max(node.Hi[a], this->Boxes[6 * c + 2 * a + 1]);
        clo[a] = std::min(clo[a], this->Centroids[3 * c + a]);
        chi[a] = std::max(chi[a], this->Centroids[3 * c + a]);
      }
    }
    if (end - begin <= 4)
    {
      node.First = begin;
      node.Count = static_cast<int>(end - begin);
      node.Right = -1;
      this->Nodes[index] = node;
      return index;
    }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
    {
      if (chi[a] - clo[a] > chi[axis] - clo[axis])
      {
        axis = a;
      }
    }
    const vtkIdType mid = begin + (end - begin) / 2;
    std::nth_element(this->Order.begin() + begin, this->Order.begin() + mid, this->Order.begin() + end,
      [this, axis](vtkIdType x, vtkIdType y) {
        return this->Centroids[3 * x + axis] < this->Centroids[3 * y + axis];
      });
    node.Count = 0;
    node.First = this->BuildNode(begin, mid);
    node.Right = this->BuildNode(mid, end);
    this->Nodes[index] = node;
    return index;
  }

  std::vector<BVHNode> Nodes;
  std::vector<vtkIdType> Order;
  std::vector<double> Boxes;
  std::vector<double> Centroids;
};

//------------------------------------------------------------------------------
// Spectral panel rule: K Gauss-Legendre nodes on [0,1] and the matrix that
// integrates the interpolant of values at those nodes from 0 to each node.
//------------------------------------------------------------------------------
constexpr int kPanelOrder = 8;

struct SpectralRule
{
  double X[kPanelOrder];
  double W[kPanelOrder];
  double S[kPanelOrder][kPanelOrder];

  SpectralRule()
  {
    const hvn::GaussLegendreRule& rule = hvn::GetGaussLegendreRule(kPanelOrder);
    for (int i = 0; i < kPanelOrder; ++i)
    {
      this->X[i] = 0.5 * (rule.Nodes[i] + 1.0);
      this->W[i] = 0.5 * rule.Weights[i];
    }
    // S[i][j] = int_0^{X_i} l_j(y) dy, l_j the Lagrange basis on X (degree K-1),
    // integrated exactly by the K-point rule on [0, X_i].
    for (int i = 0; i < kPanelOrder; ++i)
    {
      for (int j = 0; j < kPanelOrder; ++j)
      {
        double sum = 0.0;
        for (int m = 0; m < kPanelOrder; ++m)
        {
          const double y = this->X[i] * this->X[m];
          double l = 1.0;
          for (int q = 0; q < kPanelOrder; ++q)
          {
            if (q != j)
            {
              l *= (y - this->X[q]) / (this->X[j] - this->X[q]);
            }
          }
          sum += this->W[m] * l;
        }
        this->S[i][j] = this->X[i] * sum;
      }
    }
  }
};

const SpectralRule& GetSpectralRule()
{
  static const SpectralRule rule;
  return rule;
}

//------------------------------------------------------------------------------
// One ray.
//------------------------------------------------------------------------------
struct CellInterval
{
  double T0, T1;
  vtkIdType Cell;
  Vec3 P0, P1; // parametric coordinates at T0, T1 where known (face hits)
  bool HasP0, HasP1;
  bool operator<(const CellInterval& o) const { return this->T0 < o.T0; }
};

struct FaceHit
{
  double T;
  Vec3 P;
  bool Enter;
  bool operator<(const FaceHit& o) const
  {
    // At equal t, entries first: a ray grazing an edge enters and leaves at once.
    return this->T != o.T ? this->T < o.T : (this->Enter && !o.Enter);
  }
};

struct Counters
{
  vtkIdType Evaluations = 0;
  vtkIdType InversionFailures = 0;
  vtkIdType Unclosed = 0;
};

struct Scene
{
  const vtkHexahedralMesh* Mesh = nullptr;
  const CellBVH* BVH = nullptr;
  hvn::TransferFunctionView<double> TF;
  double Tolerance = 1e-6;
  // Blend modes (docs/blend-modes.md).
  int BlendMode = vtkVolumeMapper::COMPOSITE_BLEND;
  double UnitDistance = 1.0;      // u: alpha(s) = clamp(u tau(s), 0, 1)
  double NormalizedOrigin = 0.0;  // n(s) = (s - r0) * NormalizedScale
  double NormalizedScale = 0.0;   // 1 / (r1 - r0), 0 where r1 <= r0
  double AverageRange[2] = { VTK_DOUBLE_MIN, VTK_DOUBLE_MAX };
  const double* IsoValues = nullptr; // sorted, distinct
  int NumberOfIsoValues = 0;
  // Shading (the property's Shade, composite and isosurface blending): the material and
  // lights, the ray's unit direction and the mesh centre (sample points to world).
  bool Shade = false;
  hvn::LightingModel<double> Lighting;
  Vec3 Center = Vec3(0.0);
  // Scalars where the integrand of the average or additive mode has a kink (sorted):
  // transfer-function nodes, u tau(s) = 1 (the clamp), the ends of AverageRange.
  const double* KinkValues = nullptr;
  int NumberOfKinkValues = 0;

  /// The opacity of the non-composite modes, alpha(s) = clamp(u tau(s), 0, 1), and kappa(s).
  double Alpha(double s, Vec3& kappa) const
  {
    double tau;
    hvn::EvaluateTransferFunction(this->TF, s, kappa, tau);
    return std::min(std::max(this->UnitDistance * tau, 0.0), 1.0);
  }
  double Alpha(double s) const
  {
    Vec3 kappa;
    return this->Alpha(s, kappa);
  }
  double Normalized(double s) const { return (s - this->NormalizedOrigin) * this->NormalizedScale; }
  bool InAverageRange(double s) const { return s >= this->AverageRange[0] && s <= this->AverageRange[1]; }
  /// The iso-value interval of s: the number of iso-values <= s.
  int IsoIndex(double s) const
  {
    return static_cast<int>(
      std::upper_bound(this->IsoValues, this->IsoValues + this->NumberOfIsoValues, s) - this->IsoValues);
  }
};

/// The exact isoparametric field along one cell interval, lambda in [0,1].
class CellField
{
public:
  CellField(const Scene& scene, const CellInterval& interval, const Vec3& o, const Vec3& d,
    Counters& counters)
    : Origin(o)
    , Direction(d)
    , Interval(interval)
    , Count(counters)
  {
    const std::vector<double>& points = scene.Mesh->GetPoints();
    const vtkIdType* ids = &scene.Mesh->GetCellPoints()[8 * interval.Cell];
    Vec3 x[8];
    double f[8];
    this->Finite = true;
    for (int k = 0; k < 8; ++k)
    {
      const double* p = &points[3 * ids[k]];
      x[k] = Vec3(p[0], p[1], p[2]);
      f[k] = scene.Mesh->GetScalars()[ids[k]];
      this->Finite = this->Finite && std::isfinite(f[k]);
    }
    hvn::TrilinearCoefficients(x, this->X);
    hvn::TrilinearCoefficients(f, this->F);
    // Positions are exact to roundoff of the cell's coordinates.
    double extent = 0.0, magnitude = 0.0;
    for (int k = 1; k < 8; ++k)
    {
      extent = std::max(extent, glm::length(x[k] - x[0]));
    }
    for (int k = 0; k < 8; ++k)
    {
      magnitude = std::max(magnitude, glm::length(x[k]));
    }
    this->ResidualTolerance = 64.0 * std::numeric_limits<double>::epsilon() * std::max(extent, magnitude);
    this->Last = interval.HasP0 ? interval.P0 : (interval.HasP1 ? interval.P1 : Vec3(0.5));
  }

  bool IsFinite() const { return this->Finite; }
  const double* FieldCoefficients() const { return this->F; }

  /// The world normal of the field where it was last evaluated (Scalar), shading's.
  Vec3 Normal() const { return hvn::FieldNormal(this->F, this->X, this->LastEvaluated, hvn::Mat3<double>(1.0)); }
  /// The point of the ray at lambda (centred coordinates).
  Vec3 Point(double lambda) const
  {
    return this->Origin + (this->Interval.T0 + lambda * (this->Interval.T1 - this->Interval.T0)) * this->Direction;
  }

  double Scalar(double lambda)
  {
    const CellInterval& in = this->Interval;
    if (lambda == 0.0 && in.HasP0)
    {
      this->LastEvaluated = in.P0;
      return hvn::EvaluateTrilinear(this->F, in.P0);
    }
    if (lambda == 1.0 && in.HasP1)
    {
      this->LastEvaluated = in.P1;
      return hvn::EvaluateTrilinear(this->F, in.P1);
    }
    const Vec3 x = this->Origin + (in.T0 + lambda * (in.T1 - in.T0)) * this->Direction;
    const Vec3 guess = (in.HasP0 && in.HasP1) ? in.P0 + lambda * (in.P1 - in.P0) : this->Last;
    Vec3 p;
    ++this->Count.Evaluations;
    if (!hvn::InvertTrilinear(this->X, x, guess, 40, 1e-14, this->ResidualTolerance, p) &&
      !hvn::InvertTrilinear(this->X, x, Vec3(0.5), 60, 1e-14, this->ResidualTolerance, p))
    {
      ++this->Count.InversionFailures;
      p = guess;
    }
    this->Last = p;
    this->LastEvaluated = p;
    return hvn::EvaluateTrilinear(this->F, p);
  }

private:
  Vec3 Origin, Direction;
  const CellInterval& Interval;
  Counters& Count;
  Vec3 X[8];
  double F[8];
  Vec3 Last;
  Vec3 LastEvaluated = Vec3(0.5);
  double ResidualTolerance = 0.0;
  bool Finite;
};

class RayTracer
{
public:
  RayTracer(const Scene& scene, Counters& counters)
    : S(scene)
    , Count(counters)
    , Rule(GetSpectralRule())
  {
  }

  /// The ray o + t d, t in [0, tMax] (t = 0 near plane, 1 far plane), o relative to the mesh centre.
  Result Trace(const Vec3& o, const Vec3& d, double tMax)
  {
    this->Intervals.clear();
    this->TMax = tMax;
    this->S.BVH->Traverse(o, d, 0.0, tMax, this->Stack, [&](vtkIdType cell) { this->AddCell(cell, o, d); });
    std::sort(this->Intervals.begin(), this->Intervals.end());
    this->RemoveOverlaps();
    const double rayLength = glm::length(d);
    this->RayDirection = d / rayLength;
    double inside = 0.0;
    for (const CellInterval& in : this->Intervals)
    {
      inside += (in.T1 - in.T0) * rayLength;
    }
    switch (this->S.BlendMode)
    {
      case vtkVolumeMapper::MAXIMUM_INTENSITY_BLEND:
        return this->TraceExtremum(o, d, 1.0);
      case vtkVolumeMapper::MINIMUM_INTENSITY_BLEND:
        return this->TraceExtremum(o, d, -1.0);
      case vtkVolumeMapper::AVERAGE_INTENSITY_BLEND:
      case vtkVolumeMapper::ADDITIVE_BLEND:
        return this->TraceIntegral(o, d, rayLength, inside);
      case vtkVolumeMapper::ISOSURFACE_BLEND:
        return this->TraceIsosurfaces(o, d);
      default:
        break;
    }
    Result acc;
    for (const CellInterval& in : this->Intervals)
    {
      if (acc.Transmittance < this->S.Tolerance * 1e-3)
      {
        break;
      }
      this->IntegrateInterval(in, o, d, rayLength, inside, acc);
    }
    return acc;
  }

private:
  // Cells do not overlap, but a ray that runs inside a face (or along an edge) shared
  // by two (or four) cells is inside each of them over the same interval; the field
  // agrees there, so each stretch of the ray counts once, as in the GPU's walk.
  // Overlaps of roundoff size are left alone (they keep their face hits).
  void RemoveOverlaps()
  {
    double covered = -std::numeric_limits<double>::infinity();
    size_t kept = 0;
    for (CellInterval in : this->Intervals)
    {
      const double overlap = covered - in.T0;
      if (overlap > 1e-9 * (in.T1 - in.T0))
      {
        if (in.T1 <= covered)
        {
          continue;
        }
        in.T0 = covered;
        in.HasP0 = false;
      }
      covered = std::max(covered, in.T1);
      this->Intervals[kept++] = in;
    }
    this->Intervals.resize(kept);
  }

  // The parts of the line o + t d inside one cell, clipped to [0, 1].
  void AddCell(vtkIdType cell, const Vec3& o, const Vec3& d)
  {
    const signed char orientation = this->S.Mesh->GetOrientation()[cell];
    if (orientation == 0)
    {
      return; // no volume
    }
    const std::vector<double>& points = this->S.Mesh->GetPoints();
    const vtkIdType* cellIds = &this->S.Mesh->GetCellPoints()[8 * cell];
    this->Hits.clear();
    for (int f = 0; f < 6; ++f)
    {
      vtkIdType ids[4];
      for (int k = 0; k < 4; ++k)
      {
        ids[k] = cellIds[hvn::kHexFaces[f][k]];
      }
      std::array<int, 4> order;
      bool reversed;
      vtkHexahedralMesh::CanonicalFace(ids, order, reversed);
      Vec3 q[4], cp[4];
      for (int k = 0; k < 4; ++k)
      {
        const double* p = &points[3 * ids[order[k]]];
        q[k] = Vec3(p[0], p[1], p[2]);
        const int* corner = hvn::kCornerParametric[hvn::kHexFaces[f][order[k]]];
        cp[k] = Vec3(corner[0], corner[1], corner[2]);
      }
      // Canonical corners: q[0] = q00, q[1] = q10, q[2] = q11, q[3] = q01.
      hvn::PatchHit<double> hits[2];
      const int n = hvn::IntersectRayBilinearPatch(o, d, q[0], q[1], q[2], q[3], 1e-10, hits);
      const double outward = (reversed ? -1.0 : 1.0) * orientation;
      for (int h = 0; h < n; ++h)
      {
        const double u = hits[h].u, v = hits[h].v;
        const double facing = glm::dot(d, hvn::BilinearPatchNormal(q[0], q[1], q[2], q[3], u, v)) * outward;
        if (facing == 0.0)
        {
          continue; // tangent: neither enters nor leaves
        }
        this->Hits.push_back(FaceHit{ hits[h].t, hvn::BilinearPatchPoint(cp[0], cp[1], cp[2], cp[3], u, v), facing < 0.0 });
      }
    }
    std::sort(this->Hits.begin(), this->Hits.end());
    bool in = false;
    CellInterval current{};
    for (const FaceHit& hit : this->Hits)
    {
      if (hit.Enter && !in)
      {
        in = true;
        current.T0 = hit.T;
        current.P0 = hit.P;
      }
      else if (!hit.Enter && in)
      {
        in = false;
        current.T1 = hit.T;
        current.P1 = hit.P;
        this->Clip(current, cell);
      }
    }
    if (in)
    {
      ++this->Count.Unclosed;
    }
  }

  void Clip(CellInterval in, vtkIdType cell)
  {
    in.Cell = cell;
    in.HasP0 = in.T0 >= 0.0;
    in.HasP1 = in.T1 <= this->TMax;
    in.T0 = std::max(in.T0, 0.0);
    in.T1 = std::min(in.T1, this->TMax);
    if (in.T1 > in.T0)
    {
      this->Intervals.push_back(in);
    }
  }

  void IntegrateInterval(const CellInterval& in, const Vec3& o, const Vec3& d, double rayLength,
    double inside, Result& acc)
  {
    const double L = (in.T1 - in.T0) * rayLength;
    if (this->S.Mesh->GetCellScalars())
    {
      const double s = this->S.Mesh->GetScalars()[in.Cell];
      if (!std::isfinite(s))
      {
        return;
      }
      Vec3 kappa;
      double tau;
      hvn::EvaluateTransferFunction(this->S.TF, s, kappa, tau);
      Result piece;
      piece.Transmittance = std::exp(-tau * L);
      piece.Color = kappa * (1.0 - piece.Transmittance);
      hvn::CompositeFrontToBack(acc, piece);
      return;
    }
    CellField field(this->S, in, o, d, this->Count);
    if (!field.IsFinite())
    {
      return;
    }
    this->SplitPoints(field, in);
    // Error budget of this cell per unit lambda: its share of the ray's length.
    const double budget = this->S.Tolerance * L / std::max(inside, 1e-300);
    for (size_t i = 0; i + 1 < this->Splits.size(); ++i)
    {
      const double a = this->Splits[i], b = this->Splits[i + 1];
      if (b > a)
      {
        this->PanelsLeft = kMaxPanelsPerPiece;
        this->AdaptivePiece(field, a, b, L, budget, this->Panel(field, a, b, L), 0, acc);
      }
    }
  }

  // Split points in [0, 1]: where the exact field crosses a transfer-function node.
  void SplitPoints(CellField& field, const CellInterval& in)
  {
    // Candidates that bracket the crossings: the critical points of the
    // linear-parametric cubic (where the field turns) and a few uniform points.
    std::vector<double>& probes = this->Probes;
    probes.assign({ 0.0, 0.25, 0.5, 0.75, 1.0 });
    if (in.HasP0 && in.HasP1)
    {
      double c[4], crit[2];
      hvn::CubicAlongSegment(field.FieldCoefficients(), in.P0, in.P1 - in.P0, c);
      const int nc = hvn::CubicCriticalPoints(c, crit);
      probes.insert(probes.end(), crit, crit + nc);
      std::sort(probes.begin(), probes.end());
    }
    this->ProbeValues.resize(probes.size());
    for (size_t i = 0; i < probes.size(); ++i)
    {
      this->ProbeValues[i] = field.Scalar(probes[i]);
    }
    this->Splits = probes;
    const hvn::TransferFunctionView<double>& tf = this->S.TF;
    for (size_t i = 0; i + 1 < probes.size(); ++i)
    {
      const double ga = this->ProbeValues[i], gb = this->ProbeValues[i + 1];
      const double lo = std::min(ga, gb), hi = std::max(ga, gb);
      const double* first = std::upper_bound(tf.Scalars, tf.Scalars + tf.NumberOfNodes, lo);
      for (const double* node = first; node < tf.Scalars + tf.NumberOfNodes && *node < hi; ++node)
      {
        if (node > first && *node == *(node - 1))
        {
          continue; // coincident nodes: one crossing
        }
        this->Splits.push_back(this->Crossing(field, probes[i], probes[i + 1], ga - *node, gb - *node, *node));
      }
    }
    std::sort(this->Splits.begin(), this->Splits.end());
  }

  // Illinois (modified regula falsi) on the exact field, bracket [a, b].
  static double Crossing(CellField& field, double a, double b, double fa, double fb, double value)
  {
    int side = 0;
    double x = 0.5 * (a + b);
    for (int it = 0; it < 100 && b - a > 1e-15; ++it)
    {
      x = (a * fb - b * fa) / (fb - fa);
      if (!(x > a && x < b))
      {
        x = 0.5 * (a + b);
      }
      const double fx = field.Scalar(x) - value;
      if (fx == 0.0)
      {
        return x;
      }
      if ((fx < 0.0) == (fa < 0.0))
      {
        a = x;
        fa = fx;
        if (side == -1)
        {
          fb *= 0.5;
        }
        side = -1;
      }
      else
      {
        b = x;
        fb = fx;
        if (side == 1)
        {
          fa *= 0.5;
        }
        side = 1;
      }
    }
    return x;
  }

  // One panel [a, b] of the spectral rule: colour and transmittance.
  Result Panel(CellField& field, double a, double b, double L)
  {
    const SpectralRule& r = this->Rule;
    double tau[kPanelOrder];
    Vec3 kappa[kPanelOrder];
    for (int i = 0; i < kPanelOrder; ++i)
    {
      const double lambda = a + (b - a) * r.X[i];
      hvn::EvaluateTransferFunction(this->S.TF, field.Scalar(lambda), kappa[i], tau[i]);
      kappa[i] = this->Shaded(field, kappa[i], lambda);
    }
    const double scale = L * (b - a);
    Result result;
    double total = 0.0;
    for (int i = 0; i < kPanelOrder; ++i)
    {
      double depth = 0.0;
      for (int j = 0; j < kPanelOrder; ++j)
      {
        depth += r.S[i][j] * tau[j];
      }
      result.Color += (scale * r.W[i] * tau[i] * std::exp(-scale * std::max(depth, 0.0))) * kappa[i];
      total += r.W[i] * tau[i];
    }
    result.Transmittance = std::exp(-scale * total);
    return result;
  }

  /// The colour a sample of emitted colour kappa shows where `field` was last
  /// evaluated (at lambda): lit, with shading.
  Vec3 Shaded(const CellField& field, const Vec3& kappa, double lambda) const
  {
    if (!this->S.Shade)
    {
      return kappa;
    }
    return hvn::ShadeColor(
      this->S.Lighting, kappa, field.Normal(), this->RayDirection, field.Point(lambda) + this->S.Center);
  }

  // Accept the panel when halving it changes the result by less than its share of
  // the tolerance (weighted by what is still visible); else recurse, front first.
  void AdaptivePiece(CellField& field, double a, double b, double L, double budget,
    const Result& whole, int depth, Result& acc)
  {
    const double m = 0.5 * (a + b);
    const Result left = this->Panel(field, a, m, L);
    const Result right = this->Panel(field, m, b, L);
    Result halves = left;
    hvn::CompositeFrontToBack(halves, right);
    const Vec3 dc = glm::abs(halves.Color - whole.Color);
    const double error = std::max(std::max(dc.x, std::max(dc.y, dc.z)),
      std::abs(halves.Transmittance - whole.Transmittance));
    this->PanelsLeft -= 2;
    if (error * acc.Transmittance <= budget * (b - a) || depth >= 40 || !(m > a && m < b) ||
      acc.Transmittance < this->S.Tolerance * 1e-3 || this->PanelsLeft <= 0)
    {
      hvn::CompositeFrontToBack(acc, halves);
      return;
    }
    this->AdaptivePiece(field, a, m, L, budget, left, depth + 1, acc);
    this->AdaptivePiece(field, m, b, L, budget, right, depth + 1, acc);
  }

  //----------------------------------------------------------------------------
  // Blend modes other than composite (docs/blend-modes.md). Same intervals, same
  // exact field; only what is taken from it differs.
  //----------------------------------------------------------------------------

  /// A grey pixel (g, g, g, 1), premultiplied.
  static Result Grey(double g)
  {
    Result r;
    r.Color = Vec3(std::min(std::max(g, 0.0), 1.0));
    r.Transmittance = 0.0;
    return r;
  }

  /// A surface of colour kappa(s) and opacity alpha(s) (premultiplied: alpha kappa, alpha).
  Result Surface(double s) const
  {
    Vec3 kappa;
    const double alpha = this->S.Alpha(s, kappa);
    Result r;
    r.Color = alpha * kappa;
    r.Transmittance = 1.0 - alpha;
    return r;
  }

  /// An iso-surface of value v crossed at `position` (centred), its field's world
  /// normal `normal` there: lit, with shading.
  Result SurfaceAt(double v, const Vec3& normal, const Vec3& position) const
  {
    Result r = this->Surface(v);
    if (this->S.Shade && r.Transmittance < 1.0)
    {
      const double alpha = 1.0 - r.Transmittance;
      r.Color = alpha * hvn::ShadeColor(this->S.Lighting, r.Color / alpha, normal, this->RayDirection, position + this->S.Center);
    }
    return r;
  }

  // Maximum (sign 1) or minimum (sign -1) intensity: (alpha(m) kappa(m), alpha(m)).
  Result TraceExtremum(const Vec3& o, const Vec3& d, double sign)
  {
    bool found = false;
    double best = -std::numeric_limits<double>::infinity(); // of sign * s
    for (const CellInterval& in : this->Intervals)
    {
      if (this->S.Mesh->GetCellScalars())
      {
        const double s = this->S.Mesh->GetScalars()[in.Cell];
        if (std::isfinite(s))
        {
          found = true;
          best = std::max(best, sign * s);
        }
        continue;
      }
      CellField field(this->S, in, o, d, this->Count);
      if (!field.IsFinite())
      {
        continue;
      }
      this->MonotoneBreaks(field, in, sign > 0.0, sign < 0.0);
      for (double g : this->BreakValues)
      {
        found = true;
        best = std::max(best, sign * g);
      }
    }
    return found ? this->Surface(sign * best) : Result();
  }

  /**
   * The probes of an interval and, where asked, the refined local maxima and minima
   * among them, in Breaks (sorted lambda in [0, 1]) and BreakValues: 9 uniform points
   * plus the critical points of the linear-parametric cubic where both ends are face
   * hits (as SplitPoints); every probe that is a local extremum of the probe values
   * (strictly above, or below, a neighbour) is refined by golden section over its two
   * neighbouring probes, to 1e-10 in lambda. With both refinements the field is taken
   * as monotone between consecutive breaks.
   */
  void MonotoneBreaks(CellField& field, const CellInterval& in, bool maxima, bool minima)
  {
    std::vector<double>& probes = this->Probes;
    probes.clear();
    for (int i = 0; i <= kExtremumProbes; ++i)
    {
      probes.push_back(double(i) / kExtremumProbes);
    }
    if (in.HasP0 && in.HasP1)
    {
      double c[4], crit[2];
      hvn::CubicAlongSegment(field.FieldCoefficients(), in.P0, in.P1 - in.P0, c);
      const int nc = hvn::CubicCriticalPoints(c, crit);
      for (int k = 0; k < nc; ++k)
      {
        if (crit[k] > 0.0 && crit[k] < 1.0)
        {
          probes.push_back(crit[k]);
        }
      }
      std::sort(probes.begin(), probes.end());
    }
    const size_t n = probes.size();
    this->ProbeValues.resize(n);
    for (size_t i = 0; i < n; ++i)
    {
      this->ProbeValues[i] = field.Scalar(probes[i]);
    }
    this->Extrema.clear();
    for (size_t i = 0; i < n; ++i)
    {
      const double g = this->ProbeValues[i];
      const double before = i > 0 ? this->ProbeValues[i - 1] : g;
      const double after = i + 1 < n ? this->ProbeValues[i + 1] : g;
      const double lo = probes[i > 0 ? i - 1 : 0], hi = probes[i + 1 < n ? i + 1 : n - 1];
      if (maxima && g >= before && g >= after && (g > before || g > after))
      {
        this->Extrema.push_back(GoldenSection(field, lo, hi, 1.0));
      }
      if (minima && g <= before && g <= after && (g < before || g < after))
      {
        this->Extrema.push_back(GoldenSection(field, lo, hi, -1.0));
      }
    }
    // Merge the refined extrema into the probes, in lambda order.
    this->Breaks.resize(n);
    this->BreakValues.resize(n);
    std::copy(probes.begin(), probes.end(), this->Breaks.begin());
    std::copy(this->ProbeValues.begin(), this->ProbeValues.end(), this->BreakValues.begin());
    for (const std::pair<double, double>& e : this->Extrema)
    {
      const size_t at = static_cast<size_t>(
        std::upper_bound(this->Breaks.begin(), this->Breaks.end(), e.first) - this->Breaks.begin());
      this->Breaks.insert(this->Breaks.begin() + at, e.first);
      this->BreakValues.insert(this->BreakValues.begin() + at, e.second);
    }
  }

  /// The extremum (sign 1: maximum, -1: minimum) of the field over [a, b], golden
  /// section to kExtremumTolerance in lambda: (lambda, value), the best point seen.
  static std::pair<double, double> GoldenSection(CellField& field, double a, double b, double sign)
  {
    const double r = 0.5 * (std::sqrt(5.0) - 1.0);
    double x1 = b - r * (b - a), x2 = a + r * (b - a);
    double f1 = sign * field.Scalar(x1), f2 = sign * field.Scalar(x2);
    while (b - a > kExtremumTolerance)
    {
      if (f1 < f2)
      {
        a = x1;
        x1 = x2;
        f1 = f2;
        x2 = a + r * (b - a);
        f2 = sign * field.Scalar(x2);
      }
      else
      {
        b = x2;
        x2 = x1;
        f2 = f1;
        x1 = b - r * (b - a);
        f1 = sign * field.Scalar(x1);
      }
    }
    return f1 >= f2 ? std::make_pair(x1, sign * f1) : std::make_pair(x2, sign * f2);
  }

  // Average (g = A / W) and additive (g = integral of tau n) intensity.
  Result TraceIntegral(const Vec3& o, const Vec3& d, double rayLength, double inside)
  {
    const bool average = this->S.BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND;
    const Scene& sc = this->S;
    // The opacity value u tau(s) weighs the average, unclamped (as VTK's image ray
    // caster reads its table in this mode); the additive integral is of tau(s) n(s).
    auto integrand = [&sc, average](double s) {
      Vec3 kappa;
      double tau;
      hvn::EvaluateTransferFunction(sc.TF, s, kappa, tau);
      return (average ? sc.UnitDistance * tau : tau) * sc.Normalized(s);
    };
    double integral = 0.0, length = 0.0;
    for (const CellInterval& in : this->Intervals)
    {
      const double L = (in.T1 - in.T0) * rayLength;
      if (sc.Mesh->GetCellScalars())
      {
        const double s = sc.Mesh->GetScalars()[in.Cell];
        if (std::isfinite(s) && (!average || sc.InAverageRange(s)))
        {
          integral += integrand(s) * L;
          length += L;
        }
        continue;
      }
      CellField field(sc, in, o, d, this->Count);
      if (!field.IsFinite())
      {
        continue;
      }
      // Pieces on which the integrand is smooth: split where the field crosses a kink
      // value, the field taken as monotone between refined extrema.
      this->MonotoneBreaks(field, in, true, true);
      this->Splits = this->Breaks;
      for (size_t i = 0; i + 1 < this->Breaks.size(); ++i)
      {
        this->AppendCrossings(field, this->Breaks[i], this->Breaks[i + 1], this->BreakValues[i],
          this->BreakValues[i + 1], sc.KinkValues, sc.NumberOfKinkValues);
      }
      std::sort(this->Splits.begin(), this->Splits.end());
      // Error allowed per unit lambda: the average's error is that of A over W (the
      // parts in range, each allowed the tolerance per unit length); the additive
      // integral's is absolute, each cell allowed its share of the ray's length.
      const double budget = average ? sc.Tolerance : sc.Tolerance / std::max(inside, 1e-300);
      for (size_t i = 0; i + 1 < this->Splits.size(); ++i)
      {
        const double a = this->Splits[i], b = this->Splits[i + 1];
        if (!(b > a))
        {
          continue;
        }
        if (average && !sc.InAverageRange(field.Scalar(0.5 * (a + b))))
        {
          continue; // the whole piece is out of range (its ends are split values)
        }
        this->PanelsLeft = kMaxPanelsPerPiece;
        integral +=
          L * this->AdaptiveIntegral(field, a, b, budget, this->IntegralPanel(field, a, b, integrand), 0, integrand);
        length += L * (b - a);
      }
    }
    if (average)
    {
      return length > 0.0 ? Grey(integral / length) : Result();
    }
    return this->Intervals.empty() ? Result() : Grey(integral);
  }

  /// Where the field crosses each of the sorted values between two breaks (a, fa), (b, fb)
  /// over which it is monotone: appended to Splits.
  void AppendCrossings(
    CellField& field, double a, double b, double fa, double fb, const double* values, int count)
  {
    const double lo = std::min(fa, fb), hi = std::max(fa, fb);
    const double* first = std::upper_bound(values, values + count, lo);
    for (const double* v = first; v < values + count && *v < hi; ++v)
    {
      if (v > first && *v == *(v - 1))
      {
        continue;
      }
      this->Splits.push_back(Crossing(field, a, b, fa - *v, fb - *v, *v));
    }
  }

  /// One 8-point Gauss-Legendre panel of F(s(lambda)) over [a, b] (per unit L).
  template <typename F>
  double IntegralPanel(CellField& field, double a, double b, const F& integrand)
  {
    const SpectralRule& r = this->Rule;
    double sum = 0.0;
    for (int i = 0; i < kPanelOrder; ++i)
    {
      sum += r.W[i] * integrand(field.Scalar(a + (b - a) * r.X[i]));
    }
    return (b - a) * sum;
  }

  /// Halve until the two halves change the panel by less than budget * (b - a).
  template <typename F>
  double AdaptiveIntegral(
    CellField& field, double a, double b, double budget, double whole, int depth, const F& integrand)
  {
    const double m = 0.5 * (a + b);
    const double left = this->IntegralPanel(field, a, m, integrand);
    const double right = this->IntegralPanel(field, m, b, integrand);
    this->PanelsLeft -= 2;
    if (std::abs(left + right - whole) <= budget * (b - a) || depth >= 40 || !(m > a && m < b) ||
      this->PanelsLeft <= 0)
    {
      return left + right;
    }
    return this->AdaptiveIntegral(field, a, m, budget, left, depth + 1, integrand) +
      this->AdaptiveIntegral(field, m, b, budget, right, depth + 1, integrand);
  }

  // Isosurfaces: every crossing of an iso-value, composited front to back.
  Result TraceIsosurfaces(const Vec3& o, const Vec3& d)
  {
    Result acc;
    int index = 0;        // the iso-value interval the ray is in
    bool restart = true;  // entering the mesh: the index restarts, no crossing
    double previousT1 = 0.0, previousLength = 0.0;
    for (const CellInterval& in : this->Intervals)
    {
      if (acc.Transmittance < this->S.Tolerance * 1e-3)
      {
        break;
      }
      // A gap (a non-convex mesh left and entered again) beyond roundoff of the face hits.
      const double gapTolerance = 1e-9 * std::max(in.T1 - in.T0, previousLength) +
        8.0 * std::numeric_limits<double>::epsilon() * std::abs(in.T0);
      if (in.T0 - previousT1 > gapTolerance)
      {
        restart = true;
      }
      previousT1 = in.T1;
      previousLength = in.T1 - in.T0;
      if (this->S.Mesh->GetCellScalars())
      {
        const double s = this->S.Mesh->GetScalars()[in.Cell];
        if (!std::isfinite(s))
        {
          restart = true; // a transparent cell: the mesh is entered again behind it
          continue;
        }
        // Constant in the cell: no gradient, the surface at the cell's entry.
        const Vec3 entry = o + in.T0 * d;
        this->CrossTo(this->S.IsoIndex(s), restart, index, acc,
          [&](double v) { return this->SurfaceAt(v, Vec3(0.0), entry); });
        continue;
      }
      CellField field(this->S, in, o, d, this->Count);
      if (!field.IsFinite())
      {
        restart = true;
        continue;
      }
      this->MonotoneBreaks(field, in, true, true);
      // Each surface where the field, monotone between two breaks, crosses its value.
      auto crossedBetween = [&](size_t i) {
        return [&, i](double v) {
          const double a = this->Breaks[i > 0 ? i - 1 : 0], b = this->Breaks[i];
          const double fa = this->BreakValues[i > 0 ? i - 1 : 0], fb = this->BreakValues[i];
          const double lambda = b > a ? Crossing(field, a, b, fa - v, fb - v, v) : a;
          if (this->S.Shade)
          {
            field.Scalar(lambda); // its point, for the normal
          }
          return this->SurfaceAt(v, field.Normal(), field.Point(lambda));
        };
      };
      this->CrossTo(this->S.IsoIndex(this->BreakValues[0]), restart, index, acc, crossedBetween(0));
      for (size_t i = 1; i < this->BreakValues.size(); ++i)
      {
        this->CrossTo(this->S.IsoIndex(this->BreakValues[i]), restart, index, acc, crossedBetween(i));
      }
    }
    return acc;
  }

  /// Move the iso-value index to `target`, compositing each value crossed in order
  /// (none when restarting), surfaceAt(v) the surface where it crosses v.
  template <typename SurfaceAt>
  void CrossTo(int target, bool& restart, int& index, Result& acc, const SurfaceAt& surfaceAt) const
  {
    if (restart)
    {
      index = target;
      restart = false;
      return;
    }
    for (; index < target; ++index)
    {
      hvn::CompositeFrontToBack(acc, surfaceAt(this->S.IsoValues[index]));
    }
    for (; index > target; --index)
    {
      hvn::CompositeFrontToBack(acc, surfaceAt(this->S.IsoValues[index - 1]));
    }
  }

  static constexpr int kExtremumProbes = 8;        // uniform probe intervals per cell interval
  static constexpr double kExtremumTolerance = 1e-10; // golden section, in lambda

  // A piece whose error estimate cannot reach the tolerance (a discontinuity, a
  // degenerate cell) stops refining after this many panels instead of recursing on.
  static constexpr int kMaxPanelsPerPiece = 4096;

  const Scene& S;
  Counters& Count;
  const SpectralRule& Rule;
  int PanelsLeft = 0;
  Vec3 RayDirection = Vec3(0.0, 0.0, -1.0); // unit, world
  double TMax = 1.0;
  std::vector<vtkIdType> Stack;
  std::vector<CellInterval> Intervals;
  std::vector<FaceHit> Hits;
  std::vector<double> Probes, ProbeValues, Splits;
  std::vector<double> Breaks, BreakValues;
  std::vector<std::pair<double, double>> Extrema;
};
} // namespace

//------------------------------------------------------------------------------
struct vtkHexahedralReferenceRenderer::Cache
{
  vtkNew<vtkHexahedralMesh> Mesh;
  CellBVH BVH;
  vtkUnstructuredGrid* Grid = nullptr;
  vtkMTimeType GeometryTime = 0;
  vtkDataArray* Array = nullptr;
  vtkMTimeType ArrayTime = 0;
  int Association = -1;
  int Component = -2;
  vtkNew<vtkLinearizedTransferFunction> TF;
};

vtkStandardNewMacro(vtkHexahedralReferenceRenderer);
vtkCxxSetObjectMacro(vtkHexahedralReferenceRenderer, VolumeProperty, vtkVolumeProperty);
vtkCxxSetObjectMacro(vtkHexahedralReferenceRenderer, Camera, vtkCamera);
vtkCxxSetObjectMacro(vtkHexahedralReferenceRenderer, DepthImage, vtkImageData);

vtkHexahedralReferenceRenderer::vtkHexahedralReferenceRenderer()
  : MeshCache(new Cache)
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
  this->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS_THEN_CELLS, vtkDataSetAttributes::SCALARS);
}

vtkHexahedralReferenceRenderer::~vtkHexahedralReferenceRenderer()
{
  this->SetVolumeProperty(nullptr);
  this->SetCamera(nullptr);
  this->SetDepthImage(nullptr);
}

vtkMTimeType vtkHexahedralReferenceRenderer::GetMTime()
{
  vtkMTimeType t = this->Superclass::GetMTime();
  if (this->VolumeProperty)
  {
    t = std::max(t, this->VolumeProperty->GetMTime());
    // The iso-values of ISOSURFACE_BLEND (whether or not the property counts them).
    t = std::max(t, this->VolumeProperty->GetIsoSurfaceValues()->GetMTime());
  }
  if (this->Camera)
  {
    t = std::max(t, this->Camera->GetMTime());
  }
  if (this->DepthImage)
  {
    t = std::max(t, this->DepthImage->GetMTime());
  }
  t = std::max(t, this->Lights->GetMTime());
  vtkCollectionSimpleIterator it;
  this->Lights->InitTraversal(it);
  for (vtkLight* light = this->Lights->GetNextLight(it); light; light = this->Lights->GetNextLight(it))
  {
    t = std::max(t, light->GetMTime());
  }
  return t;
}

void vtkHexahedralReferenceRenderer::AddLight(vtkLight* light)
{
  this->Lights->AddItem(light);
  this->Modified();
}

void vtkHexahedralReferenceRenderer::RemoveAllLights()
{
  this->Lights->RemoveAllItems();
  this->Modified();
}

vtkLightCollection* vtkHexahedralReferenceRenderer::GetLights()
{
  return this->Lights;
}

int vtkHexahedralReferenceRenderer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

int vtkHexahedralReferenceRenderer::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int extent[6] = { 0, std::max(this->ImageSize[0], 1) - 1, 0,
    std::max(this->ImageSize[1], 1) - 1, 0, 0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 4);
  return 1;
}

int vtkHexahedralReferenceRenderer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* grid = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkImageData* output = vtkImageData::GetData(outputVector, 0);
  const int width = this->ImageSize[0], height = this->ImageSize[1];
  if (width < 1 || height < 1)
  {
    vtkErrorMacro("ImageSize " << width << " x " << height << " is empty.");
    return 0;
  }
  output->SetExtent(0, width - 1, 0, height - 1, 0, 0);
  output->AllocateScalars(VTK_FLOAT, 4);
  vtkFloatArray* pixels = vtkFloatArray::SafeDownCast(output->GetPointData()->GetScalars());
  pixels->SetName("RGBA");
  pixels->Fill(0.0f);
  if (!this->VolumeProperty || !this->Camera)
  {
    vtkErrorMacro(<< (this->VolumeProperty ? "No camera set." : "No volume property set."));
    return 0;
  }
  if (this->BlendMode < vtkVolumeMapper::COMPOSITE_BLEND || this->BlendMode > vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    // The image stays all zero (it is a valid output: nothing is drawn).
    vtkErrorMacro("Blend mode " << this->BlendMode
                                << " is not supported (composite, maximum, minimum, average, additive "
                                   "and isosurface are: 0 to 5); nothing is drawn.");
    return 1;
  }
  // Iso-values sorted ascending, duplicates (and non-finite values) dropped.
  std::vector<double> isoValues;
  if (this->BlendMode == vtkVolumeMapper::ISOSURFACE_BLEND)
  {
    isoValues = vtkHexVolumeBlending::IsoValues(this->VolumeProperty);
    if (isoValues.empty())
    {
      vtkWarningMacro("ISOSURFACE_BLEND with no iso-values (vtkVolumeProperty::GetIsoSurfaceValues()); "
                      "nothing is drawn.");
      return 1;
    }
  }
  if (!grid || grid->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("The input grid is empty.");
    return 0;
  }
  int association = -1;
  vtkDataArray* array = this->GetInputArrayToProcess(0, inputVector, association);
  if (!array)
  {
    vtkErrorMacro("The input has no scalars to render (set them with SetInputArrayToProcess).");
    return 0;
  }

  // Topology and search structure only when the geometry changed.
  Cache& cache = *this->MeshCache;
  const vtkMTimeType geometryTime =
    std::max(grid->GetPoints() ? grid->GetPoints()->GetMTime() : 0, grid->GetCells() ? grid->GetCells()->GetMTime() : 0);
  if (cache.Grid != grid || cache.GeometryTime != geometryTime)
  {
    if (!cache.Mesh->Build(grid))
    {
      cache.Grid = nullptr;
      return 0;
    }
    cache.BVH.Build(*cache.Mesh);
    cache.Grid = grid;
    cache.GeometryTime = geometryTime;
    cache.Array = nullptr;
  }
  if (cache.Array != array || cache.ArrayTime != array->GetMTime() || cache.Association != association ||
    cache.Component != this->ScalarComponent)
  {
    if (!cache.Mesh->SetScalars(array, association, this->ScalarComponent))
    {
      cache.Array = nullptr;
      return 0;
    }
    cache.Array = array;
    cache.ArrayTime = array->GetMTime();
    cache.Association = association;
    cache.Component = this->ScalarComponent;
  }
  if (!cache.TF->Build(this->VolumeProperty, 0))
  {
    return 0;
  }

  Scene scene;
  scene.Mesh = cache.Mesh;
  scene.BVH = &cache.BVH;
  scene.TF = cache.TF->GetView();
  scene.Tolerance = this->ErrorTolerance;
  scene.BlendMode = this->BlendMode;
  scene.UnitDistance = cache.TF->GetUnitDistance();
  scene.Shade = vtkHexVolumeBlending::Shades(this->VolumeProperty, this->BlendMode);
  if (scene.Shade)
  {
    vtkLightCollection* lights = this->Lights;
    vtkNew<vtkLightCollection> headlight;
    if (lights->GetNumberOfItems() == 0)
    {
      vtkNew<vtkLight> light; // vtkRenderer's automatic light
      light->SetLightTypeToHeadlight();
      headlight->AddItem(light);
      lights = headlight;
    }
    const int on = vtkHexVolumeBlending::MakeLightingModel(this->VolumeProperty, lights, this->TwoSidedLighting, scene.Lighting);
    if (on > hvn::kMaxLights)
    {
      vtkWarningMacro("Shading uses the first " << hvn::kMaxLights << " of " << on << " lights.");
    }
    const double* center = cache.Mesh->GetCenter();
    scene.Center = Vec3(center[0], center[1], center[2]);
  }
  // n(s): the range of the rendered component as vtkDataArray::GetRange computes it
  // (a one-component array renders component 0; -1 on several components: the magnitude).
  double range[2];
  array->GetRange(range, array->GetNumberOfComponents() == 1 ? 0 : this->ScalarComponent);
  scene.NormalizedOrigin = range[0];
  scene.NormalizedScale = range[1] > range[0] ? 1.0 / (range[1] - range[0]) : 0.0;
  scene.AverageRange[0] = this->AverageIPScalarRange[0];
  scene.AverageRange[1] = this->AverageIPScalarRange[1];
  scene.IsoValues = isoValues.data();
  scene.NumberOfIsoValues = static_cast<int>(isoValues.size());
  std::vector<double> kinks(scene.TF.Scalars, scene.TF.Scalars + scene.TF.NumberOfNodes);
  if (this->BlendMode == vtkVolumeMapper::AVERAGE_INTENSITY_BLEND)
  {
    for (double end : this->AverageIPScalarRange)
    {
      if (std::isfinite(end))
      {
        kinks.push_back(end);
      }
    }
  }
  std::sort(kinks.begin(), kinks.end());
  scene.KinkValues = kinks.data();
  scene.NumberOfKinkValues = static_cast<int>(kinks.size());

  // Rays through pixel centres, from the near (NDC z = -1) to the far plane (z = 1).
  vtkMatrix4x4* worldToNdc =
    this->Camera->GetCompositeProjectionTransformMatrix(double(width) / height, -1.0, 1.0);
  vtkNew<vtkMatrix4x4> ndcToWorld;
  vtkMatrix4x4::Invert(worldToNdc, ndcToWorld);
  const double* center = cache.Mesh->GetCenter();
  auto unproject = [&](double x, double y, double z) {
    const double in[4] = { x, y, z, 1.0 };
    double out[4];
    ndcToWorld->MultiplyPoint(in, out);
    return Vec3(out[0] / out[3] - center[0], out[1] / out[3] - center[1], out[2] / out[3] - center[2]);
  };

  vtkDataArray* depth = nullptr;
  if (this->DepthImage)
  {
    int dims[3];
    this->DepthImage->GetDimensions(dims);
    depth = this->DepthImage->GetPointData()->GetScalars();
    if (!depth || dims[0] != width || dims[1] != height)
    {
      vtkErrorMacro("The depth image must have scalars and " << width << " x " << height << " pixels.");
      return 0;
    }
  }
  // Ray parameter of window depth z at NDC (x, y): the point's projection on the ray.
  auto depthLimit = [&](double x, double y, const Vec3& nearPoint, const Vec3& dir, vtkIdType pixel) {
    if (!depth)
    {
      return 1.0;
    }
    const double z = depth->GetComponent(pixel, 0);
    if (!(z < 1.0))
    {
      return 1.0;
    }
    const Vec3 p = unproject(x, y, 2.0 * z - 1.0);
    return std::min(std::max(glm::dot(p - nearPoint, dir) / glm::dot(dir, dir), 0.0), 1.0);
  };

  const double start = vtkTimerLog::GetUniversalTime();
  float* rgba = pixels->GetPointer(0);
  Counters total;
  // The thread-local counters must be created under the back-end that runs the loop.
  auto traceRows = [&]() {
    vtkSMPThreadLocal<Counters> counters;
    vtkSMPTools::For(0, height, 1, [&](vtkIdType rowBegin, vtkIdType rowEnd) {
      Counters& local = counters.Local();
      RayTracer tracer(scene, local);
      for (vtkIdType j = rowBegin; j < rowEnd; ++j)
      {
        for (int i = 0; i < width; ++i)
        {
          const double x = 2.0 * (i + 0.5) / width - 1.0;
          const double y = 2.0 * (j + 0.5) / height - 1.0;
          const Vec3 nearPoint = unproject(x, y, -1.0);
          const Vec3 farPoint = unproject(x, y, 1.0);
          const double tMax = depthLimit(x, y, nearPoint, farPoint - nearPoint, j * width + i);
          const Result r = tracer.Trace(nearPoint, farPoint - nearPoint, tMax);
          float* px = rgba + 4 * (static_cast<size_t>(j) * width + i);
          px[0] = static_cast<float>(r.Color.x);
          px[1] = static_cast<float>(r.Color.y);
          px[2] = static_cast<float>(r.Color.z);
          px[3] = static_cast<float>(1.0 - r.Transmittance);
        }
      }
    });
    for (const Counters& c : counters)
    {
      total.Evaluations += c.Evaluations;
      total.InversionFailures += c.InversionFailures;
      total.Unclosed += c.Unclosed;
    }
  };
  const std::string backend = vtkSMPTools::GetBackend();
  if (this->NumberOfThreads == 1 || backend != "Sequential")
  {
    vtkSMPTools::LocalScope(vtkSMPTools::Config{ this->NumberOfThreads }, traceRows);
  }
  else
  {
    // VTK's default back-end here is Sequential; the threaded one is built in as well.
    vtkSMPTools::LocalScope(vtkSMPTools::Config{ this->NumberOfThreads, "STDThread", false }, traceRows);
  }
  this->LastRenderTime = vtkTimerLog::GetUniversalTime() - start;
  this->NumberOfFieldEvaluations = total.Evaluations;
  this->NumberOfInversionFailures = total.InversionFailures;
  this->NumberOfUnclosedCrossings = total.Unclosed;
  if (total.InversionFailures > 0)
  {
    vtkWarningMacro(<< total.InversionFailures
                    << " samples in degenerate cells could not be mapped back to parametric "
                       "coordinates; the linear-parametric estimate was used there.");
  }
  return 1;
}

void vtkHexahedralReferenceRenderer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ImageSize: " << this->ImageSize[0] << " x " << this->ImageSize[1] << "\n";
  os << indent << "ErrorTolerance: " << this->ErrorTolerance << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "ScalarComponent: " << this->ScalarComponent << "\n";
  os << indent << "BlendMode: " << this->BlendMode << "\n";
  os << indent << "Lights: " << this->Lights->GetNumberOfItems() << "\n";
  os << indent << "TwoSidedLighting: " << this->TwoSidedLighting << "\n";
  os << indent << "AverageIPScalarRange: " << this->AverageIPScalarRange[0] << " "
     << this->AverageIPScalarRange[1] << "\n";
  os << indent << "VolumeProperty: " << this->VolumeProperty << "\n";
  os << indent << "Camera: " << this->Camera << "\n";
  os << indent << "LastRenderTime: " << this->LastRenderTime << "\n";
}
