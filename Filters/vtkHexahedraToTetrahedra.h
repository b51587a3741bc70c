/**
 * @class   vtkHexahedraToTetrahedra
 * @brief   Split hexahedra into 5 or 6 conforming tetrahedra (the comparison path).
 *
 * What VTK's and ParaView's unstructured volume renderers need, done faithfully so that
 * comparisons with the hexahedral ray caster are fair. Every shared face is split the
 * same way from both sides, so the output is conforming: each interior triangle belongs
 * to exactly two tetrahedra.
 *
 * - SplitMode FIVE: 5 tetrahedra per hexahedron (a central one and four corners). The
 *   two ways of doing it split every face along opposite diagonals, so neighbours must
 *   alternate (parity i+j+k on a structured mesh). A general unstructured mesh may
 *   admit no such alternation (an edge shared by an odd number of cells, say): the
 *   filter solves for the alternation, detects where it is impossible, and splits the
 *   cells that need it six ways instead, constraining their neighbours to match; the
 *   count is reported (GetNumberOfFallbackCells) with a warning. A non-conforming mesh
 *   is never emitted.
 * - SplitMode SIX: every face diagonal goes through the face's smallest global point id
 *   (consistent from both sides; Dompierre et al., "How to subdivide pyramids, prisms and
 *   hexahedra into tetrahedra"; docs/tetrahedral-path.md); each hexahedron is cut into two
 *   prisms and then six tetrahedra compatible with those diagonals, or five when its
 *   diagonals are the alternating pattern. Every diagonal pattern the smallest-id rule
 *   produces admits such a split combinatorially; a strongly twisted cell can still
 *   turn every candidate's tetrahedra inside out, and such a cell is tetrahedralised
 *   by TetGen with its boundary triangles fixed and interior (Steiner) points allowed
 *   (GetNumberOfSteinerCells); the new points get the trilinearly interpolated point
 *   data.
 *
 * TetGen 1.5 frees its memory twice on the error path of an input it rejects (and
 * aborts the process). So a cell is given to it only when its boundary passes exact
 * checks (CGAL predicates): distinct points (corners that share an id, as in wedges
 * and pyramids, are merged first), no zero-area triangle, a closed surface, no two
 * triangles cutting or overlapping each other. Cells that fail are left out and
 * counted (GetNumberOfRejectedCells; GetNumberOfTwistedCells for those whose faces
 * intersect). The ones that pass run in a forked child process, a batch of
 * TetGenBatchSize cells per child, the tetrahedra piped back: a child killed by a
 * signal, a TetGen error or a cell taking more than TetGenCellTimeout seconds loses
 * that cell only (the rest of the batch runs in a new child), with a warning naming
 * it (GetNumberOfTetGenFailedCells). TetGen never runs in the calling process.
 *
 * Every output tetrahedron is checked with CGAL's exact orientation predicate: negative
 * ones (cells written with left-handed ordering) are reordered, flat ones (degenerate
 * input) dropped; inverted and degenerate input cells get a warning naming their ids.
 * Point data passes through, cell data is copied to each child, and the cell array
 * "OriginalCellId" gives each tetrahedron's input cell. Tetrahedra in the input pass
 * through; wedges and pyramids are split as the collapsed hexahedra they are
 * (vtkHexahedralMesh::HexahedronCorners: 3 and 2 tetrahedra after the flat ones are
 * dropped); other cell types are skipped with one warning.
 */
#ifndef vtkHexahedraToTetrahedra_h
#define vtkHexahedraToTetrahedra_h

#include "HexVolumeModule.h" // For export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <vector> // For TetrahedralizeBoundary

class HEXVOLUME_EXPORT vtkHexahedraToTetrahedra : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkHexahedraToTetrahedra* New();
  vtkTypeMacro(vtkHexahedraToTetrahedra, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SplitModes
  {
    FIVE = 5,
    SIX = 6
  };

  ///@{
  /// Tetrahedra per hexahedron (default SIX).
  vtkSetClampMacro(SplitMode, int, FIVE, SIX);
  vtkGetMacro(SplitMode, int);
  void SetSplitModeToFive() { this->SetSplitMode(FIVE); }
  void SetSplitModeToSix() { this->SetSplitMode(SIX); }
  ///@}

  ///@{
  /// Cells per TetGen child process (default 256): a fork costs far more than a cell.
  vtkSetClampMacro(TetGenBatchSize, int, 1, VTK_INT_MAX);
  vtkGetMacro(TetGenBatchSize, int);
  ///@}

  ///@{
  /// Seconds one cell may take in TetGen (default 10; a cell of 8 points takes well
  /// under a millisecond) before its process is killed and the cell left out.
  vtkSetClampMacro(TetGenCellTimeout, double, 0.001, VTK_DOUBLE_MAX);
  vtkGetMacro(TetGenCellTimeout, double);
  ///@}

  ///@{
  /// What the last update did.
  vtkGetMacro(NumberOfFiveSplitCells, vtkIdType);
  vtkGetMacro(NumberOfSixSplitCells, vtkIdType);
  /// FIVE mode: cells split six ways because no alternation reaches them.
  vtkGetMacro(NumberOfFallbackCells, vtkIdType);
  /// Cells tetrahedralised by TetGen (interior, Steiner, points allowed).
  vtkGetMacro(NumberOfSteinerCells, vtkIdType);
  /// Cells with no valid split whose boundary fails the checks made before TetGen
  /// (repeated points, zero-area faces, an open or self-intersecting surface): left out.
  vtkGetMacro(NumberOfRejectedCells, vtkIdType);
  /// Cells given to TetGen that it did not tetrahedralise (an error, its process killed
  /// by a signal, the time limit, or tetrahedra that do not fill the cell): left out.
  vtkGetMacro(NumberOfTetGenFailedCells, vtkIdType);
  /// Child processes started for TetGen (one per batch, one more per failed cell).
  vtkGetMacro(NumberOfTetGenProcesses, vtkIdType);
  vtkGetMacro(NumberOfInvertedCells, vtkIdType);
  vtkGetMacro(NumberOfDegenerateCells, vtkIdType);
  /// Cells whose faces intersect each other (no tetrahedralisation exists): left out
  /// (among the rejected cells).
  vtkGetMacro(NumberOfTwistedCells, vtkIdType);
  /// Flat output tetrahedra dropped (from degenerate input cells).
  vtkGetMacro(NumberOfDroppedTetrahedra, vtkIdType);
  vtkGetMacro(NumberOfSkippedCells, vtkIdType);
  ///@}

protected:
  vtkHexahedraToTetrahedra();
  ~vtkHexahedraToTetrahedra() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /**
   * Tetrahedralise the closed surface of `numberOfTriangles` triangles (local point
   * indices) over `numberOfPoints` points, keeping it as the boundary and allowing
   * interior points: TetGen ("pYQ"). Returns 0 on success, with the points (the input's
   * first, in their order) and 4 indices per tetrahedron. Called in the TetGen child
   * process only, on plain arrays (no VTK object is touched there); `cellId` is the
   * input cell.
   */
  virtual int TetrahedralizeBoundary(vtkIdType cellId, int numberOfPoints, const double* points,
    int numberOfTriangles, const int* triangles, std::vector<double>& outPoints,
    std::vector<int>& outTetrahedra);

  int SplitMode = SIX;
  int TetGenBatchSize = 256;
  double TetGenCellTimeout = 10.0;
  vtkIdType NumberOfFiveSplitCells = 0;
  vtkIdType NumberOfSixSplitCells = 0;
  vtkIdType NumberOfFallbackCells = 0;
  vtkIdType NumberOfSteinerCells = 0;
  vtkIdType NumberOfInvertedCells = 0;
  vtkIdType NumberOfDegenerateCells = 0;
  vtkIdType NumberOfDroppedTetrahedra = 0;
  vtkIdType NumberOfTwistedCells = 0;
  vtkIdType NumberOfSkippedCells = 0;
  vtkIdType NumberOfRejectedCells = 0;
  vtkIdType NumberOfTetGenFailedCells = 0;
  vtkIdType NumberOfTetGenProcesses = 0;

private:
  vtkHexahedraToTetrahedra(const vtkHexahedraToTetrahedra&) = delete;
  void operator=(const vtkHexahedraToTetrahedra&) = delete;
};

#endif
