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

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <sstream>
#include <string>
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

// Why a cell's boundary is not given to TetGen (its error path frees memory twice on
// the inputs it rejects; these are the ones it rejects).
enum BoundaryDefect
{
  kBoundaryValid = 0,
  kRepeatedPoints,
  kZeroAreaFace,
  kOpenSurface,
  kSelfIntersecting,
  kNumberOfDefects
};
const char* const kDefectNames[kNumberOfDefects] = { "", "repeated points", "zero-area faces",
  "an open surface", "faces that intersect each other" };

/// One cell for TetGen, as plain arrays (the child process touches no VTK object).
struct TetGenJob
{
  vtkIdType Source = -1;
  vtkIdType Corners[8];           // the hexahedron's global ids (for interpolation)
  std::vector<vtkIdType> Ids;     // global id of each local point
  std::vector<double> Points;     // 3 coordinates per local point
  std::vector<int> Triangles;     // 3 local points per boundary triangle, outward alike
  double Enclosed = 0.0;          // volume the triangles enclose
  double Scale = 0.0;             // largest distance between two points
};

struct TetGenResult
{
  bool Done = false;
  int Status = 0;
  std::vector<double> Points;
  std::vector<int> Tetrahedra;
  std::string Failure;
};

/**
 * The cell's boundary for TetGen: corners that share an id (wedges, pyramids, collapsed
 * edges) merged, collapsed triangles dropped; then, with exact predicates, the checks
 * that make it a valid piecewise linear complex: distinct coordinates, no zero-area
 * triangle, a closed oriented surface (every edge in two triangles, once each way), no
 * two triangles cutting through, touching or overlapping each other beyond the edge or
 * the point they share.
 */
BoundaryDefect PrepareBoundary(
  vtkPoints* points, const vtkIdType ids[8], const std::array<std::array<int, 3>, 12>& triangles, TetGenJob& job)
{
  int local[8];
  std::vector<Kernel::Point_3> p;
  for (int k = 0; k < 8; ++k)
  {
    job.Corners[k] = ids[k];
    local[k] = -1;
    for (int j = 0; j < k && local[k] < 0; ++j)
    {
      local[k] = ids[j] == ids[k] ? local[j] : -1;
    }
    if (local[k] < 0)
    {
      local[k] = static_cast<int>(job.Ids.size());
      job.Ids.push_back(ids[k]);
      double x[3];
      points->GetPoint(ids[k], x);
      job.Points.insert(job.Points.end(), x, x + 3);
      p.emplace_back(x[0], x[1], x[2]);
    }
  }
  for (size_t a = 0; a < p.size(); ++a)
  {
    for (size_t b = a + 1; b < p.size(); ++b)
    {
      if (p[a] == p[b])
      {
        return kRepeatedPoints;
      }
      job.Scale = std::max(job.Scale, std::sqrt(CGAL::to_double(CGAL::squared_distance(p[a], p[b]))));
    }
  }
  if (p.size() < 4)
  {
    return kRepeatedPoints;
  }
  std::vector<std::array<int, 3>> tri;
  for (const std::array<int, 3>& t : triangles)
  {
    const std::array<int, 3> l = { local[t[0]], local[t[1]], local[t[2]] };
    if (l[0] == l[1] || l[1] == l[2] || l[0] == l[2])
    {
      continue;
    }
    if (CGAL::collinear(p[l[0]], p[l[1]], p[l[2]]))
    {
      return kZeroAreaFace;
    }
    tri.push_back(l);
  }
  std::vector<std::pair<int, int>> edges;
  for (const std::array<int, 3>& t : tri)
  {
    for (int e = 0; e < 3; ++e)
    {
      edges.emplace_back(t[e], t[(e + 1) % 3]);
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t k = 0; k < p.size(); ++k)
  {
    const bool used = std::any_of(
      tri.begin(), tri.end(), [k](const std::array<int, 3>& t) { return std::count(t.begin(), t.end(), int(k)) > 0; });
    if (!used)
    {
      return kOpenSurface;
    }
  }
  for (size_t e = 0; e < edges.size(); ++e)
  {
    const bool repeated = e + 1 < edges.size() && edges[e + 1] == edges[e];
    if (repeated ||
      !std::binary_search(edges.begin(), edges.end(), std::make_pair(edges[e].second, edges[e].first)))
    {
      return kOpenSurface;
    }
  }
  auto triangle = [&](const std::array<int, 3>& t) { return Kernel::Triangle_3(p[t[0]], p[t[1]], p[t[2]]); };
  for (size_t i = 0; i < tri.size(); ++i)
  {
    for (size_t j = i + 1; j < tri.size(); ++j)
    {
      int sharedI[3], freeI[3], freeJ[3], shared = 0, nfi = 0, nfj = 0;
      for (int a = 0; a < 3; ++a)
      {
        if (std::find(tri[j].begin(), tri[j].end(), tri[i][a]) != tri[j].end())
        {
          sharedI[shared++] = tri[i][a];
        }
        else
        {
          freeI[nfi++] = tri[i][a];
        }
      }
      for (int b = 0; b < 3; ++b)
      {
        if (std::find(tri[i].begin(), tri[i].end(), tri[j][b]) == tri[i].end())
        {
          freeJ[nfj++] = tri[j][b];
        }
      }
      bool cut = false;
      if (shared == 0)
      {
        cut = CGAL::do_intersect(triangle(tri[i]), triangle(tri[j]));
      }
      else if (shared == 1)
      {
        // They meet at the shared point; any more of the (convex) intersection reaches
        // the edge opposite that point in one of them.
        cut = CGAL::do_intersect(Kernel::Segment_3(p[freeI[0]], p[freeI[1]]), triangle(tri[j])) ||
          CGAL::do_intersect(Kernel::Segment_3(p[freeJ[0]], p[freeJ[1]]), triangle(tri[i]));
      }
      else if (shared == 2)
      {
        // Across their common edge they only overlap when folded flat onto each other.
        const Kernel::Point_3& a = p[sharedI[0]];
        const Kernel::Point_3& b = p[sharedI[1]];
        cut = CGAL::coplanar(a, b, p[freeI[0]], p[freeJ[0]]) &&
          CGAL::coplanar_orientation(a, b, p[freeI[0]], p[freeJ[0]]) == CGAL::POSITIVE;
      }
      else
      {
        cut = true;
      }
      if (cut)
      {
        return kSelfIntersecting;
      }
    }
  }
  job.Triangles.reserve(3 * tri.size());
  for (const std::array<int, 3>& t : tri)
  {
    job.Triangles.insert(job.Triangles.end(), t.begin(), t.end());
    const double* a = &job.Points[3 * t[0]];
    const double* b = &job.Points[3 * t[1]];
    const double* c = &job.Points[3 * t[2]];
    job.Enclosed += (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
                      a[2] * (b[0] * c[1] - b[1] * c[0])) / 6.0;
  }
  return kBoundaryValid;
}

template <typename T>
void Append(std::vector<char>& buffer, const T* values, size_t count)
{
  const char* bytes = reinterpret_cast<const char*>(values);
  buffer.insert(buffer.end(), bytes, bytes + count * sizeof(T));
}

bool WriteAll(int fd, const std::vector<char>& buffer)
{
  size_t written = 0;
  while (written < buffer.size())
  {
    const ssize_t n = ::write(fd, buffer.data() + written, buffer.size() - written);
    if (n < 0 && errno == EINTR)
    {
      continue;
    }
    if (n <= 0)
    {
      return false;
    }
    written += static_cast<size_t>(n);
  }
  return true;
}

using Tetrahedralizer = std::function<int(const TetGenJob&, std::vector<double>&, std::vector<int>&)>;

// Record header on the pipe: batch index (-1 ends the batch), status, points, tetrahedra.
constexpr size_t kHeaderBytes = 4 * sizeof(int32_t);
// Bounds on what a record may announce (an 8-point cell gets a few dozen tetrahedra).
constexpr int32_t kMaximumRecordItems = 1 << 20;

/**
 * Jobs [begin, end) in one forked child, results piped back one record per cell as soon
 * as it is done. Returns the first job without a result (end when all have one) and in
 * `failure` why it has none; `started` is false when no process could be started.
 * Between the records the parent waits at most `timeout` seconds, then kills the child.
 * The child is always reaped here, also when another process holds a copy of the write
 * end (a fork from another thread) and the pipe never reports its end.
 */
size_t RunBatch(const std::vector<TetGenJob>& jobs, size_t begin, size_t end, double timeout,
  const Tetrahedralizer& run, std::vector<TetGenResult>& results, std::string& failure, bool& started)
{
  started = false;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
  {
    failure = std::string("no pipe for TetGen's process: ") + std::strerror(errno);
    return begin;
  }
  const pid_t pid = ::fork();
  if (pid < 0)
  {
    failure = std::string("TetGen's process could not be started: ") + std::strerror(errno);
    ::close(fds[0]);
    ::close(fds[1]);
    return begin;
  }
  if (pid == 0)
  {
    // The child: TetGen and the pipe only, then _exit (no atexit handler, static
    // destructor or stdio flush of the parent's state runs twice). TetGen prints its
    // errors on stdout; the parent reports them instead. The host's crash handlers
    // (VTK's logger prints a stack trace on SIGABRT) are not for a
    // child dying of TetGen's double free: the default action, so the parent sees the signal.
    ::close(fds[0]);
    for (int s : { SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGPIPE })
    {
      ::signal(s, SIG_DFL);
    }
    const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC);
    if (null >= 0)
    {
      ::dup2(null, STDOUT_FILENO);
      ::close(null);
    }
    std::vector<char> record;
    std::vector<double> outPoints;
    std::vector<int> outTets;
    for (size_t j = begin; j < end; ++j)
    {
      outPoints.clear();
      outTets.clear();
      int32_t status = 0;
      try
      {
        status = run(jobs[j], outPoints, outTets);
      }
      catch (...)
      {
        status = -1;
      }
      int32_t header[4] = { static_cast<int32_t>(j - begin), status, 0, 0 };
      if (status == 0 && outPoints.size() / 3 < size_t(kMaximumRecordItems) &&
        outTets.size() / 4 < size_t(kMaximumRecordItems))
      {
        header[2] = static_cast<int32_t>(outPoints.size() / 3);
        header[3] = static_cast<int32_t>(outTets.size() / 4);
      }
      else if (status == 0)
      {
        header[1] = -2;
      }
      record.clear();
      Append(record, header, 4);
      Append(record, outPoints.data(), 3 * static_cast<size_t>(header[2]));
      for (size_t t = 0; t < 4 * static_cast<size_t>(header[3]); ++t)
      {
        const int32_t v = outTets[t];
        Append(record, &v, 1);
      }
      if (!WriteAll(fds[1], record))
      {
        ::_exit(2);
      }
    }
    const int32_t last[4] = { -1, 0, 0, 0 };
    record.clear();
    Append(record, last, 4);
    ::_exit(WriteAll(fds[1], record) ? 0 : 2);
  }

  started = true;
  ::close(fds[1]);
  ::fcntl(fds[0], F_SETFL, ::fcntl(fds[0], F_GETFL) | O_NONBLOCK);
  std::vector<char> buffer;
  size_t parsed = 0, next = begin;
  bool finished = false, corrupt = false, timedOut = false, reaped = false;
  int status = 0;
  auto parse = [&]() {
    while (!finished && !corrupt && buffer.size() - parsed >= kHeaderBytes)
    {
      int32_t header[4];
      std::memcpy(header, buffer.data() + parsed, kHeaderBytes);
      if (header[0] == -1)
      {
        finished = true;
        break;
      }
      if (header[0] != static_cast<int32_t>(next - begin) || header[2] < 0 || header[3] < 0 ||
        header[2] >= kMaximumRecordItems || header[3] >= kMaximumRecordItems)
      {
        corrupt = true;
        break;
      }
      const size_t pointBytes = 3 * sizeof(double) * size_t(header[2]);
      const size_t tetBytes = 4 * sizeof(int32_t) * size_t(header[3]);
      if (buffer.size() - parsed < kHeaderBytes + pointBytes + tetBytes)
      {
        break;
      }
      TetGenResult& r = results[next];
      r.Done = true;
      r.Status = header[1];
      r.Points.resize(3 * size_t(header[2]));
      if (pointBytes > 0) // a failed cell sends none (and memcpy takes no null pointer)
      {
        std::memcpy(r.Points.data(), buffer.data() + parsed + kHeaderBytes, pointBytes);
      }
      r.Tetrahedra.resize(4 * size_t(header[3]));
      for (size_t t = 0; t < r.Tetrahedra.size(); ++t)
      {
        int32_t v;
        std::memcpy(&v, buffer.data() + parsed + kHeaderBytes + pointBytes + t * sizeof(int32_t), sizeof v);
        r.Tetrahedra[t] = v;
      }
      parsed += kHeaderBytes + pointBytes + tetBytes;
      ++next;
    }
  };
  auto drain = [&]() {
    char chunk[65536];
    for (;;)
    {
      const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
      if (n > 0)
      {
        buffer.insert(buffer.end(), chunk, chunk + n);
        continue;
      }
      if (n < 0 && errno == EINTR)
      {
        continue;
      }
      break;
    }
    parse();
  };
  auto lastData = std::chrono::steady_clock::now();
  while (!finished && !corrupt)
  {
    pollfd pfd = { fds[0], POLLIN, 0 };
    const int ready = ::poll(&pfd, 1, 100);
    if (ready < 0 && errno != EINTR)
    {
      break;
    }
    if (ready > 0)
    {
      char chunk[65536];
      const ssize_t n = ::read(fds[0], chunk, sizeof chunk);
      if (n > 0)
      {
        buffer.insert(buffer.end(), chunk, chunk + n);
        lastData = std::chrono::steady_clock::now();
        parse();
        continue;
      }
      if (n == 0 || (errno != EAGAIN && errno != EINTR))
      {
        break; // every write end closed: the child is gone
      }
      continue;
    }
    const pid_t w = ::waitpid(pid, &status, WNOHANG);
    if (w == pid || (w < 0 && errno == ECHILD))
    {
      reaped = true; // gone, with what it wrote still in the pipe
      drain();
      break;
    }
    const double quiet = std::chrono::duration<double>(std::chrono::steady_clock::now() - lastData).count();
    if (quiet > timeout)
    {
      ::kill(pid, SIGKILL);
      timedOut = true;
      break;
    }
  }
  ::close(fds[0]);
  bool statusKnown = reaped;
  if (!reaped)
  {
    pid_t w;
    while ((w = ::waitpid(pid, &status, 0)) < 0 && errno == EINTR)
    {
    }
    statusKnown = w == pid;
  }
  if (next < end)
  {
    std::ostringstream why;
    if (timedOut)
    {
      why << "took more than " << timeout << " s (its process was killed)";
    }
    else if (corrupt)
    {
      why << "its process wrote an unreadable result";
    }
    else if (statusKnown && WIFSIGNALED(status))
    {
      why << "its process was killed by signal " << WTERMSIG(status) << " (" << ::strsignal(WTERMSIG(status))
          << ")";
    }
    else if (statusKnown && WIFEXITED(status) && WEXITSTATUS(status) != 0)
    {
      why << "its process exited with status " << WEXITSTATUS(status);
    }
    else
    {
      why << "its process ended without a result";
    }
    failure = why.str();
  }
  return next;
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
  this->NumberOfRejectedCells = this->NumberOfTetGenFailedCells = this->NumberOfTetGenProcesses = 0;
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
  std::vector<vtkIdType> inverted, degenerate;
  std::vector<vtkIdType> rejected[kNumberOfDefects];
  std::vector<TetGenJob> jobs;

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
      // A cell with volume at its centre whose faces enclose none (corners across it
      // sharing an id pinch it) has no split: its tetrahedra would all be flat.
      const double tolerance = 1e-9 * scale * scale * scale;
      return std::abs(enclosed) > tolerance && std::abs(sum - std::abs(enclosed)) <= tolerance;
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
    // each other has no tetrahedralisation). The triangles turn the way their faces do.
    std::array<std::array<int, 3>, 12> triangles;
    for (int f = 0; f < 6; ++f)
    {
      int m = 0;
      while (hvn::kHexFaces[f][m] != diagonals[f].first && hvn::kHexFaces[f][m] != diagonals[f].second)
      {
        ++m;
      }
      triangles[2 * f] = { hvn::kHexFaces[f][m], hvn::kHexFaces[f][(m + 1) % 4], hvn::kHexFaces[f][(m + 2) % 4] };
      triangles[2 * f + 1] = { hvn::kHexFaces[f][m], hvn::kHexFaces[f][(m + 2) % 4],
        hvn::kHexFaces[f][(m + 3) % 4] };
    }
    TetGenJob job;
    job.Source = source;
    const BoundaryDefect defect = PrepareBoundary(points, ids, triangles, job);
    if (defect != kBoundaryValid)
    {
      rejected[defect].push_back(source);
      continue;
    }
    jobs.push_back(std::move(job));
  }

  // TetGen, in child processes (never in this one: a crash there would take the host
  // application with it).
  std::vector<TetGenResult> results(jobs.size());
  const Tetrahedralizer run = [this](const TetGenJob& job, std::vector<double>& outPoints, std::vector<int>& outTets) {
    return this->TetrahedralizeBoundary(job.Source, static_cast<int>(job.Ids.size()), job.Points.data(),
      static_cast<int>(job.Triangles.size() / 3), job.Triangles.data(), outPoints, outTets);
  };
  for (size_t next = 0; next < jobs.size() && !this->CheckAbort();)
  {
    const size_t end = std::min(jobs.size(), next + static_cast<size_t>(this->TetGenBatchSize));
    std::string failure;
    bool started = false;
    const size_t stop = RunBatch(jobs, next, end, this->TetGenCellTimeout, run, results, failure, started);
    if (!started)
    {
      for (size_t j = next; j < jobs.size(); ++j)
      {
        results[j].Failure = failure;
      }
      break;
    }
    ++this->NumberOfTetGenProcesses;
    if (stop < end)
    {
      results[stop].Failure = failure; // that cell only: the rest of the batch runs again
    }
    next = std::min(end, stop + 1);
  }
  std::vector<std::pair<vtkIdType, std::string>> failed;
  vtkNew<vtkIdList> corners;
  corners->SetNumberOfIds(8);
  for (size_t j = 0; j < jobs.size(); ++j)
  {
    const TetGenJob& job = jobs[j];
    const TetGenResult& r = results[j];
    const size_t n = job.Ids.size();
    const size_t outPoints = r.Points.size() / 3;
    std::string why = r.Failure;
    if (why.empty() && !r.Done)
    {
      why = "not run";
    }
    else if (why.empty() && r.Status != 0)
    {
      why = r.Status == -2 ? "TetGen's output was too large" : "TetGen failed (code " + std::to_string(r.Status) + ")";
    }
    else if (why.empty() && (outPoints < n || r.Tetrahedra.empty() ||
               !std::equal(job.Points.begin(), job.Points.end(), r.Points.begin())))
    {
      why = "TetGen's output does not keep the cell's points";
    }
    double sum = 0.0;
    for (size_t t = 0; why.empty() && t < r.Tetrahedra.size() / 4; ++t)
    {
      hvn::Vec3<double> v[4] = {};
      for (int k = 0; k < 4; ++k)
      {
        const int i = r.Tetrahedra[4 * t + k];
        if (i < 0 || static_cast<size_t>(i) >= outPoints || !std::isfinite(r.Points[3 * i]) ||
          !std::isfinite(r.Points[3 * i + 1]) || !std::isfinite(r.Points[3 * i + 2]))
        {
          why = "TetGen's output is invalid";
          break;
        }
        v[k] = hvn::Vec3<double>(r.Points[3 * i], r.Points[3 * i + 1], r.Points[3 * i + 2]);
      }
      if (!why.empty())
      {
        break;
      }
      sum += std::abs(glm::dot(v[1] - v[0], glm::cross(v[2] - v[0], v[3] - v[0]))) / 6.0;
    }
    // The same test as a split's: tetrahedra that fill the cell without overlapping.
    if (why.empty() && std::abs(sum - std::abs(job.Enclosed)) > 1e-9 * job.Scale * job.Scale * job.Scale)
    {
      why = "TetGen's tetrahedra do not fill the cell";
    }
    if (!why.empty())
    {
      failed.emplace_back(job.Source, why);
      continue;
    }
    // Steiner points get the trilinear interpolation of the corner data.
    std::vector<vtkIdType> global(job.Ids);
    global.resize(outPoints);
    hvn::Vec3<double> x[8], a[8];
    for (int k = 0; k < 8; ++k)
    {
      double p[3];
      inPoints->GetPoint(job.Corners[k], p);
      x[k] = hvn::Vec3<double>(p[0], p[1], p[2]);
      corners->SetId(k, job.Corners[k]);
    }
    hvn::TrilinearCoefficients(x, a);
    for (size_t k = n; k < outPoints; ++k)
    {
      const hvn::Vec3<double> p(r.Points[3 * k], r.Points[3 * k + 1], r.Points[3 * k + 2]);
      hvn::Vec3<double> rst;
      hvn::InvertTrilinear(a, p, hvn::Vec3<double>(0.5), 50, 1e-14, 1e-14, rst);
      double weights[8];
      for (int q = 0; q < 8; ++q)
      {
        const int* cp = hvn::kCornerParametric[q];
        weights[q] = (cp[0] ? rst.x : 1 - rst.x) * (cp[1] ? rst.y : 1 - rst.y) * (cp[2] ? rst.z : 1 - rst.z);
      }
      global[k] = points->InsertNextPoint(p.x, p.y, p.z);
      outPD->InterpolatePoint(inPD, global[k], corners, weights);
    }
    for (size_t t = 0; t < r.Tetrahedra.size() / 4; ++t)
    {
      const int* v = &r.Tetrahedra[4 * t];
      emit(global[v[0]], global[v[1]], global[v[2]], global[v[3]], job.Source);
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
  this->NumberOfTwistedCells = static_cast<vtkIdType>(rejected[kSelfIntersecting].size());
  std::vector<vtkIdType> allRejected;
  std::ostringstream reasons;
  for (int d = kBoundaryValid + 1; d < kNumberOfDefects; ++d)
  {
    allRejected.insert(allRejected.end(), rejected[d].begin(), rejected[d].end());
    if (!rejected[d].empty())
    {
      reasons << (reasons.tellp() > 0 ? ", " : "") << rejected[d].size() << " with " << kDefectNames[d];
    }
  }
  std::sort(allRejected.begin(), allRejected.end());
  this->NumberOfRejectedCells = static_cast<vtkIdType>(allRejected.size());
  if (!allRejected.empty())
  {
    vtkWarningMacro(<< allRejected.size() << " cells have no split into tetrahedra and a boundary TetGen cannot take ("
                    << reasons.str() << "): " << IdList(allRejected) << "; they are left out.");
  }
  this->NumberOfTetGenFailedCells = static_cast<vtkIdType>(failed.size());
  if (!failed.empty())
  {
    std::ostringstream list;
    for (size_t i = 0; i < failed.size() && i < 10; ++i)
    {
      list << (i ? "; " : "") << failed[i].first << " (" << failed[i].second << ")";
    }
    if (failed.size() > 10)
    {
      list << "; ... (" << failed.size() << " in all)";
    }
    vtkWarningMacro(<< failed.size() << " cells were not tetrahedralised by TetGen: " << list.str()
                    << "; they are left out.");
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
  os << indent << "NumberOfInvertedCells: " << this->NumberOfInvertedCells << "\n";
  os << indent << "NumberOfDegenerateCells: " << this->NumberOfDegenerateCells << "\n";
  os << indent << "NumberOfTwistedCells: " << this->NumberOfTwistedCells << "\n";
  os << indent << "NumberOfRejectedCells: " << this->NumberOfRejectedCells << "\n";
  os << indent << "NumberOfTetGenFailedCells: " << this->NumberOfTetGenFailedCells << "\n";
  os << indent << "NumberOfTetGenProcesses: " << this->NumberOfTetGenProcesses << "\n";
  os << indent << "NumberOfDroppedTetrahedra: " << this->NumberOfDroppedTetrahedra << "\n";
  os << indent << "NumberOfSkippedCells: " << this->NumberOfSkippedCells << "\n";
  os << indent << "TetGenBatchSize: " << this->TetGenBatchSize << "\n";
  os << indent << "TetGenCellTimeout: " << this->TetGenCellTimeout << "\n";
}

int vtkHexahedraToTetrahedra::TetrahedralizeBoundary(vtkIdType, int numberOfPoints, const double* points,
  int numberOfTriangles, const int* triangles, std::vector<double>& outPoints, std::vector<int>& outTetrahedra)
{
  tetgenio in, out;
  in.numberofpoints = numberOfPoints;
  in.pointlist = new REAL[3 * numberOfPoints];
  std::copy(points, points + 3 * numberOfPoints, in.pointlist);
  in.numberoffacets = numberOfTriangles;
  in.facetlist = new tetgenio::facet[numberOfTriangles];
  in.facetmarkerlist = nullptr;
  for (int t = 0; t < numberOfTriangles; ++t)
  {
    tetgenio::facet& facet = in.facetlist[t];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    std::copy(triangles + 3 * t, triangles + 3 * t + 3, facet.polygonlist[0].vertexlist);
  }
  char switches[] = "pYQ";
  try
  {
    tetrahedralize(switches, &in, &out);
  }
  catch (int code)
  {
    return code > 0 ? code : 1;
  }
  catch (...)
  {
    return 1;
  }
  if (out.numberoftetrahedra <= 0 || out.numberofcorners != 4)
  {
    return 1;
  }
  outPoints.assign(out.pointlist, out.pointlist + 3 * out.numberofpoints);
  outTetrahedra.assign(out.tetrahedronlist, out.tetrahedronlist + 4 * out.numberoftetrahedra);
  return 0;
}
