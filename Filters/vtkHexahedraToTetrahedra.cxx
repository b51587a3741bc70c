#include "vtkHexahedraToTetrahedra.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkHexVolumeNumerics.h"
#include "vtkHexahedralMesh.h"
#include "vtkIdList.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkUnstructuredGrid.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <tetgen.h>

#include <algorithm>
#include <cmath>
#include <array>
#include <deque>
#include <sstream>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkHexahedraToTetrahedra);

namespace hvn = vtkHexVolumeNumerics;

namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using LocalTet = std::array<int, 4>;
using Diagonal = std::pair<int, int>; // two local corners, smaller first

// The two 5-tetrahedra splits: parity 0 keeps corners {0,2,5,7} as the central
// tetrahedron, parity 1 keeps {1,3,4,6}. Each splits every face along the diagonal
// joining its two corners of the central set, so the two parities use opposite
// diagonals on every face.
const LocalTet kFive[2][5] = {
  { { 1, 0, 2, 5 }, { 3, 2, 0, 7 }, { 4, 5, 7, 0 }, { 6, 7, 5, 2 }, { 0, 2, 5, 7 } },
  { { 0, 1, 3, 4 }, { 2, 3, 1, 6 }, { 5, 4, 6, 1 }, { 7, 6, 4, 3 }, { 1, 3, 4, 6 } },
};

bool InParityClass(int corner, int parity)
{
  const int* c = hvn::kCornerParametric[corner];
  return ((c[0] + c[1] + c[2]) % 2 == 0) == (parity == 0);
}

Diagonal MakeDiagonal(int a, int b)
{
  return a < b ? Diagonal(a, b) : Diagonal(b, a);
}

/// The diagonal of face f used by the five-split of the given parity.
Diagonal ParityDiagonal(int f, int parity)
{
  int ends[2], n = 0;
  for (int k = 0; k < 4; ++k)
  {
    if (InParityClass(hvn::kHexFaces[f][k], parity))
    {
      ends[n++] = hvn::kHexFaces[f][k];
    }
  }
  return MakeDiagonal(ends[0], ends[1]);
}

/// The diagonal of face f through its corner of smallest global id.
Diagonal MinIdDiagonal(const vtkIdType ids[8], int f)
{
  int m = 0;
  for (int k = 1; k < 4; ++k)
  {
    if (ids[hvn::kHexFaces[f][k]] < ids[hvn::kHexFaces[f][m]])
    {
      m = k;
    }
  }
  return MakeDiagonal(hvn::kHexFaces[f][m], hvn::kHexFaces[f][(m + 2) % 4]);
}

/// The same diagonal as a pair of global ids (what two neighbours must agree on).
std::pair<vtkIdType, vtkIdType> GlobalDiagonal(const vtkIdType ids[8], const Diagonal& d)
{
  const vtkIdType a = ids[d.first], b = ids[d.second];
  return a < b ? std::make_pair(a, b) : std::make_pair(b, a);
}

/// Corner across the cube from c along parametric axis `axis`.
int Partner(int c, int axis)
{
  int p[3] = { hvn::kCornerParametric[c][0], hvn::kCornerParametric[c][1], hvn::kCornerParametric[c][2] };
  p[axis] = 1 - p[axis];
  for (int k = 0; k < 8; ++k)
  {
    const int* q = hvn::kCornerParametric[k];
    if (q[0] == p[0] && q[1] == p[1] && q[2] == p[2])
    {
      return k;
    }
  }
  return -1;
}

/// Diagonal of the quad with these four corners among the given faces, or {-1,-1}.
Diagonal QuadDiagonal(const std::array<int, 4>& quad, const std::array<Diagonal, 6>& faceDiagonals,
  const std::array<int, 4>& internalQuad, const Diagonal& internalDiagonal)
{
  std::array<int, 4> sorted = quad;
  std::sort(sorted.begin(), sorted.end());
  std::array<int, 4> internal = internalQuad;
  std::sort(internal.begin(), internal.end());
  if (sorted == internal)
  {
    return internalDiagonal;
  }
  for (int f = 0; f < 6; ++f)
  {
    std::array<int, 4> face = { hvn::kHexFaces[f][0], hvn::kHexFaces[f][1], hvn::kHexFaces[f][2], hvn::kHexFaces[f][3] };
    std::sort(face.begin(), face.end());
    if (face == sorted)
    {
      return faceDiagonals[f];
    }
  }
  return Diagonal(-1, -1);
}

/**
 * Three tetrahedra for the prism bottom[0..2] / top[0..2] (top[i] above bottom[i])
 * compatible with the diagonals of its three quads, if any (a vertex where two quad
 * diagonals meet exists unless the three turn the same way round).
 */
bool PrismTets(const std::array<int, 3>& b, const std::array<int, 3>& t, const std::array<Diagonal, 3>& quadDiagonal,
  std::vector<LocalTet>& out)
{
  // Quad i = (b[i], b[i+1], t[i+1], t[i]).
  for (int side = 0; side < 2; ++side)
  {
    const std::array<int, 3>& ring = side == 0 ? b : t;
    const std::array<int, 3>& other = side == 0 ? t : b;
    for (int k = 0; k < 3; ++k)
    {
      const int v = ring[k];
      const int before = (k + 2) % 3; // quad (k-1) and quad k contain v
      auto has = [v](const Diagonal& d) { return d.first == v || d.second == v; };
      if (!has(quadDiagonal[before]) || !has(quadDiagonal[k]))
      {
        continue;
      }
      out.push_back(LocalTet{ v, other[0], other[1], other[2] });
      // The rest is a pyramid with apex v over quad k+1, split along its diagonal.
      const int j = (k + 1) % 3;
      const std::array<int, 4> base = { b[j], b[(j + 1) % 3], t[(j + 1) % 3], t[j] };
      const Diagonal& d = quadDiagonal[j];
      int m = 0;
      while (base[m] != d.first && base[m] != d.second)
      {
        ++m;
      }
      out.push_back(LocalTet{ v, base[m], base[(m + 1) % 4], base[(m + 2) % 4] });
      out.push_back(LocalTet{ v, base[m], base[(m + 2) % 4], base[(m + 3) % 4] });
      return true;
    }
  }
  return false;
}

/**
 * Tetrahedra of a hexahedron compatible with the given face diagonals, without
 * interior points: the five-split when the diagonals are the alternating pattern,
 * else two prisms (cut through two parallel diagonals of opposite faces) of three
 * tetrahedra each. Every combinatorial candidate is offered to `valid` (the geometry:
 * a strongly twisted cell can turn a candidate's tetrahedron inside out); of those it
 * accepts, the one that is smallest as a sorted list of global point-id sets is kept,
 * so that the choice does not depend on the cell's corner order (a mesh written
 * left-handed splits like its right-handed twin). False when none is accepted: the
 * cell needs an interior point.
 */
template <typename Valid>
bool SplitWithDiagonals(
  const vtkIdType ids[8], const std::array<Diagonal, 6>& diagonals, Valid&& valid, std::vector<LocalTet>& out)
{
  out.clear();
  std::vector<std::array<vtkIdType, 4>> bestKey;
  auto offer = [&](const std::vector<LocalTet>& tets) {
    std::vector<std::array<vtkIdType, 4>> key;
    for (const LocalTet& t : tets)
    {
      std::array<vtkIdType, 4> g = { ids[t[0]], ids[t[1]], ids[t[2]], ids[t[3]] };
      std::sort(g.begin(), g.end());
      key.push_back(g);
    }
    std::sort(key.begin(), key.end());
    if ((out.empty() || key < bestKey) && valid(tets))
    {
      out = tets;
      bestKey = key;
    }
  };
  for (int parity = 0; parity < 2; ++parity)
  {
    bool alternating = true;
    for (int f = 0; f < 6; ++f)
    {
      alternating = alternating && diagonals[f] == ParityDiagonal(f, parity);
    }
    if (alternating)
    {
      out.assign(kFive[parity], kFive[parity] + 5);
      return valid(out);
    }
  }
  // Opposite faces along each parametric axis: faces 0,1 (r), 2,3 (s), 4,5 (t).
  for (int axis = 0; axis < 3; ++axis)
  {
    const int f0 = 2 * axis;
    const Diagonal d0 = diagonals[f0];
    const Diagonal d1 = diagonals[f0 + 1];
    if (MakeDiagonal(Partner(d0.first, axis), Partner(d0.second, axis)) != d1)
    {
      continue; // not parallel: no cutting plane through them
    }
    // Corners of face f0 off the diagonal, one on each side of the cut.
    int off[2], n = 0;
    for (int k = 0; k < 4; ++k)
    {
      const int c = hvn::kHexFaces[f0][k];
      if (c != d0.first && c != d0.second)
      {
        off[n++] = c;
      }
    }
    const int a = d0.first, bb = d0.second;
    const std::array<int, 4> cut = { a, bb, Partner(bb, axis), Partner(a, axis) };
    for (int choice = 0; choice < 2; ++choice)
    {
      const Diagonal internal = choice == 0 ? MakeDiagonal(a, Partner(bb, axis)) : MakeDiagonal(bb, Partner(a, axis));
      std::vector<LocalTet> tets;
      bool ok = true;
      for (int side = 0; side < 2 && ok; ++side)
      {
        const std::array<int, 3> bottom = { a, bb, off[side] };
        const std::array<int, 3> top = { Partner(a, axis), Partner(bb, axis), Partner(off[side], axis) };
        std::array<Diagonal, 3> quad;
        for (int i = 0; i < 3 && ok; ++i)
        {
          const std::array<int, 4> corners = { bottom[i], bottom[(i + 1) % 3], top[(i + 1) % 3], top[i] };
          quad[i] = QuadDiagonal(corners, diagonals, cut, internal);
          ok = quad[i].first >= 0;
        }
        ok = ok && PrismTets(bottom, top, quad, tets);
      }
      if (ok)
      {
        offer(tets);
      }
    }
  }
  return !out.empty();
}

Kernel::Point_3 ToPoint(vtkPoints* points, vtkIdType id)
{
  double p[3];
  points->GetPoint(id, p);
  return Kernel::Point_3(p[0], p[1], p[2]);
}

std::string IdList(const std::vector<vtkIdType>& ids)
{
  std::ostringstream s;
  for (size_t i = 0; i < ids.size() && i < 10; ++i)
  {
    s << (i ? ", " : "") << ids[i];
  }
  if (ids.size() > 10)
  {
    s << ", ... (" << ids.size() << " in all)";
  }
  return s.str();
}
}

vtkHexahedraToTetrahedra::vtkHexahedraToTetrahedra() = default;
vtkHexahedraToTetrahedra::~vtkHexahedraToTetrahedra() = default;

int vtkHexahedraToTetrahedra::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* input = vtkUnstructuredGrid::GetData(inputVector[0], 0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  this->NumberOfFiveSplitCells = this->NumberOfSixSplitCells = this->NumberOfFallbackCells = 0;
  this->NumberOfSteinerCells = this->NumberOfInvertedCells = this->NumberOfDegenerateCells = 0;
  this->NumberOfDroppedTetrahedra = this->NumberOfSkippedCells = this->NumberOfTwistedCells = 0;
  if (!input || !input->GetPoints() || input->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("The input is empty.");
    return 0;
  }

  // Hexahedra (topology, orientation, adjacency) through the same preparation the
  // renderers use, wedges and pyramids as collapsed hexahedra (their flat pieces are
  // dropped below); tetrahedra pass through; the rest is skipped.
  std::vector<vtkIdType> passThrough;
  vtkIdType hexahedra = 0;
  for (vtkIdType c = 0; c < input->GetNumberOfCells(); ++c)
  {
    const int type = input->GetCellType(c);
    if (type == VTK_TETRA)
    {
      passThrough.push_back(c);
    }
    else if (type == VTK_HEXAHEDRON || type == VTK_VOXEL || type == VTK_WEDGE || type == VTK_PYRAMID)
    {
      ++hexahedra;
    }
    else
    {
      ++this->NumberOfSkippedCells;
    }
  }
  vtkNew<vtkHexahedralMesh> mesh;
  mesh->SetWarnAboutSkippedCells(false); // this filter reports them itself
  const bool hasHexahedra = hexahedra > 0 && mesh->Build(input);
  if (!hasHexahedra && passThrough.empty())
  {
    vtkErrorMacro("The input has neither hexahedra nor tetrahedra.");
    return 0;
  }
  const vtkIdType numHex = hasHexahedra ? mesh->GetNumberOfCells() : 0;
  const std::vector<vtkIdType>& cellPoints = mesh->GetCellPoints();
  const std::vector<signed char>& orientation = mesh->GetOrientation();
  const std::vector<vtkIdType>& originalIds = mesh->GetOriginalCellIds();
  // The mesh holds the tetrahedra too (as collapsed hexahedra); they pass through
  // instead. Triangles have no diagonal: only quadrilateral faces tie neighbours'
  // splits together.
  std::vector<char> passesThrough(static_cast<size_t>(numHex), 0);
  std::vector<vtkIdType> neighbors = mesh->GetFaceNeighbors();
  for (vtkIdType c = 0; c < numHex; ++c)
  {
    passesThrough[c] = input->GetCellType(originalIds[c]) == VTK_TETRA;
    for (int f = 0; f < 6; ++f)
    {
      vtkIdType ids[4];
      for (int k = 0; k < 4; ++k)
      {
        ids[k] = cellPoints[8 * c + hvn::kHexFaces[f][k]];
      }
      if (passesThrough[c] || vtkHexahedralMesh::FaceKey(ids)[3] < 0)
      {
        neighbors[6 * c + f] = -1;
      }
    }
  }
  for (vtkIdType c = 0; c < numHex; ++c)
  {
    for (int f = 0; f < 6; ++f)
    {
      const vtkIdType n = neighbors[6 * c + f];
      if (n >= 0 && passesThrough[n])
      {
        neighbors[6 * c + f] = -1;
      }
    }
  }

  // Which split each hexahedron gets: parity 0/1 (five) or -1 (six).
  std::vector<int> parity(static_cast<size_t>(numHex), -1);
  if (this->SplitMode == FIVE)
  {
    std::vector<char> six(static_cast<size_t>(numHex), 0);
    // Solve the alternation face by face (breadth first). Where it contradicts itself,
    // the cell splits six ways and its neighbours must match its diagonals; repeat
    // until nothing contradicts.
    for (int round = 0;; ++round)
    {
      std::fill(parity.begin(), parity.end(), -1);
      vtkIdType conflicts = 0;
      // Parity forced on cell c by its six-split neighbours, or -1 (none), -2 (contradictory).
      auto forced = [&](vtkIdType c) {
        int p = -1;
        for (int f = 0; f < 6; ++f)
        {
          const vtkIdType n = neighbors[6 * c + f];
          if (n < 0 || !six[n])
          {
            continue;
          }
          const auto shared = GlobalDiagonal(&cellPoints[8 * c], MinIdDiagonal(&cellPoints[8 * c], f));
          const int q = GlobalDiagonal(&cellPoints[8 * c], ParityDiagonal(f, 0)) == shared ? 0 : 1;
          if (p == -1)
          {
            p = q;
          }
          else if (p != q)
          {
            return -2;
          }
        }
        return p;
      };
      std::deque<vtkIdType> queue;
      for (vtkIdType start = 0; start < numHex; ++start)
      {
        if (six[start] || parity[start] >= 0)
        {
          continue;
        }
        const int p0 = forced(start);
        if (p0 == -2)
        {
          six[start] = 1;
          ++conflicts;
          continue;
        }
        if (p0 < 0)
        {
          // Free to choose: the class of the cell's smallest global point id, so that
          // the choice (and all it propagates) does not depend on the corner order
          // (a mesh written left-handed splits like its right-handed twin).
          const vtkIdType* ids = &cellPoints[8 * start];
          const int smallest = static_cast<int>(std::min_element(ids, ids + 8) - ids);
          parity[start] = InParityClass(smallest, 0) ? 0 : 1;
        }
        else
        {
          parity[start] = p0;
        }
        queue.push_back(start);
        while (!queue.empty())
        {
          const vtkIdType c = queue.front();
          queue.pop_front();
          if (six[c])
          {
            continue;
          }
          const vtkIdType* ids = &cellPoints[8 * c];
          for (int f = 0; f < 6; ++f)
          {
            const vtkIdType n = neighbors[6 * c + f];
            if (n < 0 || six[n])
            {
              continue;
            }
            const auto mine = GlobalDiagonal(ids, ParityDiagonal(f, parity[c]));
            // Which parity of n puts the same diagonal on the shared face.
            int want = -1;
            for (int g = 0; g < 6 && want < 0; ++g)
            {
              if (neighbors[6 * n + g] != c)
              {
                continue;
              }
              for (int q = 0; q < 2; ++q)
              {
                if (GlobalDiagonal(&cellPoints[8 * n], ParityDiagonal(g, q)) == mine)
                {
                  want = q;
                }
              }
            }
            if (parity[n] < 0)
            {
              const int fn = forced(n);
              if (fn == -2 || (fn >= 0 && fn != want))
              {
                six[n] = 1;
                ++conflicts;
                continue;
              }
              parity[n] = want;
              queue.push_back(n);
            }
            else if (parity[n] != want)
            {
              six[c] = 1; // a cycle that alternation cannot close
              ++conflicts;
              break;
            }
          }
        }
      }
      if (conflicts == 0 || round > 1000)
      {
        break;
      }
    }
    for (vtkIdType c = 0; c < numHex; ++c)
    {
      if (six[c])
      {
        parity[c] = -1;
        ++this->NumberOfFallbackCells;
      }
    }
    if (this->NumberOfFallbackCells > 0)
    {
      vtkWarningMacro("The mesh admits no five-way alternation everywhere: "
        << this->NumberOfFallbackCells << " of " << numHex
        << " hexahedra are split six ways (and conform with their neighbours).");
    }
  }

  vtkPoints* inPoints = input->GetPoints();
  vtkNew<vtkPoints> points;
  points->SetDataType(inPoints->GetDataType());
  points->DeepCopy(inPoints);
  vtkPointData* inPD = input->GetPointData();
  vtkPointData* outPD = output->GetPointData();
  outPD->CopyAllocate(inPD, input->GetNumberOfPoints());
  for (vtkIdType i = 0; i < input->GetNumberOfPoints(); ++i)
  {
    outPD->CopyData(inPD, i, i);
  }
  vtkCellData* inCD = input->GetCellData();
  vtkCellData* outCD = output->GetCellData();
  outCD->CopyAllocate(inCD, 6 * numHex + static_cast<vtkIdType>(passThrough.size()));
  vtkNew<vtkIdTypeArray> original;
  original->SetName("OriginalCellId");
  vtkNew<vtkCellArray> tets;
  tets->AllocateEstimate(6 * numHex + static_cast<vtkIdType>(passThrough.size()), 4);
  std::vector<vtkIdType> inverted, degenerate, twisted;

  // Emit one tetrahedron (global ids), positively oriented, unless it is flat.
  auto emit = [&](vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d, vtkIdType source) {
    const CGAL::Orientation o =
      CGAL::orientation(ToPoint(points, a), ToPoint(points, b), ToPoint(points, c), ToPoint(points, d));
    if (o == CGAL::COPLANAR)
    {
      ++this->NumberOfDroppedTetrahedra;
      return;
    }
    // VTK's tetrahedron: the fourth point on the positive side of (0, 1, 2).
    const vtkIdType ids[4] = { a, o == CGAL::POSITIVE ? b : c, o == CGAL::POSITIVE ? c : b, d };
    const vtkIdType id = tets->InsertNextCell(4, ids);
    outCD->CopyData(inCD, source, id);
    original->InsertNextValue(source);
  };

  std::vector<LocalTet> local;
  for (vtkIdType c = 0; c < numHex; ++c)
  {
    if (c % 4096 == 0)
    {
      this->UpdateProgress(double(c) / std::max<vtkIdType>(numHex, 1));
      if (this->CheckAbort())
      {
        break;
      }
    }
    if (passesThrough[c])
    {
      continue;
    }
    const vtkIdType* ids = &cellPoints[8 * c];
    const vtkIdType source = originalIds[c];
    if (orientation[c] < 0)
    {
      inverted.push_back(source);
    }
    else if (orientation[c] == 0)
    {
      degenerate.push_back(source);
    }
    // Face diagonals: the alternation's (five-split cells) or the smallest-id rule's.
    std::array<Diagonal, 6> diagonals;
    for (int f = 0; f < 6; ++f)
    {
      diagonals[f] = parity[c] >= 0 ? ParityDiagonal(f, parity[c]) : MinIdDiagonal(ids, f);
    }
    // A candidate is valid when its tetrahedra fill the cell without overlapping: their
    // volumes add up to the volume the cell's triangulated faces enclose (a tetrahedron
    // turned inside out by a twisted cell would count twice). Flat ones count for
    // nothing; they come from collapsed edges (repeated points) and are dropped.
    auto position = [&](int corner) {
      double p[3];
      points->GetPoint(ids[corner], p);
      return hvn::Vec3<double>(p[0], p[1], p[2]);
    };
    double enclosed = 0.0, scale = 0.0;
    for (int f = 0; f < 6; ++f)
    {
      int m = 0;
      while (hvn::kHexFaces[f][m] != diagonals[f].first && hvn::kHexFaces[f][m] != diagonals[f].second)
      {
        ++m;
      }
      const hvn::Vec3<double> a = position(hvn::kHexFaces[f][m]);
      const hvn::Vec3<double> b = position(hvn::kHexFaces[f][(m + 1) % 4]);
      const hvn::Vec3<double> cc = position(hvn::kHexFaces[f][(m + 2) % 4]);
      const hvn::Vec3<double> d = position(hvn::kHexFaces[f][(m + 3) % 4]);
      enclosed += (glm::dot(a, glm::cross(b, cc)) + glm::dot(a, glm::cross(cc, d))) / 6.0;
      scale = std::max(scale, glm::length(cc - a));
    }
    auto valid = [&](const std::vector<LocalTet>& candidate) {
      if (orientation[c] == 0)
      {
        return true; // degenerate: flat pieces are dropped anyway
      }
      double sum = 0.0;
      for (const LocalTet& t : candidate)
      {
        const hvn::Vec3<double> p0 = position(t[0]);
        sum += std::abs(glm::dot(position(t[1]) - p0, glm::cross(position(t[2]) - p0, position(t[3]) - p0))) / 6.0;
      }
      return std::abs(sum - std::abs(enclosed)) <= 1e-9 * scale * scale * scale;
    };
    if (SplitWithDiagonals(ids, diagonals, valid, local))
    {
      for (const LocalTet& t : local)
      {
        emit(ids[t[0]], ids[t[1]], ids[t[2]], ids[t[3]], source);
      }
      ++(local.size() == 5 ? this->NumberOfFiveSplitCells : this->NumberOfSixSplitCells);
      continue;
    }
    // No valid split without an interior point: TetGen, boundary triangles fixed,
    // provided they bound a polyhedron at all (a cell twisted so far that its faces cut
    // each other has no tetrahedralisation; TetGen 1.5 would also crash on it).
    std::array<std::array<int, 3>, 12> triangles;
    for (int f = 0; f < 6; ++f)
    {
      int m = 0;
      while (hvn::kHexFaces[f][m] != diagonals[f].first && hvn::kHexFaces[f][m] != diagonals[f].second)
      {
        ++m;
      }
      for (int half = 0; half < 2; ++half)
      {
        triangles[2 * f + half] = { hvn::kHexFaces[f][m], hvn::kHexFaces[f][(m + 1 + 2 * half) % 4],
          hvn::kHexFaces[f][(m + 2) % 4] };
      }
    }
    bool selfIntersecting = false;
    for (int i = 0; i < 12 && !selfIntersecting; ++i)
    {
      for (int j = i + 1; j < 12 && !selfIntersecting; ++j)
      {
        // Triangles that share a point touch there by construction, but one can still
        // pass through the other: then the edge opposite the shared point cuts the
        // other triangle. Collapsed ones (a repeated point) have no area to cut.
        bool collapsed = false;
        for (int t : { i, j })
        {
          const std::array<int, 3>& tri = triangles[t];
          collapsed = collapsed || ids[tri[0]] == ids[tri[1]] || ids[tri[1]] == ids[tri[2]] || ids[tri[0]] == ids[tri[2]];
        }
        int shared = 0;
        for (int a : triangles[i])
        {
          for (int b : triangles[j])
          {
            shared += ids[a] == ids[b] ? 1 : 0;
          }
        }
        if (collapsed || shared > 1)
        {
          continue;
        }
        auto point = [&](int corner) { return ToPoint(points, ids[corner]); };
        auto tri = [&](int t) {
          return Kernel::Triangle_3(point(triangles[t][0]), point(triangles[t][1]), point(triangles[t][2]));
        };
        if (shared == 0)
        {
          selfIntersecting = CGAL::do_intersect(tri(i), tri(j));
          continue;
        }
        // The edge of triangle `t` opposite the point it shares with triangle `other`.
        auto opposite = [&](int t, int other) {
          int end[2], n = 0;
          for (int a : triangles[t])
          {
            bool inOther = false;
            for (int b : triangles[other])
            {
              inOther = inOther || ids[a] == ids[b];
            }
            if (!inOther && n < 2)
            {
              end[n++] = a;
            }
          }
          return Kernel::Segment_3(point(end[0]), point(end[1]));
        };
        selfIntersecting = CGAL::do_intersect(opposite(i, j), tri(j)) || CGAL::do_intersect(opposite(j, i), tri(i));
      }
    }
    if (selfIntersecting)
    {
      twisted.push_back(source);
      continue;
    }
    tetgenio in, out;
    in.numberofpoints = 8;
    in.pointlist = new REAL[24];
    for (int k = 0; k < 8; ++k)
    {
      double p[3];
      inPoints->GetPoint(ids[k], p);
      for (int a = 0; a < 3; ++a)
      {
        in.pointlist[3 * k + a] = p[a];
      }
    }
    in.numberoffacets = 12;
    in.facetlist = new tetgenio::facet[12];
    in.facetmarkerlist = nullptr;
    for (int t = 0; t < 12; ++t)
    {
      tetgenio::facet& facet = in.facetlist[t];
      tetgenio::init(&facet);
      facet.numberofpolygons = 1;
      facet.polygonlist = new tetgenio::polygon[1];
      tetgenio::init(&facet.polygonlist[0]);
      facet.polygonlist[0].numberofvertices = 3;
      facet.polygonlist[0].vertexlist = new int[3];
      for (int v = 0; v < 3; ++v)
      {
        facet.polygonlist[0].vertexlist[v] = triangles[t][v];
      }
    }
    char switches[] = "pYQ";
    bool ok = true;
    try
    {
      tetrahedralize(switches, &in, &out);
    }
    catch (...)
    {
      ok = false;
    }
    if (!ok || out.numberoftetrahedra == 0)
    {
      vtkWarningMacro("TetGen could not tetrahedralise cell " << source << "; it is left out.");
      continue;
    }
    // Steiner points get the trilinear interpolation of the corner data.
    std::vector<vtkIdType> global(static_cast<size_t>(out.numberofpoints));
    hvn::Vec3<double> x[8], a[8];
    for (int k = 0; k < 8; ++k)
    {
      global[k] = ids[k];
      x[k] = hvn::Vec3<double>(in.pointlist[3 * k], in.pointlist[3 * k + 1], in.pointlist[3 * k + 2]);
    }
    hvn::TrilinearCoefficients(x, a);
    vtkNew<vtkIdList> corners;
    corners->SetNumberOfIds(8);
    for (int k = 0; k < 8; ++k)
    {
      corners->SetId(k, ids[k]);
    }
    for (int k = 8; k < out.numberofpoints; ++k)
    {
      const hvn::Vec3<double> p(out.pointlist[3 * k], out.pointlist[3 * k + 1], out.pointlist[3 * k + 2]);
      hvn::Vec3<double> r;
      hvn::InvertTrilinear(a, p, hvn::Vec3<double>(0.5), 50, 1e-14, 1e-14, r);
      double weights[8];
      for (int q = 0; q < 8; ++q)
      {
        const int* cp = hvn::kCornerParametric[q];
        weights[q] = (cp[0] ? r.x : 1 - r.x) * (cp[1] ? r.y : 1 - r.y) * (cp[2] ? r.z : 1 - r.z);
      }
      global[k] = points->InsertNextPoint(p.x, p.y, p.z);
      outPD->InterpolatePoint(inPD, global[k], corners, weights);
    }
    for (int t = 0; t < out.numberoftetrahedra; ++t)
    {
      const int* v = &out.tetrahedronlist[4 * t];
      emit(global[v[0]], global[v[1]], global[v[2]], global[v[3]], source);
    }
    ++this->NumberOfSteinerCells;
  }
  vtkIdType nonFinite = hasHexahedra ? mesh->GetNumberOfNonFiniteCells() : 0;
  for (vtkIdType c : passThrough)
  {
    vtkIdType npts;
    const vtkIdType* pts;
    input->GetCellPoints(c, npts, pts);
    bool finite = true;
    for (int k = 0; k < 4; ++k)
    {
      double p[3];
      inPoints->GetPoint(pts[k], p);
      finite = finite && std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
    }
    if (!finite)
    {
      ++nonFinite; // no predicate on NaN: the exact arithmetic cannot take it
      continue;
    }
    emit(pts[0], pts[1], pts[2], pts[3], c);
  }
  if (nonFinite > 0)
  {
    vtkWarningMacro("Skipped " << nonFinite << " cells that use points with NaN or infinite coordinates.");
  }

  this->NumberOfInvertedCells = static_cast<vtkIdType>(inverted.size());
  this->NumberOfDegenerateCells = static_cast<vtkIdType>(degenerate.size());
  if (!inverted.empty())
  {
    vtkWarningMacro(<< inverted.size() << " hexahedra are written with left-handed (inverted) ordering: "
                    << IdList(inverted) << "; their tetrahedra are reordered.");
  }
  if (!degenerate.empty())
  {
    vtkWarningMacro(<< degenerate.size() << " hexahedra have no volume (degenerate): " << IdList(degenerate)
                    << "; " << this->NumberOfDroppedTetrahedra << " flat tetrahedra were dropped.");
  }
  this->NumberOfTwistedCells = static_cast<vtkIdType>(twisted.size());
  if (!twisted.empty())
  {
    vtkWarningMacro(<< twisted.size() << " hexahedra are twisted so far that their faces intersect each other: "
                    << IdList(twisted) << "; they have no tetrahedralisation and are left out.");
  }
  if (this->NumberOfSkippedCells > 0)
  {
    vtkWarningMacro("Skipped " << this->NumberOfSkippedCells
                    << " cells that are neither hexahedra, wedges, pyramids nor tetrahedra.");
  }
  output->SetPoints(points);
  output->SetCells(VTK_TETRA, tets);
  outCD->AddArray(original);
  this->UpdateProgress(1.0);
  return 1;
}

void vtkHexahedraToTetrahedra::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "SplitMode: " << this->SplitMode << "\n";
  os << indent << "NumberOfFiveSplitCells: " << this->NumberOfFiveSplitCells << "\n";
  os << indent << "NumberOfSixSplitCells: " << this->NumberOfSixSplitCells << "\n";
  os << indent << "NumberOfFallbackCells: " << this->NumberOfFallbackCells << "\n";
  os << indent << "NumberOfSteinerCells: " << this->NumberOfSteinerCells << "\n";
}
