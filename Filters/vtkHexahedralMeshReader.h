/**
 * @class   vtkHexahedralMeshReader
 * @brief   Read a mesh file as a vtkUnstructuredGrid, whatever VTK format it is in.
 *
 * By extension: .vtu, .vts, .vti, .vtr (VTK XML), .vtk (legacy, any dataset type),
 * .ex2/.exo/.e/.g (Exodus II, all element blocks and nodal/element variables).
 * Structured grids become hexahedra, image data voxels, multi-block data is merged
 * into one grid (coincident points merged, so that blocks conform). Errors (missing
 * file, unknown extension, unreadable or cell-less file) are reported with
 * vtkErrorMacro and fail the request.
 *
 * Corrupt files are refused before their numbers are trusted: a netCDF (Exodus) header
 * whose counts or variables do not fit in the file, XML pieces that do not cover the
 * whole extent, and, in what the VTK reader made, cells that name points the grid does
 * not have, offsets out of order, cell sizes wrong for their type, broken polyhedron
 * faces, structured grids with fewer points than their extent and arrays with fewer
 * values than points or cells. A VTK reader that reported an error fails the request
 * at once (its output is not merged). What VTK's readers may still do on a corrupt
 * file (crash, in the Exodus stack) is left to the application: hexvolume-render reads
 * in a child process.
 *
 * The XML readers it uses parse without expat's "reparse deferral": Debian 12's
 * security updates of expat (2.5.0-1+deb12u2 and later) make VTK 9.2's stock XML
 * readers fail on files with appended data ("junk after document element"); VTK 9.3
 * disables the deferral the same way.
 */
#ifndef vtkHexahedralMeshReader_h
#define vtkHexahedralMeshReader_h

#include "HexVolumeModule.h" // For export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <string> // For the file name

class HEXVOLUME_EXPORT vtkHexahedralMeshReader : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkHexahedralMeshReader* New();
  vtkTypeMacro(vtkHexahedralMeshReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// File to read.
  vtkSetStdStringFromCharMacro(FileName);
  vtkGetCharFromStdStringMacro(FileName);
  ///@}

  /// True if the extension is one this reader handles.
  static bool IsSupportedExtension(const char* fileName);

protected:
  vtkHexahedralMeshReader();
  ~vtkHexahedralMeshReader() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  std::string FileName;

private:
  vtkHexahedralMeshReader(const vtkHexahedralMeshReader&) = delete;
  void operator=(const vtkHexahedralMeshReader&) = delete;
};

#endif
