// The boxes the Hexahedral Volume representation hands ParaView to order the ranks by
// when each keeps its piece (Use Data Partitions), without MPI: the pieces' boxes go
// through vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes and then through
// ParaView's own vtkOrderedCompositingHelper, as vtkIceTCompositePass orders the ranks.
// The order must put every piece a ray enters before every piece it enters later, for
// rays from many perspective and parallel cameras, on the MPI test's layout (slabs
// apart along x, an empty rank), grids and random layouts with and without space
// between the pieces, with empty ranks. The cells must partition the pieces' union and
// hold their pieces. The pieces' own boxes must fail on the MPI test's layout (what the
// representation handed ParaView before), and overlapping or interlocked pieces must be
// reported and keep their boxes.
#include "vtkBoundingBox.h"
#include "vtkCamera.h"
#include "vtkHexahedralVolumeRepresentation.h"
#include "vtkNew.h"
#include "vtkOrderedCompositingHelper.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace
{
using Boxes = std::vector<vtkBoundingBox>;
int Failures = 0;

void Check(bool ok, const std::string& message)
{
  std::printf("%s%s\n", ok ? "ok:   " : "FAIL: ", message.c_str());
  Failures += ok ? 0 : 1;
}

vtkBoundingBox Box(double x0, double x1, double y0, double y1, double z0, double z1)
{
  return vtkBoundingBox(x0, x1, y0, y1, z0, z1);
}

// Where a ray enters the box, if it crosses a part of positive length (t >= 0 only).
bool Enter(const double origin[3], const double direction[3], const vtkBoundingBox& box, double& t)
{
  double lo = 0.0, hi = 1e300;
  for (int a = 0; a < 3; ++a)
  {
    const double min = box.GetMinPoint()[a], max = box.GetMaxPoint()[a];
    if (direction[a] == 0.0)
    {
      if (origin[a] <= min || origin[a] >= max)
      {
        return false;
      }
      continue;
    }
    double t0 = (min - origin[a]) / direction[a], t1 = (max - origin[a]) / direction[a];
    if (t0 > t1)
    {
      std::swap(t0, t1);
    }
    lo = std::max(lo, t0);
    hi = std::min(hi, t1);
  }
  t = lo;
  return hi - lo > 1e-9;
}

// Rays from one camera towards random points of the union: the number of rays along
// which the order puts a piece entered later before one entered earlier.
int Misordered(const Boxes& pieces, const std::vector<int>& order, vtkCamera* camera,
  const vtkBoundingBox& all, std::mt19937& random)
{
  std::vector<int> position(pieces.size(), -1);
  for (size_t i = 0; i < order.size(); ++i)
  {
    position[order[i]] = static_cast<int>(i);
  }
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int wrong = 0;
  for (int ray = 0; ray < 300; ++ray)
  {
    double target[3], origin[3], direction[3];
    for (int a = 0; a < 3; ++a)
    {
      target[a] = all.GetMinPoint()[a] + unit(random) * all.GetLength(a);
    }
    if (camera->GetParallelProjection())
    {
      camera->GetDirectionOfProjection(direction);
      for (int a = 0; a < 3; ++a)
      {
        origin[a] = target[a] - 10.0 * all.GetDiagonalLength() * direction[a];
      }
    }
    else
    {
      camera->GetPosition(origin);
      for (int a = 0; a < 3; ++a)
      {
        direction[a] = target[a] - origin[a];
      }
    }
    std::vector<std::pair<double, int>> hits;
    for (size_t rank = 0; rank < pieces.size(); ++rank)
    {
      double t;
      if (pieces[rank].IsValid() && Enter(origin, direction, pieces[rank], t))
      {
        hits.emplace_back(t, position[rank]);
      }
    }
    std::sort(hits.begin(), hits.end());
    for (size_t i = 1; i < hits.size(); ++i)
    {
      if (hits[i].second < hits[i - 1].second)
      {
        ++wrong;
        break;
      }
    }
  }
  return wrong;
}

// Cameras around the union, at 1.2 to 4 diagonals from its centre, perspective
// (`parallel` false) or parallel: the views from which the ordering boxes' order
// misorders some ray, of `views`.
int WrongViews(const Boxes& pieces, const Boxes& ordering, bool parallel, int views,
  std::mt19937& random, bool& permutations)
{
  vtkBoundingBox all;
  for (const auto& piece : pieces)
  {
    if (piece.IsValid())
    {
      all.AddBox(piece);
    }
  }
  double centre[3];
  all.GetCenter(centre);
  vtkNew<vtkOrderedCompositingHelper> helper;
  helper->SetBoundingBoxes(ordering);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> distance(1.2, 4.0);
  int wrong = 0;
  permutations = true;
  for (int view = 0; view < views; ++view)
  {
    double d[3] = { normal(random), normal(random), normal(random) };
    const double length = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    const double r = distance(random) * all.GetDiagonalLength() / length;
    vtkNew<vtkCamera> camera;
    camera->SetFocalPoint(centre);
    camera->SetPosition(centre[0] + r * d[0], centre[1] + r * d[1], centre[2] + r * d[2]);
    camera->SetParallelProjection(parallel ? 1 : 0);
    std::vector<int> order = helper->ComputeSortOrder(camera);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (size_t i = 0; i < sorted.size(); ++i)
    {
      permutations = permutations && sorted.size() == pieces.size() && sorted[i] == int(i);
    }
    if (!permutations)
    {
      return views;
    }
    wrong += Misordered(pieces, order, camera, all, random) > 0 ? 1 : 0;
  }
  return wrong;
}

// The cells hold their pieces, empty pieces get invalid cells, the cells' interiors
// are apart and fill the pieces' bounding box.
bool IsPartition(const Boxes& pieces, const Boxes& cells)
{
  if (cells.size() != pieces.size())
  {
    return false;
  }
  vtkBoundingBox all;
  double volume = 0.0;
  for (size_t i = 0; i < pieces.size(); ++i)
  {
    if (pieces[i].IsValid() != cells[i].IsValid())
    {
      return false;
    }
    if (!pieces[i].IsValid())
    {
      continue;
    }
    all.AddBox(pieces[i]);
    volume += cells[i].GetLength(0) * cells[i].GetLength(1) * cells[i].GetLength(2);
    for (int a = 0; a < 3; ++a)
    {
      if (pieces[i].GetMinPoint()[a] < cells[i].GetMinPoint()[a] ||
        pieces[i].GetMaxPoint()[a] > cells[i].GetMaxPoint()[a])
      {
        return false;
      }
    }
    for (size_t j = 0; j < i; ++j)
    {
      bool apart = !cells[j].IsValid();
      for (int a = 0; a < 3 && !apart; ++a)
      {
        apart = cells[i].GetMaxPoint()[a] <= cells[j].GetMinPoint()[a] ||
          cells[j].GetMaxPoint()[a] <= cells[i].GetMinPoint()[a];
      }
      if (!apart)
      {
        return false;
      }
    }
  }
  vtkBoundingBox covered;
  for (const auto& cell : cells)
  {
    if (cell.IsValid())
    {
      covered.AddBox(cell);
    }
  }
  const double whole = all.GetLength(0) * all.GetLength(1) * all.GetLength(2);
  return covered == all && std::abs(volume - whole) <= 1e-9 * whole;
}

// Splits `cell` at random planes into up to `count` cells; each becomes a piece,
// shrunk by a random margin on each side with probability `shrink` (space between
// pieces) or kept whole (pieces that touch).
void RandomLayout(
  const vtkBoundingBox& cell, int count, double shrink, std::mt19937& random, Boxes& out)
{
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  if (count <= 1)
  {
    double b[6];
    cell.GetBounds(b);
    if (unit(random) < shrink)
    {
      for (int a = 0; a < 3; ++a)
      {
        const double length = b[2 * a + 1] - b[2 * a];
        b[2 * a] += 0.2 * unit(random) * length;
        b[2 * a + 1] -= 0.2 * unit(random) * length;
      }
    }
    out.emplace_back(b);
    return;
  }
  const int axis = static_cast<int>(unit(random) * 3.0) % 3;
  const double f = 0.25 + 0.5 * unit(random);
  double lower[6], upper[6];
  cell.GetBounds(lower);
  cell.GetBounds(upper);
  lower[2 * axis + 1] = upper[2 * axis] = lower[2 * axis] + f * cell.GetLength(axis);
  const int first = 1 + static_cast<int>(unit(random) * (count - 1));
  RandomLayout(vtkBoundingBox(lower), first, shrink, random, out);
  RandomLayout(vtkBoundingBox(upper), count - first, shrink, random, out);
}

// The pieces in a random order of ranks, with `empty` empty ranks among them.
Boxes Shuffled(Boxes pieces, int empty, std::mt19937& random)
{
  pieces.insert(pieces.end(), empty, vtkBoundingBox());
  std::shuffle(pieces.begin(), pieces.end(), random);
  return pieces;
}

void CheckLayout(const std::string& name, const Boxes& pieces, std::mt19937& random, int views)
{
  Boxes cells;
  const bool separable = vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(pieces, cells);
  Check(separable, name + ": every piece parted from the others by planes");
  Check(IsPartition(pieces, cells),
    name + ": the cells hold their pieces and partition their union");
  for (bool parallel : { false, true })
  {
    bool permutations = false;
    const int wrong = WrongViews(pieces, cells, parallel, views, random, permutations);
    Check(permutations && wrong == 0,
      name + (parallel ? ", parallel" : ", perspective") + ": the ranks in visibility order from " +
        std::to_string(views - wrong) + " of " + std::to_string(views) + " views");
  }
}
}

int TestHexahedralVolumeOrderingBoxes(int, char*[])
{
  std::mt19937 random(18);

  // The MPI test's layout: three unit slabs 0.15 apart along x on ranks 0, 1 and 3,
  // rank 2 empty.
  const Boxes slabs = { Box(0, 1, 0, 1, 0, 1), Box(1.15, 2.15, 0, 1, 0, 1), vtkBoundingBox(),
    Box(2.3, 3.3, 0, 1, 0, 1) };
  CheckLayout("slabs apart, one empty rank", slabs, random, 200);
  {
    // What the representation handed ParaView before: the pieces' own boxes, which
    // touch nowhere and so are composited in rank order.
    bool permutations = false;
    const int wrong = WrongViews(slabs, slabs, false, 200, random, permutations);
    Check(permutations && wrong > 50,
      "slabs apart, their own boxes: misordered from " + std::to_string(wrong) + " of 200 views");
    vtkNew<vtkOrderedCompositingHelper> helper;
    helper->SetBoundingBoxes(slabs);
    vtkNew<vtkCamera> camera;
    camera->SetFocalPoint(1.65, 0.5, 0.5);
    camera->SetPosition(1.65 + 3.2, 0.5 - 4.6, 0.5 + 2.4);
    const std::vector<int> order = helper->ComputeSortOrder(camera);
    Check(order == std::vector<int>({ 0, 1, 2, 3 }),
      "slabs apart, their own boxes, the MPI test's camera: rank order, back slab first");
    Boxes cells;
    vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(slabs, cells);
    helper->SetBoundingBoxes(cells);
    std::vector<int> fixed = helper->ComputeSortOrder(camera);
    // The empty rank may go anywhere.
    fixed.erase(std::remove(fixed.begin(), fixed.end(), 2), fixed.end());
    Check(fixed == std::vector<int>({ 3, 1, 0 }),
      "slabs apart, the cells, the MPI test's camera: front slab first");
  }

  // Slabs that touch: the cells are the pieces' boxes.
  const Boxes touching = { Box(0, 1, 0, 1, 0, 1), Box(1, 2, 0, 1, 0, 1), Box(2, 3, 0, 1, 0, 1) };
  {
    Boxes cells;
    vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(touching, cells);
    Check(cells == touching, "slabs that touch: the cells are their boxes");
  }
  CheckLayout("slabs that touch", touching, random, 100);

  // A 3 x 2 x 2 grid of boxes with space of random widths between them, ranks shuffled,
  // two empty ranks.
  {
    Boxes grid;
    std::uniform_real_distribution<double> gap(0.0, 0.4);
    for (int k = 0; k < 2; ++k)
    {
      for (int j = 0; j < 2; ++j)
      {
        for (int i = 0; i < 3; ++i)
        {
          grid.push_back(Box(1.5 * i + gap(random), 1.5 * i + 1, 1.5 * j, 1.5 * j + 1 - gap(random),
            1.5 * k + gap(random), 1.5 * k + 1));
        }
      }
    }
    CheckLayout("3 x 2 x 2 grid apart, two empty ranks", Shuffled(grid, 2, random), random, 100);
  }

  // Random layouts of 2 to 16 pieces, cut by random planes: all touching, all apart,
  // mixed; up to three empty ranks.
  for (int layout = 0; layout < 60; ++layout)
  {
    Boxes pieces;
    const int count = 2 + layout % 15;
    const double shrink = (layout % 3) * 0.5;
    RandomLayout(Box(-1, 2, 0, 1.5, -0.5, 0.5), count, shrink, random, pieces);
    CheckLayout("random layout " + std::to_string(layout) + " (" + std::to_string(count) +
        " pieces, apart with probability " + std::to_string(shrink).substr(0, 3) + ")",
      Shuffled(pieces, layout % 4, random), random, 20);
  }

  // Overlapping pieces: reported, and they keep their own boxes; a piece apart from
  // them still gets its cell.
  {
    const Boxes overlapping = { Box(0, 1, 0, 1, 0, 1), Box(0.5, 1.5, 0.5, 1.5, 0, 1),
      Box(3, 4, 0, 1, 0, 1) };
    Boxes cells;
    const bool separable =
      vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(overlapping, cells);
    Check(!separable && cells[0] == overlapping[0] && cells[1] == overlapping[1] &&
        cells[2] == Box(2.25, 4, 0, 1.5, 0, 1),
      "overlapping pieces: reported, their own boxes kept; the piece apart gets its cell");
  }
  // Five boxes in a pinwheel: apart, but no plane parts any of them from the rest.
  {
    const Boxes pinwheel = { Box(0, 2, 0, 1, 0, 1), Box(2, 3, 0, 2, 0, 1), Box(1, 3, 2, 3, 0, 1),
      Box(0, 1, 1, 3, 0, 1), Box(1, 2, 1, 2, 0, 1) };
    Boxes cells;
    const bool separable = vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(pinwheel, cells);
    Check(!separable && cells == pinwheel, "pinwheel: reported, the pieces' boxes kept");
  }
  // One piece, and none.
  {
    Boxes cells;
    const Boxes one = { vtkBoundingBox(), Box(0, 1, 0, 2, 0, 3) };
    Check(vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(one, cells) && cells == one,
      "one piece and an empty rank: the piece's box");
    const Boxes none = { vtkBoundingBox(), vtkBoundingBox() };
    Check(vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(none, cells) &&
        cells.size() == 2 && !cells[0].IsValid() && !cells[1].IsValid(),
      "no pieces: invalid boxes");
  }

  std::printf("%s\n", Failures ? "FAILED" : "OK");
  return Failures ? EXIT_FAILURE : EXIT_SUCCESS;
}

int main(int argc, char* argv[])
{
  return TestHexahedralVolumeOrderingBoxes(argc, argv);
}
