#include "vtkPreIntegrationTable3D.h"

#include "vtkHexVolumeNumerics.h"
#include "vtkLinearizedTransferFunction.h"
#include "vtkObjectFactory.h"
#include "vtkPartialPreIntegrationTable.h"
#include "vtkSMPTools.h"
#include "vtkTimerLog.h"

#include <algorithm>
#include <cmath>
#include <limits>

vtkStandardNewMacro(vtkPreIntegrationTable3D);

namespace hvn = vtkHexVolumeNumerics;

namespace
{
struct SidedValue
{
  hvn::Vec3<double> Kappa;
  double Tau;
  bool operator!=(const SidedValue& o) const { return this->Kappa != o.Kappa || this->Tau != o.Tau; }
};

// Value of the table just above (increasing) or just below s.
SidedValue Limit(const hvn::TransferFunctionView<double>& tf, double s, bool above)
{
  const hvn::IntervalLinear<double> f = hvn::IntervalFunctions(tf, hvn::IntervalStartingAt(tf, s, above));
  return SidedValue{ f.Kappa(s), f.Tau(s) };
}

/**
 * Hull [lo, hi] of the scalars where two piecewise-linear tables differ. Both are
 * linear between consecutive breakpoints of either, so comparing one-sided limits at
 * the merged breakpoints decides every interval. Returns false if they are equal.
 */
bool ChangedRange(const hvn::TransferFunctionView<double>& a, const hvn::TransferFunctionView<double>& b,
  double& lo, double& hi)
{
  std::vector<double> breaks(a.Scalars, a.Scalars + a.NumberOfNodes);
  breaks.insert(breaks.end(), b.Scalars, b.Scalars + b.NumberOfNodes);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  if (breaks.empty())
  {
    return false;
  }
  auto mark = [&lo, &hi](double x0, double x1) {
    lo = std::min(lo, x0);
    hi = std::max(hi, x1);
  };
  const double inf = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < breaks.size(); ++i)
  {
    const double s = breaks[i];
    const bool belowDiffers = Limit(a, s, false) != Limit(b, s, false);
    const bool aboveDiffers = Limit(a, s, true) != Limit(b, s, true);
    if (belowDiffers)
    {
      mark(i == 0 ? -inf : breaks[i - 1], s);
    }
    if (aboveDiffers)
    {
      mark(s, i + 1 == breaks.size() ? inf : breaks[i + 1]);
    }
  }
  return lo <= hi;
}
}

vtkPreIntegrationTable3D::vtkPreIntegrationTable3D() = default;
vtkPreIntegrationTable3D::~vtkPreIntegrationTable3D() = default;

vtkIdType vtkPreIntegrationTable3D::Build(vtkLinearizedTransferFunction* tf, vtkPartialPreIntegrationTable* psi)
{
  if (!tf)
  {
    vtkErrorMacro("Build: no transfer function.");
    return 0;
  }
  if (!(this->ScalarRange[1] > this->ScalarRange[0]))
  {
    vtkErrorMacro("Build: empty scalar range [" << this->ScalarRange[0] << ", "
                                                << this->ScalarRange[1] << "].");
    return 0;
  }
  const double start = vtkTimerLog::GetUniversalTime();
  const int n = this->ScalarResolution;
  const int m = this->LengthResolution;
  const bool sameLayout = this->BuiltResolution[0] == n && this->BuiltResolution[1] == m &&
    this->BuiltRange[0] == this->ScalarRange[0] && this->BuiltRange[1] == this->ScalarRange[1] &&
    this->BuiltLength == this->MaximumLength && this->BuiltPsi == psi &&
    this->Table.size() == 4 * size_t(n) * n * m;

  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  const hvn::TransferFunctionView<double> view = tf->GetView();
  if (sameLayout)
  {
    hvn::TransferFunctionView<double> built;
    built.NumberOfNodes = static_cast<int>(this->BuiltScalars.size());
    built.Scalars = this->BuiltScalars.data();
    built.Colors = this->BuiltColors.data();
    built.Extinctions = this->BuiltExtinctions.data();
    if (!ChangedRange(built, view, lo, hi))
    {
      this->LastUpdatedEntries = 0;
      this->LastBuildTime = vtkTimerLog::GetUniversalTime() - start;
      return 0;
    }
  }
  else
  {
    this->Table.assign(4 * size_t(n) * n * m, 0.0f);
  }

  hvn::SegmentIntegrator<double> integrator;
  integrator.Method = hvn::IntegrationMethod::AdaptiveLinear;
  if (psi)
  {
    integrator.PsiTable = psi->GetTable();
    integrator.PsiTableSize = psi->GetSize();
  }
  const double s0 = this->ScalarRange[0];
  const double ds = (this->ScalarRange[1] - this->ScalarRange[0]) / (n - 1);
  const double dl = this->MaximumLength / (m - 1);
  float* table = this->Table.data();
  // Entries (i, j) with [min, max] of their scalars inside [lo, hi] are the ones to redo.
  auto gridIndex = [s0, ds, n](double s) { return std::min(std::max((s - s0) / ds, -1.0), double(n)); };
  const int iLo = std::max(0, static_cast<int>(std::floor(gridIndex(lo))));
  const int iHi = std::min(n - 1, static_cast<int>(std::ceil(gridIndex(hi))));
  // Entries of one (front, back) pair share their pieces (the scalar is linear along
  // the step, so the node crossings sit at the same fractions whatever its length):
  // split once, then integrate every length, piece by piece, as IntegrateSegment does.
  std::vector<vtkIdType> counts(static_cast<size_t>(n) * n, 0);
  vtkSMPTools::For(0, static_cast<vtkIdType>(n) * n, [&](vtkIdType begin, vtkIdType end) {
    struct Piece
    {
      double Start, End;
      hvn::IntervalLinear<double> Functions;
    };
    std::vector<Piece> pieces;
    for (vtkIdType pair = begin; pair < end; ++pair)
    {
      const int j = static_cast<int>(pair / n);
      const int i = static_cast<int>(pair % n);
      // The interval [min(i,j), max(i,j)] meets [iLo, iHi] unless both lie on one side.
      if ((i < iLo && j < iLo) || (i > iHi && j > iHi))
      {
        continue;
      }
      const double sf = s0 + i * ds;
      const double sb = s0 + j * ds;
      const double c[4] = { sf, sb - sf, 0.0, 0.0 };
      pieces.clear();
      if (view.NumberOfNodes > 0)
      {
        hvn::ForEachPiece(c, view, [&](double la, double lb, int interval) {
          pieces.push_back(Piece{ la, lb, hvn::IntervalFunctions(view, interval) });
        });
      }
      for (int k = 0; k < m; ++k)
      {
        const double length = k * dl;
        hvn::PieceResult<double> r;
        if (length > 0.0)
        {
          for (const Piece& piece : pieces)
          {
            hvn::CompositeFrontToBack(
              r, hvn::IntegratePiece(c, piece.Start, piece.End, length, piece.Functions, integrator));
          }
        }
        float* e = table + 4 * ((size_t(k) * n + j) * n + i);
        e[0] = static_cast<float>(r.Color.x);
        e[1] = static_cast<float>(r.Color.y);
        e[2] = static_cast<float>(r.Color.z);
        e[3] = static_cast<float>(1.0 - r.Transmittance);
      }
      counts[pair] = m;
    }
  });
  vtkIdType updated = 0;
  for (vtkIdType c : counts)
  {
    updated += c;
  }
  if (sameLayout)
  {
    ++this->IncrementalBuildCount;
  }
  else
  {
    ++this->FullBuildCount;
  }
  this->BuiltScalars = tf->GetScalars();
  this->BuiltColors = tf->GetColors();
  this->BuiltExtinctions = tf->GetExtinctions();
  this->BuiltResolution[0] = n;
  this->BuiltResolution[1] = m;
  this->BuiltRange[0] = this->ScalarRange[0];
  this->BuiltRange[1] = this->ScalarRange[1];
  this->BuiltLength = this->MaximumLength;
  this->BuiltPsi = psi;
  this->LastUpdatedEntries = updated;
  this->LastBuildTime = vtkTimerLog::GetUniversalTime() - start;
  this->Modified();
  return updated;
}

void vtkPreIntegrationTable3D::GetEntry(int i, int j, int k, double rgba[4]) const
{
  const int n = this->BuiltResolution[0];
  const float* e = this->Table.data() + 4 * ((size_t(k) * n + j) * n + i);
  for (int c = 0; c < 4; ++c)
  {
    rgba[c] = e[c];
  }
}

void vtkPreIntegrationTable3D::Lookup(double sFront, double sBack, double length, double rgba[4]) const
{
  const int n = this->BuiltResolution[0];
  const int m = this->BuiltResolution[1];
  for (int c = 0; c < 4; ++c)
  {
    rgba[c] = 0.0;
  }
  if (n < 2 || m < 2)
  {
    return;
  }
  auto coordinate = [](double x, int size, int& i0, double& w) {
    x = std::min(std::max(x, 0.0), double(size - 1));
    i0 = std::min(static_cast<int>(x), size - 2);
    w = x - i0;
  };
  const double scale = (n - 1) / (this->BuiltRange[1] - this->BuiltRange[0]);
  int i0, j0, k0;
  double u, v, w;
  coordinate((sFront - this->BuiltRange[0]) * scale, n, i0, u);
  coordinate((sBack - this->BuiltRange[0]) * scale, n, j0, v);
  coordinate(length / this->BuiltLength * (m - 1), m, k0, w);
  for (int corner = 0; corner < 8; ++corner)
  {
    const int di = corner & 1, dj = (corner >> 1) & 1, dk = (corner >> 2) & 1;
    const double weight = (di ? u : 1 - u) * (dj ? v : 1 - v) * (dk ? w : 1 - w);
    const float* e = this->Table.data() + 4 * ((size_t(k0 + dk) * n + j0 + dj) * n + i0 + di);
    for (int c = 0; c < 4; ++c)
    {
      rgba[c] += weight * e[c];
    }
  }
}

void vtkPreIntegrationTable3D::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "ScalarResolution: " << this->ScalarResolution << "\n";
  os << indent << "LengthResolution: " << this->LengthResolution << "\n";
  os << indent << "ScalarRange: " << this->ScalarRange[0] << " " << this->ScalarRange[1] << "\n";
  os << indent << "MaximumLength: " << this->MaximumLength << "\n";
  os << indent << "FullBuildCount: " << this->FullBuildCount << "\n";
  os << indent << "IncrementalBuildCount: " << this->IncrementalBuildCount << "\n";
  os << indent << "LastUpdatedEntries: " << this->LastUpdatedEntries << "\n";
}
