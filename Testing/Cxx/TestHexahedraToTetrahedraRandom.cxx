// vtkHexahedraToTetrahedra on 10^4 random bad hexahedra (fixed seed): twists of a unit
// cube, flattened cells (coplanar corners), folded ones (a corner pushed through a face
// it is not on), duplicated points (the same coordinates under two ids, or one id twice)
// and collinear edges, most of them twisted on top. The filter must not crash; every
// output tetrahedron must have positive volume (the determinant in exact rationals, and
// in double, which is exact for the input's points: multiples of 1/256); the cells
// in must add up to the cells split, tetrahedralised by TetGen and left out, as the
// counters and the warnings say. Then TetGen's process is made to crash (abort), fail
// and hang on three chosen cells of one batch, with a thread allocating memory beside
// the filter: those three are lost, named in the warning, the rest of the batch is
// tetrahedralised all the same, and no child process is left behind.
#include "HexVolumeTestUtilities.h"

#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkHexahedraToTetrahedra.h"
#include "vtkIdTypeArray.h"
#include "vtkMath.h"
#include "vtkObjectFactory.h"

#include <gmpxx.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

namespace
{
/// Sign of det(b - a, c - a, d - a) in exact rational arithmetic (doubles convert exactly).
int ExactOrientation(const double a[3], const double b[3], const double c[3], const double d[3])
{
  mpq_class e[3][3];
  const double* q[3] = { b, c, d };
  for (int k = 0; k < 3; ++k)
  {
    for (int i = 0; i < 3; ++i)
    {
      e[k][i] = mpq_class(q[k][i]) - mpq_class(a[i]);
    }
  }
  const mpq_class det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
    e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
  return sgn(det);
}

// Multiples of 1/256: differences and determinants of nearby points are exact in double.
double Grid(double x)
{
  return std::round(x * 256.0) / 256.0;
}

struct Generator
{
  std::mt19937 Random{ 20240518u };
  // Uniform in [lo, hi] from the engine alone (its sequence is fixed by the standard).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * (this->Random() / 4294967295.0); }
  int Pick(int n) { return static_cast<int>(this->Random() % static_cast<unsigned>(n)); }
};

const double kCube[8][3] = { { 0, 0, 0 }, { 1, 0, 0 }, { 1, 1, 0 }, { 0, 1, 0 }, { 0, 0, 1 }, { 1, 0, 1 },
  { 1, 1, 1 }, { 0, 1, 1 } };

// The top face turned about the cell's vertical axis.
void Twist(double p[8][3], double degrees)
{
  const double a = vtkMath::RadiansFromDegrees(degrees);
  for (int k = 4; k < 8; ++k)
  {
    const double x = p[k][0] - 0.5, y = p[k][1] - 0.5;
    p[k][0] = 0.5 + std::cos(a) * x - std::sin(a) * y;
    p[k][1] = 0.5 + std::sin(a) * x + std::cos(a) * y;
  }
}

enum Kind
{
  kTwisted,
  kFlat,
  kFolded,
  kDuplicated,
  kRepeatedId,
  kCollinear,
  kWild,
  kNumberOfKinds
};
const char* const kKindNames[kNumberOfKinds] = { "twisted", "flat", "folded", "duplicated point",
  "repeated id", "collinear edges", "wild" };

/// One random cell: its corner coordinates and which corner reuses another's id (-1: none).
Kind MakeCell(Generator& g, double p[8][3], int& repeat, int& repeatOf)
{
  const Kind kind = static_cast<Kind>(g.Pick(kNumberOfKinds));
  repeat = repeatOf = -1;
  for (int k = 0; k < 8; ++k)
  {
    for (int a = 0; a < 3; ++a)
    {
      p[k][a] = kCube[k][a] + g.Uniform(-0.08, 0.08);
    }
  }
  switch (kind)
  {
    case kTwisted:
      Twist(p, (g.Pick(2) ? 1.0 : -1.0) * g.Uniform(30.0, 175.0));
      break;
    case kFlat:
    {
      // Every corner (or only the top face, or one corner) on one plane z = a x + b y + c
      // with coefficients that keep the coordinates on the grid: coplanar exactly.
      const double a = g.Pick(5) / 4.0 - 0.5, b = g.Pick(5) / 4.0 - 0.5, c = g.Pick(3) / 2.0;
      Twist(p, g.Uniform(-120.0, 120.0));
      const int which = g.Pick(3);
      for (int k = 0; k < 8; ++k)
      {
        for (int d = 0; d < 2; ++d)
        {
          p[k][d] = Grid(p[k][d]);
        }
        if (which == 0 || (which == 1 && k >= 4) || (which == 2 && k == 4))
        {
          p[k][2] = a * p[k][0] + b * p[k][1] + c;
        }
      }
      if (which != 0)
      {
        for (int k = 0; k < 4; ++k)
        {
          p[k][2] = a * p[k][0] + b * p[k][1] + c;
        }
      }
      break;
    }
    case kFolded:
    {
      // A corner pushed through a face it is not on (along one axis, past the other side).
      const int corner = g.Pick(8), axis = g.Pick(3);
      p[corner][axis] = kCube[corner][axis] > 0.5 ? -g.Uniform(0.05, 0.8) : 1.0 + g.Uniform(0.05, 0.8);
      if (g.Pick(2))
      {
        Twist(p, g.Uniform(-90.0, 90.0));
      }
      break;
    }
    case kDuplicated:
    case kRepeatedId:
    {
      Twist(p, g.Uniform(-150.0, 150.0));
      const int a = g.Pick(8);
      int b = g.Pick(7);
      b += b >= a ? 1 : 0;
      for (int d = 0; d < 3; ++d)
      {
        p[b][d] = p[a][d];
      }
      if (kind == kRepeatedId)
      {
        repeat = b;
        repeatOf = a;
      }
      break;
    }
    case kCollinear:
    {
      // A corner on the line through two of its neighbours (midpoint of its edges'
      // far ends, or beyond one of them), after a twist.
      Twist(p, g.Uniform(-150.0, 150.0));
      for (int k = 0; k < 8; ++k)
      {
        for (int d = 0; d < 3; ++d)
        {
          p[k][d] = Grid(p[k][d]);
        }
      }
      const int rings[2][4] = { { 0, 1, 2, 3 }, { 4, 5, 6, 7 } };
      const int* ring = rings[g.Pick(2)];
      const int i = g.Pick(4);
      const int mid = ring[i], a = ring[(i + 3) % 4], b = ring[(i + 1) % 4];
      const double t = g.Pick(3) == 0 ? 1.5 : 0.5;
      for (int d = 0; d < 3; ++d)
      {
        p[mid][d] = p[a][d] + t * (p[b][d] - p[a][d]);
      }
      break;
    }
    case kWild:
    default:
      for (int k = 0; k < 8; ++k)
      {
        for (int a = 0; a < 3; ++a)
        {
          p[k][a] = g.Uniform(-0.5, 1.5);
        }
      }
      break;
  }
  for (int k = 0; k < 8; ++k)
  {
    for (int d = 0; d < 3; ++d)
    {
      p[k][d] = Grid(p[k][d]);
    }
  }
  return kind;
}

vtkSmartPointer<vtkUnstructuredGrid> RandomCells(int count, std::vector<int>& kinds)
{
  Generator g;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  grid->SetPoints(points);
  grid->AllocateEstimate(count, 8);
  vtkNew<vtkDoubleArray> field;
  field->SetName("Field");
  for (int c = 0; c < count; ++c)
  {
    double p[8][3];
    int repeat, repeatOf;
    kinds.push_back(MakeCell(g, p, repeat, repeatOf));
    // Apart from each other on a lattice (the filter does not care; a viewer might).
    const double offset[3] = { 4.0 * (c % 25), 4.0 * ((c / 25) % 20), 4.0 * (c / 500) };
    vtkIdType ids[8];
    for (int k = 0; k < 8; ++k)
    {
      if (k != repeat)
      {
        ids[k] = points->InsertNextPoint(p[k][0] + offset[0], p[k][1] + offset[1], p[k][2] + offset[2]);
        field->InsertNextValue(k + 0.25 * c);
      }
    }
    if (repeat >= 0)
    {
      ids[repeat] = ids[repeatOf];
    }
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, ids);
  }
  grid->GetPointData()->AddArray(field);
  return grid;
}

struct Warnings : public vtkCommand
{
  static Warnings* New() { return new Warnings; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    this->Messages.emplace_back(static_cast<const char*>(data));
  }
  std::string Find(const std::string& what) const
  {
    for (const std::string& m : this->Messages)
    {
      if (m.find(what) != std::string::npos)
      {
        return m;
      }
    }
    return std::string();
  }
  std::vector<std::string> Messages;
};

/// The filter with TetGen's process sabotaged on chosen cells (a test of the isolation).
class SabotagedFilter : public vtkHexahedraToTetrahedra
{
public:
  static SabotagedFilter* New();
  vtkTypeMacro(SabotagedFilter, vtkHexahedraToTetrahedra);
  vtkIdType Crash = -1, Fail = -1, Hang = -1;

protected:
  int TetrahedralizeBoundary(vtkIdType cell, int n, const double* points, int nt, const int* triangles,
    std::vector<double>& outPoints, std::vector<int>& outTets) override
  {
    if (cell == this->Crash)
    {
      std::abort(); // what glibc does on TetGen's double free
    }
    if (cell == this->Hang)
    {
      for (;;)
      {
        ::pause();
      }
    }
    if (cell == this->Fail)
    {
      return 7;
    }
    return this->Superclass::TetrahedralizeBoundary(cell, n, points, nt, triangles, outPoints, outTets);
  }
};
vtkStandardNewMacro(SabotagedFilter);

struct Outcome
{
  vtkIdType Tetrahedra = 0;
  vtkIdType NotPositive = 0;      // exact orientation not positive
  vtkIdType NotPositiveDouble = 0; // double determinant not positive
  double SmallestVolume = 1e300;
  std::map<vtkIdType, vtkIdType> PerCell; // input cell -> its tetrahedra
  std::set<vtkIdType> WithNewPoints;      // cells whose tetrahedra use points TetGen added
};

Outcome Inspect(vtkUnstructuredGrid* tets, vtkIdType inputPoints)
{
  Outcome o;
  vtkIdTypeArray* original = vtkIdTypeArray::SafeDownCast(tets->GetCellData()->GetArray("OriginalCellId"));
  o.Tetrahedra = tets->GetNumberOfCells();
  for (vtkIdType t = 0; t < tets->GetNumberOfCells(); ++t)
  {
    vtkIdType n;
    const vtkIdType* v;
    tets->GetCellPoints(t, n, v);
    double x[4][3];
    for (int k = 0; k < 4; ++k)
    {
      tets->GetPoint(v[k], x[k]);
    }
    // VTK's tetrahedron: the fourth point on the positive side of (0, 1, 2).
    o.NotPositive += ExactOrientation(x[0], x[1], x[2], x[3]) > 0 ? 0 : 1;
    double e[3][3];
    for (int k = 0; k < 3; ++k)
    {
      for (int a = 0; a < 3; ++a)
      {
        e[k][a] = x[k + 1][a] - x[0][a];
      }
    }
    const double det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
      e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    o.NotPositiveDouble += det > 0 ? 0 : 1;
    o.SmallestVolume = std::min(o.SmallestVolume, det / 6.0);
    const vtkIdType cell = original ? original->GetValue(t) : -1;
    ++o.PerCell[cell];
    for (int k = 0; k < 4; ++k)
    {
      if (v[k] >= inputPoints)
      {
        o.WithNewPoints.insert(cell);
      }
    }
  }
  return o;
}

bool AllCoplanar(vtkUnstructuredGrid* grid, vtkIdType cell)
{
  vtkIdType n;
  const vtkIdType* ids;
  grid->GetCellPoints(cell, n, ids);
  double p[8][3];
  for (int k = 0; k < 8; ++k)
  {
    grid->GetPoint(ids[k], p[k]);
  }
  // Coplanar when no four of them span a volume.
  for (int a = 0; a < 8; ++a)
    for (int b = a + 1; b < 8; ++b)
      for (int c = b + 1; c < 8; ++c)
        for (int d = c + 1; d < 8; ++d)
        {
          if (ExactOrientation(p[a], p[b], p[c], p[d]) != 0)
          {
            return false;
          }
        }
  return true;
}

bool NoChildProcesses()
{
  return ::waitpid(-1, nullptr, WNOHANG) < 0 && errno == ECHILD;
}
}

int TestHexahedraToTetrahedraRandom(int, char*[])
{
  const int count = 10000;
  std::vector<int> kinds;
  vtkSmartPointer<vtkUnstructuredGrid> cells = RandomCells(count, kinds);
  const vtkIdType inputPoints = cells->GetNumberOfPoints();

  vtkNew<vtkHexahedraToTetrahedra> filter;
  vtkNew<Warnings> warnings;
  filter->AddObserver(vtkCommand::WarningEvent, warnings);
  filter->SetInputData(cells);
  const auto start = std::chrono::steady_clock::now();
  filter->Update();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  vtkUnstructuredGrid* tets = filter->GetOutput();
  const Outcome o = Inspect(tets, inputPoints);

  const vtkIdType five = filter->GetNumberOfFiveSplitCells(), six = filter->GetNumberOfSixSplitCells();
  const vtkIdType tetgen = filter->GetNumberOfSteinerCells(), rejected = filter->GetNumberOfRejectedCells();
  const vtkIdType failed = filter->GetNumberOfTetGenFailedCells();
  const vtkIdType processes = filter->GetNumberOfTetGenProcesses();
  std::cout << count << " random cells in " << seconds << " s: five " << five << ", six " << six << ", TetGen "
            << tetgen << " (" << processes << " processes), rejected " << rejected << " (twisted "
            << filter->GetNumberOfTwistedCells() << "), TetGen failed " << failed << "; degenerate "
            << filter->GetNumberOfDegenerateCells() << ", inverted " << filter->GetNumberOfInvertedCells() << "; "
            << o.Tetrahedra << " tetrahedra (" << filter->GetNumberOfDroppedTetrahedra()
            << " flat dropped), smallest volume " << o.SmallestVolume << "\n";
  for (const std::string& m : warnings->Messages)
  {
    std::cout << "  warning: " << m;
  }

  HV_CHECK(o.NotPositive == 0, o.NotPositive << " of " << o.Tetrahedra << " tetrahedra are not positive (exact)");
  HV_CHECK(o.NotPositiveDouble == 0,
    o.NotPositiveDouble << " of " << o.Tetrahedra << " tetrahedra have a determinant <= 0 in double");
  HV_CHECK(five + six + tetgen + rejected + failed == count,
    "cells in " << count << " != split " << five + six << " + TetGen " << tetgen << " + rejected " << rejected
                << " + TetGen failed " << failed);
  // The mix must exercise every path, or the test proves little.
  HV_CHECK(tetgen >= 50, "only " << tetgen << " cells went through TetGen");
  HV_CHECK(rejected >= 50, "only " << rejected << " cells were rejected");
  HV_CHECK(filter->GetNumberOfTwistedCells() > 0 && filter->GetNumberOfTwistedCells() < rejected,
    filter->GetNumberOfTwistedCells() << " twisted of " << rejected << " rejected: expected some, not all");
  const vtkIdType batches = (tetgen + failed + filter->GetTetGenBatchSize() - 1) / filter->GetTetGenBatchSize();
  HV_CHECK(processes >= batches && processes <= batches + failed,
    processes << " TetGen processes for " << tetgen + failed << " cells in batches of "
              << filter->GetTetGenBatchSize());
  // Every cell left out is a rejected or failed one, or has no volume at all (its
  // tetrahedra were all flat and dropped).
  vtkIdType absentFlat = 0, absent = 0;
  for (vtkIdType c = 0; c < count; ++c)
  {
    if (o.PerCell.count(c) == 0)
    {
      ++absent;
      absentFlat += AllCoplanar(cells, c) ? 1 : 0;
    }
  }
  HV_CHECK(absent == rejected + failed + absentFlat,
    absent << " cells without tetrahedra != rejected " << rejected << " + failed " << failed << " + flat "
           << absentFlat);
  std::ostringstream rejectedCount;
  rejectedCount << rejected << " cells have no split";
  const std::string warning = warnings->Find(rejectedCount.str());
  HV_CHECK(!warning.empty(), "no warning counting the " << rejected << " rejected cells");
  if (failed > 0)
  {
    std::ostringstream failedCount;
    failedCount << failed << " cells were not tetrahedralised by TetGen";
    HV_CHECK(!warnings->Find(failedCount.str()).empty(), "no warning counting the " << failed << " failed cells");
  }
  HV_CHECK(NoChildProcesses(), "a TetGen process is left behind");
  std::map<int, std::pair<int, int>> byKind; // kind -> cells, cells with tetrahedra
  for (vtkIdType c = 0; c < count; ++c)
  {
    ++byKind[kinds[c]].first;
    byKind[kinds[c]].second += o.PerCell.count(c) ? 1 : 0;
  }
  for (const auto& k : byKind)
  {
    std::cout << "  " << kKindNames[k.first] << ": " << k.second.first << " cells, " << k.second.second
              << " with tetrahedra\n";
  }

  // Sabotage: the cells TetGen gave interior points, alone in one batch; three of them
  // crash, fail and hang TetGen's process.
  std::vector<vtkIdType> chosen(o.WithNewPoints.begin(), o.WithNewPoints.end());
  HV_CHECK(chosen.size() >= 30, "only " << chosen.size() << " cells got interior points");
  chosen.resize(std::min<size_t>(chosen.size(), 60));
  vtkNew<vtkUnstructuredGrid> some;
  some->SetPoints(cells->GetPoints());
  std::vector<vtkIdType> expected; // tetrahedra of each chosen cell in the first run
  for (vtkIdType c : chosen)
  {
    vtkIdType n;
    const vtkIdType* ids;
    cells->GetCellPoints(c, n, ids);
    some->InsertNextCell(VTK_HEXAHEDRON, n, ids);
    expected.push_back(o.PerCell.at(c));
  }
  vtkNew<SabotagedFilter> sabotaged;
  sabotaged->Crash = 5;
  sabotaged->Fail = 17;
  sabotaged->Hang = 29;
  // AddressSanitizer's processes start and run several times slower: an honest cell
  // after a restarted process took over 0.5 s there (2 runs in 3, 2 loaded cores).
#if defined(__SANITIZE_ADDRESS__)
  const double cellTimeout = 2.0;
  const char* const tookTooLong = "29 (took more than 2 s";
#else
  const double cellTimeout = 0.5;
  const char* const tookTooLong = "29 (took more than 0.5 s";
#endif
  sabotaged->SetTetGenCellTimeout(cellTimeout);
  vtkNew<Warnings> sabotageWarnings;
  sabotaged->AddObserver(vtkCommand::WarningEvent, sabotageWarnings);
  sabotaged->SetInputData(some);
  // A thread allocating and locking beside the fork (the host application's threads).
  std::atomic<bool> stop(false);
  std::atomic<long> rounds(0);
  std::mutex lock;
  std::thread busy([&]() {
    while (!stop)
    {
      std::lock_guard<std::mutex> guard(lock);
      std::vector<std::string> junk(64, std::string(100, 'x'));
      rounds += static_cast<long>(junk.size() / 64);
    }
  });
  const auto sabotageStart = std::chrono::steady_clock::now();
  sabotaged->Update();
  const double sabotageSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - sabotageStart).count();
  stop = true;
  busy.join();
  const Outcome s = Inspect(sabotaged->GetOutput(), inputPoints);
  std::cout << "sabotaged: " << chosen.size() << " cells in " << sabotageSeconds << " s beside a thread ("
            << rounds << " rounds): TetGen " << sabotaged->GetNumberOfSteinerCells() << ", failed "
            << sabotaged->GetNumberOfTetGenFailedCells() << ", processes " << sabotaged->GetNumberOfTetGenProcesses()
            << "\n";
  for (const std::string& m : sabotageWarnings->Messages)
  {
    std::cout << "  warning: " << m;
  }
  const vtkIdType n = static_cast<vtkIdType>(chosen.size());
  HV_CHECK(s.NotPositive == 0, s.NotPositive << " tetrahedra are not positive");
  HV_CHECK(sabotaged->GetNumberOfTetGenFailedCells() == 3,
    sabotaged->GetNumberOfTetGenFailedCells() << " failed cells, expected the 3 sabotaged");
  HV_CHECK(sabotaged->GetNumberOfSteinerCells() + sabotaged->GetNumberOfFiveSplitCells() +
        sabotaged->GetNumberOfSixSplitCells() + 3 == n,
    "the rest of the batch was not tetrahedralised");
  // One process for the batch, one more after each of the two that killed theirs.
  HV_CHECK(sabotaged->GetNumberOfTetGenProcesses() == 3,
    sabotaged->GetNumberOfTetGenProcesses() << " processes, expected 3");
  for (vtkIdType c = 0; c < n; ++c)
  {
    const bool lost = c == 5 || c == 17 || c == 29;
    const vtkIdType got = s.PerCell.count(c) ? s.PerCell.at(c) : 0;
    HV_CHECK(lost ? got == 0 : got == expected[c],
      "cell " << c << ": " << got << " tetrahedra, " << (lost ? 0 : expected[c]) << " expected");
  }
  const std::string failure = sabotageWarnings->Find("were not tetrahedralised by TetGen");
  HV_CHECK(failure.find("5 (its process was killed by signal 6") != std::string::npos &&
      failure.find("17 (TetGen failed (code 7))") != std::string::npos &&
      failure.find(tookTooLong) != std::string::npos,
    "the warning does not name the three cells and why: " << failure);
  HV_CHECK(NoChildProcesses(), "a TetGen process is left behind");
  return EXIT_SUCCESS;
}
