#include "vtkHexahedralTestMeshSource.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkDoubleArray.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

vtkStandardNewMacro(vtkHexahedralTestMeshSource);

namespace
{
// std::mt19937 is specified bit for bit; the standard distributions are not, so the
// conversions to [0,1) and to an index are done here to give the same mesh everywhere.
class Random
{
public:
  explicit Random(int seed)
    : Engine(static_cast<std::uint32_t>(seed))
  {
  }
  double Uniform() { return this->Engine() * (1.0 / 4294967296.0); }
  size_t Index(size_t n) { return static_cast<size_t>(this->Uniform() * n); }
  template <typename T>
  void Shuffle(std::vector<T>& v)
  {
    for (size_t i = v.size(); i > 1; --i)
    {
      std::swap(v[i - 1], v[this->Index(i)]);
    }
  }

private:
  std::mt19937 Engine;
};

// The 24 rotations of the cube as permutations of VTK's hexahedron corners:
// corner i of the rotated cell is corner perm[i] of the original.
std::vector<std::array<int, 8>> CubeRotations()
{
  std::vector<std::array<int, 8>> rotations;
  const int axes[6][3] = { { 0, 1, 2 }, { 0, 2, 1 }, { 1, 0, 2 }, { 1, 2, 0 }, { 2, 0, 1 }, { 2, 1, 0 } };
  for (const auto& axis : axes)
  {
    for (int signs = 0; signs < 8; ++signs)
    {
      // Matrix R with R[row][axis[row]] = +-1; keep det = +1.
      double m[3][3] = { { 0, 0, 0 }, { 0, 0, 0 }, { 0, 0, 0 } };
      for (int row = 0; row < 3; ++row)
      {
        m[row][axis[row]] = (signs >> row) & 1 ? -1.0 : 1.0;
      }
      if (vtkMath::Determinant3x3(m) < 0)
      {
        continue;
      }
      std::array<int, 8> perm;
      for (int i = 0; i < 8; ++i)
      {
        const int* c = vtkHexVolumeNumerics::kCornerParametric[i];
        int image[3];
        for (int row = 0; row < 3; ++row)
        {
          const double centred = 2.0 * c[axis[row]] - 1.0;
          image[row] = (m[row][axis[row]] * centred + 1.0) > 0.5 ? 1 : 0;
        }
        for (int j = 0; j < 8; ++j)
        {
          const int* cj = vtkHexVolumeNumerics::kCornerParametric[j];
          if (cj[0] == image[0] && cj[1] == image[1] && cj[2] == image[2])
          {
            perm[i] = j;
          }
        }
      }
      rotations.push_back(perm);
    }
  }
  return rotations;
}
}

vtkHexahedralTestMeshSource::vtkHexahedralTestMeshSource()
{
  this->SetNumberOfInputPorts(0);
}

vtkHexahedralTestMeshSource::~vtkHexahedralTestMeshSource() = default;

int vtkHexahedralTestMeshSource::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  const int ni = this->Resolution[0], nj = this->Resolution[1], nk = this->Resolution[2];
  if (ni < 1 || nj < 1 || nk < 1)
  {
    vtkErrorMacro("Resolution " << ni << " x " << nj << " x " << nk << " has no cells.");
    return 0;
  }
  if (this->Shape == ANNULAR_SECTOR && !(this->OuterRadius > this->InnerRadius && this->InnerRadius >= 0))
  {
    vtkErrorMacro("Radii must satisfy 0 <= inner < outer (got " << this->InnerRadius << ", "
                                                               << this->OuterRadius << ").");
    return 0;
  }
  Random random(this->Seed);
  const vtkIdType numPoints = vtkIdType(ni + 1) * (nj + 1) * (nk + 1);
  auto pointIndex = [ni, nj](int i, int j, int k) { return (vtkIdType(k) * (nj + 1) + j) * (ni + 1) + i; };

  // Structured positions, jittered in index space (interior vertices only).
  std::vector<double> xyz(3 * static_cast<size_t>(numPoints));
  std::vector<double> scalar(static_cast<size_t>(numPoints));
  const double twist = vtkMath::RadiansFromDegrees(this->Twist);
  for (int k = 0; k <= nk; ++k)
  {
    for (int j = 0; j <= nj; ++j)
    {
      for (int i = 0; i <= ni; ++i)
      {
        double fi = i, fj = j, fk = k;
        if (i > 0 && i < ni && j > 0 && j < nj && k > 0 && k < nk)
        {
          fi += this->Jitter * (random.Uniform() - 0.5);
          fj += this->Jitter * (random.Uniform() - 0.5);
          fk += this->Jitter * (random.Uniform() - 0.5);
        }
        const double u = fi / ni, v = fj / nj, w = fk / nk;
        double p[3];
        if (this->Shape == ANNULAR_SECTOR)
        {
          const double r = this->InnerRadius + (this->OuterRadius - this->InnerRadius) * u;
          const double theta = vtkMath::RadiansFromDegrees(this->SectorAngle) * v + twist * w;
          p[0] = r * std::cos(theta);
          p[1] = r * std::sin(theta);
          p[2] = this->Height * w;
        }
        else
        {
          const double* b = this->BoxBounds;
          const double x = b[0] + (b[1] - b[0]) * u - 0.5 * (b[0] + b[1]);
          const double y = b[2] + (b[3] - b[2]) * v - 0.5 * (b[2] + b[3]);
          const double angle = twist * w;
          p[0] = 0.5 * (b[0] + b[1]) + std::cos(angle) * x - std::sin(angle) * y;
          p[1] = 0.5 * (b[2] + b[3]) + std::sin(angle) * x + std::cos(angle) * y;
          p[2] = b[4] + (b[5] - b[4]) * w;
        }
        const vtkIdType id = pointIndex(i, j, k);
        for (int c = 0; c < 3; ++c)
        {
          xyz[3 * id + c] = p[c];
        }
        if (this->Field == SADDLE)
        {
          // Smooth part in structured coordinates, plus a saddle in every cell.
          const double smooth = 0.5 + 0.25 * std::cos(3.0 * vtkMath::Pi() * v) * (0.6 + 0.4 * u) +
            0.15 * (w - 0.5);
          scalar[id] = smooth + this->SaddleAmplitude * (((i + j) % 2) ? -1.0 : 1.0);
        }
        else
        {
          const double* c = this->FieldCoefficients;
          const double x = p[0], y = p[1], z = p[2];
          scalar[id] = c[0] + c[1] * x + c[2] * y + c[3] * z + c[4] * x * y + c[5] * x * z +
            c[6] * y * z + c[7] * x * y * z;
        }
      }
    }
  }

  // Unstructured: new point ids, shuffled cells, rotated corner lists.
  std::vector<vtkIdType> newId(static_cast<size_t>(numPoints));
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    newId[i] = i;
  }
  if (this->PermutePoints)
  {
    random.Shuffle(newId);
  }
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(numPoints);
  vtkNew<vtkDoubleArray> pointScalars;
  pointScalars->SetName("Scalar");
  pointScalars->SetNumberOfTuples(numPoints);
  for (vtkIdType i = 0; i < numPoints; ++i)
  {
    points->SetPoint(newId[i], &xyz[3 * i]);
    pointScalars->SetValue(newId[i], scalar[i]);
  }

  const vtkIdType numCells = vtkIdType(ni) * nj * nk;
  std::vector<vtkIdType> cellOrder(static_cast<size_t>(numCells));
  for (vtkIdType c = 0; c < numCells; ++c)
  {
    cellOrder[c] = c;
  }
  if (this->ShuffleCells)
  {
    random.Shuffle(cellOrder);
  }
  const std::vector<std::array<int, 8>> rotations = CubeRotations();
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(numCells, 8 * numCells);
  vtkNew<vtkDoubleArray> cellScalars;
  cellScalars->SetName("CellScalar");
  cellScalars->SetNumberOfTuples(numCells);
  for (vtkIdType n = 0; n < numCells; ++n)
  {
    const vtkIdType c = cellOrder[n];
    const int i = static_cast<int>(c % ni), j = static_cast<int>((c / ni) % nj),
              k = static_cast<int>(c / (vtkIdType(ni) * nj));
    const vtkIdType structured[8] = { pointIndex(i, j, k), pointIndex(i + 1, j, k),
      pointIndex(i + 1, j + 1, k), pointIndex(i, j + 1, k), pointIndex(i, j, k + 1),
      pointIndex(i + 1, j, k + 1), pointIndex(i + 1, j + 1, k + 1), pointIndex(i, j + 1, k + 1) };
    const std::array<int, 8>& perm = rotations[this->RotateCells ? random.Index(rotations.size()) : 0];
    vtkIdType ids[8];
    double mean = 0.0;
    for (int q = 0; q < 8; ++q)
    {
      // Inverted ordering swaps the bottom and top quads: a reflection.
      const int corner = this->InvertOrdering ? (q + 4) % 8 : q;
      ids[q] = newId[structured[perm[corner]]];
      mean += scalar[structured[q]] / 8.0;
    }
    cells->InsertNextCell(8, ids);
    cellScalars->SetValue(n, mean);
  }

  output->SetPoints(points);
  output->SetCells(VTK_HEXAHEDRON, cells);
  output->GetPointData()->SetScalars(pointScalars);
  output->GetCellData()->AddArray(cellScalars);
  return 1;
}

void vtkHexahedralTestMeshSource::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Shape: " << (this->Shape == BOX ? "Box" : "AnnularSector") << "\n";
  os << indent << "Resolution: " << this->Resolution[0] << " " << this->Resolution[1] << " "
     << this->Resolution[2] << "\n";
  os << indent << "Jitter: " << this->Jitter << "\n";
  os << indent << "Twist: " << this->Twist << "\n";
  os << indent << "Field: " << (this->Field == SADDLE ? "Saddle" : "Polynomial") << "\n";
  os << indent << "Seed: " << this->Seed << "\n";
  os << indent << "InvertOrdering: " << this->InvertOrdering << "\n";
}
