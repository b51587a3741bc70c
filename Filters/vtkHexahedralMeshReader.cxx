#include "vtkHexahedralMeshReader.h"

#include "vtkAppendFilter.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCommand.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSetReader.h"
#include "vtkExodusIIReader.h"
#include "vtkGenericCell.h"
#include "vtkIdTypeArray.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkRectilinearGrid.h"
#include "vtkStructuredGrid.h"
#include "vtkUnsignedCharArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLDataElement.h"
#include "vtkXMLDataParser.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLRectilinearGridReader.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkXMLStructuredDataReader.h"
#include "vtkXMLStructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtksys/FStream.hxx"
#include "vtksys/SystemTools.hxx"

#include <dlfcn.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

vtkStandardNewMacro(vtkHexahedralMeshReader);

namespace
{
// A vtkXMLDataParser whose expat parser has reparse deferral turned off, so that
// VTK 9.2's parser sees each element as soon as it is fed (it stops feeding expat
// at the start of appended binary data). XML_SetReparseDeferralEnabled exists in
// expat >= 2.6 and in Debian's patched 2.5; it is looked up at run time so that the
// module builds and runs against any expat.
class DeferralFreeXMLDataParser : public vtkXMLDataParser
{
public:
  static DeferralFreeXMLDataParser* New()
  {
    auto* parser = new DeferralFreeXMLDataParser;
    parser->InitializeObjectBase();
    return parser;
  }

protected:
  int CreateParser() override
  {
    const int result = this->vtkXMLDataParser::CreateParser();
    using SetReparseDeferral = unsigned char (*)(void*, unsigned char);
    static const auto setReparseDeferral =
      reinterpret_cast<SetReparseDeferral>(dlsym(RTLD_DEFAULT, "XML_SetReparseDeferralEnabled"));
    if (result && this->Parser && setReparseDeferral)
    {
      setReparseDeferral(this->Parser, 0);
    }
    return result;
  }
};

// Any VTK XML reader, creating the parser above instead of the stock one.
template <typename Reader>
class DeferralFreeReader : public Reader
{
public:
  static DeferralFreeReader* New()
  {
    auto* reader = new DeferralFreeReader;
    reader->InitializeObjectBase();
    return reader;
  }

  /**
   * For the structured formats: whether the pieces the file lists cover its whole
   * extent. VTK's reader allocates the whole extent and fills what the pieces hold, so
   * a corrupt WholeExtent (39 made 39000) is an enormous grid of unset points that the
   * code after it spends minutes and gigabytes on. After UpdateInformation.
   */
  bool PiecesCoverWholeExtent(std::string& why)
  {
    if constexpr (std::is_base_of<vtkXMLStructuredDataReader, Reader>::value)
    {
      vtkInformation* info = this->GetOutputInformation(0);
      if (!info || !info->Has(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT()))
      {
        return true; // the header did not parse: Update reports it
      }
      int whole[6];
      info->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
      auto points = [](const int* e) {
        vtkIdType n = 1;
        for (int a = 0; a < 3; ++a)
        {
          n *= e[2 * a + 1] >= e[2 * a] ? static_cast<vtkIdType>(e[2 * a + 1]) - e[2 * a] + 1 : 0;
        }
        return n;
      };
      vtkIdType covered = 0;
      for (int p = 0; p < this->NumberOfPieces && this->PieceExtents; ++p)
      {
        const int* e = this->PieceExtents + 6 * p;
        for (int a = 0; a < 3; ++a)
        {
          if (e[2 * a] < whole[2 * a] || e[2 * a + 1] > whole[2 * a + 1])
          {
            why = "piece " + std::to_string(p) + " lies outside the whole extent";
            return false;
          }
        }
        covered += points(e);
      }
      // Pieces share their boundary points: together they have at least as many.
      if (covered < points(whole))
      {
        why = "its pieces hold " + std::to_string(covered) + " of the whole extent's " +
          std::to_string(points(whole)) + " points";
        return false;
      }
    }
    (void)why;
    return true;
  }

  /**
   * Whether every array the file declares could be held by a file of its size: its
   * values (tuples of its piece times NumberOfComponents, each at least a byte) at most
   * kMaximumExpansion times the file's bytes, compressed or not. A corrupt component
   * count (3 made 2^31) otherwise keeps VTK's reader busy until the CPU budget of the
   * CLI's reading process ends it, a minute later. After UpdateInformation.
   */
  bool ArraysFitFile(double fileBytes, std::string& why)
  {
    vtkXMLDataElement* root = this->XMLParser ? this->XMLParser->GetRootElement() : nullptr;
    vtkXMLDataElement* data = root && root->GetNumberOfNestedElements() > 0 ? root->GetNestedElement(0) : nullptr;
    if (!data)
    {
      return true; // the header did not parse: Update reports it
    }
    // Far beyond what zlib (about 1000:1), LZ4 or LZMA reach on real data.
    constexpr double kMaximumExpansion = 65536.0;
    const double limit = kMaximumExpansion * std::max(fileBytes, 1.0);
    for (int p = 0; p < data->GetNumberOfNestedElements(); ++p)
    {
      vtkXMLDataElement* piece = data->GetNestedElement(p);
      if (!piece->GetName() || std::string(piece->GetName()) != "Piece")
      {
        continue;
      }
      const double points = PieceCount(piece, true), cells = PieceCount(piece, false);
      for (int g = 0; g < piece->GetNumberOfNestedElements(); ++g)
      {
        vtkXMLDataElement* group = piece->GetNestedElement(g);
        const std::string groupName = group->GetName() ? group->GetName() : "";
        const double tuples = groupName == "Points" || groupName == "PointData" ? points
          : groupName == "Cells" || groupName == "CellData"                     ? cells
                                                                                  : 1.0;
        for (int a = 0; a < group->GetNumberOfNestedElements(); ++a)
        {
          vtkXMLDataElement* array = group->GetNestedElement(a);
          int components = 1;
          if (!array->GetAttribute("NumberOfComponents"))
          {
            continue;
          }
          const char* name = array->GetAttribute("Name");
          if (!array->GetScalarAttribute("NumberOfComponents", components) || components < 1 ||
            static_cast<double>(components) * std::max(tuples, 1.0) > limit)
          {
            why = (name ? "the array '" + std::string(name) + "'" : "the " + groupName + " array") + " of piece " +
              std::to_string(p) + " declares " + array->GetAttribute("NumberOfComponents") +
              " components, more than a file of its size can hold";
            return false;
          }
        }
      }
    }
    return true;
  }

protected:
  // Points (or cells) of a piece, from its Extent or its NumberOfPoints/NumberOfCells;
  // 1 when it says neither.
  static double PieceCount(vtkXMLDataElement* piece, bool points)
  {
    int e[6];
    if (piece->GetVectorAttribute("Extent", 6, e) == 6)
    {
      double n = 1.0;
      for (int a = 0; a < 3; ++a)
      {
        const double span = static_cast<double>(e[2 * a + 1]) - e[2 * a];
        n *= std::max(points ? span + 1.0 : span, 1.0);
      }
      return n;
    }
    vtkIdType n = 0;
    return piece->GetScalarAttribute(points ? "NumberOfPoints" : "NumberOfCells", n) && n > 0
      ? static_cast<double>(n)
      : 1.0;
  }

  void CreateXMLParser() override
  {
    if (this->XMLParser)
    {
      this->DestroyXMLParser();
    }
    this->XMLParser = DeferralFreeXMLDataParser::New();
  }
};

// The reader, or null with `why` set when the file's structure is unsound.
template <typename Reader>
vtkSmartPointer<vtkAlgorithm> MakeXMLReader(const std::string& fileName, std::string& why)
{
  vtkSmartPointer<DeferralFreeReader<Reader>> reader;
  reader.TakeReference(DeferralFreeReader<Reader>::New());
  reader->SetFileName(fileName.c_str());
  reader->UpdateInformation();
  if (!reader->PiecesCoverWholeExtent(why) ||
    !reader->ArraysFitFile(static_cast<double>(vtksys::SystemTools::FileLength(fileName)), why))
  {
    return nullptr;
  }
  return reader;
}

// The readers below trust a file's counts and ids; VTK's filters trust the data set
// they make. A corrupt file can thus make a grid whose cells name points it does not
// have, or whose arrays are shorter than its points: the checks below find that before
// anything indexes by it (vtkAppendFilter first). Each says why in `why`.

// Points per cell of each fixed-size type, -1 for the variable ones, 0 for unknown.
int FixedCellSize(int type)
{
  static const std::array<int, VTK_NUMBER_OF_CELL_TYPES> sizes = []() {
    std::array<int, VTK_NUMBER_OF_CELL_TYPES> table{};
    for (int t = 0; t < VTK_NUMBER_OF_CELL_TYPES; ++t)
    {
      vtkCell* cell = vtkGenericCell::InstantiateCell(t);
      if (cell)
      {
        // Polygons, strips, polyhedra and the like have none by default; the
        // higher-order cells are made with their smallest size, which their order
        // changes (t >= VTK_HIGHER_ORDER_EDGE).
        const int n = static_cast<int>(cell->GetNumberOfPoints());
        table[t] = (n == 0 || t == VTK_EMPTY_CELL || t >= VTK_HIGHER_ORDER_EDGE) ? -1 : n;
        cell->Delete();
      }
    }
    return table;
  }();
  return type >= 0 && type < VTK_NUMBER_OF_CELL_TYPES ? sizes[type] : 0;
}

template <typename Offsets, typename Connectivity>
bool CheckCells(const Offsets* offsets, const Connectivity* connectivity, const vtkUnsignedCharArray* types,
  vtkIdType numberOfPoints, std::string& why)
{
  std::ostringstream os;
  // No offsets at all is an empty cell array, as is one offset (0).
  const vtkIdType cells = std::max<vtkIdType>(offsets->GetNumberOfValues() - 1, 0);
  const vtkIdType ids = connectivity->GetNumberOfValues();
  const vtkIdType typeCount = types ? types->GetNumberOfValues() : 0;
  if (offsets->GetNumberOfValues() == 0 ? ids != 0 : offsets->GetValue(0) != 0 || offsets->GetValue(cells) != ids)
  {
    os << "the cell offsets do not span the " << ids << " point ids";
  }
  else if (typeCount != cells)
  {
    os << typeCount << " cell types for " << cells << " cells";
  }
  for (vtkIdType c = 0; c < cells && os.tellp() == 0; ++c)
  {
    const vtkIdType begin = offsets->GetValue(c), end = offsets->GetValue(c + 1);
    const int type = types->GetValue(c);
    const int size = FixedCellSize(type);
    if (end < begin || end > ids)
    {
      os << "cell " << c << " has a negative or overlong point list";
    }
    else if (size == 0)
    {
      os << "cell " << c << " has the unknown type " << type;
    }
    else if (size > 0 && end - begin != size)
    {
      os << "cell " << c << " of type " << type << " has " << end - begin << " points instead of " << size;
    }
    for (vtkIdType i = begin; i < end && os.tellp() == 0; ++i)
    {
      const vtkIdType id = static_cast<vtkIdType>(connectivity->GetValue(i));
      if (id < 0 || id >= numberOfPoints)
      {
        os << "cell " << c << " refers to point " << id << " of " << numberOfPoints;
      }
    }
  }
  why = os.str();
  return why.empty();
}

// A polyhedron's face stream: faces, then per face its size and point ids.
bool CheckPolyhedra(vtkUnstructuredGrid* grid, std::string& why)
{
  vtkIdTypeArray* locations = grid->GetFaceLocations();
  vtkIdTypeArray* faces = grid->GetFaces();
  const vtkIdType cells = grid->GetNumberOfCells(), points = grid->GetNumberOfPoints();
  for (vtkIdType c = 0; c < cells; ++c)
  {
    const bool polyhedron = grid->GetCellType(c) == VTK_POLYHEDRON;
    const vtkIdType at = locations && c < locations->GetNumberOfValues() ? locations->GetValue(c) : -1;
    if (!polyhedron)
    {
      continue;
    }
    const vtkIdType size = faces ? faces->GetNumberOfValues() : 0;
    vtkIdType i = at;
    bool ok = at >= 0 && at < size;
    const vtkIdType count = ok ? faces->GetValue(i++) : 0;
    ok = ok && count >= 0 && count <= size;
    for (vtkIdType f = 0; ok && f < count; ++f)
    {
      const vtkIdType n = i < size ? faces->GetValue(i++) : -1;
      ok = n >= 0 && n <= size - i;
      for (vtkIdType k = 0; ok && k < n; ++k)
      {
        const vtkIdType id = faces->GetValue(i++);
        ok = id >= 0 && id < points;
      }
    }
    if (!ok)
    {
      why = "polyhedron " + std::to_string(c) + " has a broken face list";
      return false;
    }
  }
  return true;
}

// What the code after the reader assumes of a data set.
bool CheckDataSet(vtkDataSet* ds, std::string& why)
{
  const vtkIdType points = ds->GetNumberOfPoints();
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(ds))
  {
    vtkCellArray* cells = grid->GetCells();
    if (cells)
    {
      const bool ok = cells->IsStorage64Bit()
        ? CheckCells(cells->GetOffsetsArray64(), cells->GetConnectivityArray64(), grid->GetCellTypesArray(), points, why)
        : CheckCells(cells->GetOffsetsArray32(), cells->GetConnectivityArray32(), grid->GetCellTypesArray(), points, why);
      if (!ok || !CheckPolyhedra(grid, why))
      {
        return false;
      }
    }
  }
  else if (auto* structured = vtkStructuredGrid::SafeDownCast(ds))
  {
    int dims[3];
    structured->GetDimensions(dims);
    const vtkIdType expected = static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2];
    if (points != expected)
    {
      why = std::to_string(points) + " points for a grid of " + std::to_string(dims[0]) + "x" +
        std::to_string(dims[1]) + "x" + std::to_string(dims[2]);
      return false;
    }
  }
  else if (auto* rectilinear = vtkRectilinearGrid::SafeDownCast(ds))
  {
    int dims[3];
    rectilinear->GetDimensions(dims);
    vtkDataArray* coordinates[3] = { rectilinear->GetXCoordinates(), rectilinear->GetYCoordinates(),
      rectilinear->GetZCoordinates() };
    for (int a = 0; a < 3; ++a)
    {
      if (!coordinates[a] || coordinates[a]->GetNumberOfTuples() < dims[a])
      {
        why = "fewer coordinates than grid lines along axis " + std::to_string(a);
        return false;
      }
    }
  }
  const vtkIdType cells = ds->GetNumberOfCells();
  for (auto* fd : { static_cast<vtkFieldData*>(ds->GetPointData()), static_cast<vtkFieldData*>(ds->GetCellData()) })
  {
    const bool pointData = fd == ds->GetPointData();
    for (int a = 0; a < fd->GetNumberOfArrays(); ++a)
    {
      vtkAbstractArray* array = fd->GetAbstractArray(a);
      if (array && array->GetNumberOfTuples() < (pointData ? points : cells))
      {
        why = std::string(pointData ? "point" : "cell") + " array '" + (array->GetName() ? array->GetName() : "") +
          "' has " + std::to_string(array->GetNumberOfTuples()) + " values for " +
          std::to_string(pointData ? points : cells) + (pointData ? " points" : " cells");
        return false;
      }
    }
  }
  return true;
}

// The header of a netCDF classic file (what Exodus II files written by VTK, SEACAS and
// most codes are: "CDF" 1, 2 or 5; netCDF-4 files are HDF5 and not checked here),
// checked against the file's size: every count must fit in the bytes left, and every
// variable's data in the file. The Exodus and netCDF libraries size their allocations
// and loops by these numbers before reading data, so a count made huge by corruption
// costs gigabytes and minutes (or a crash) there; here it is a one-line refusal.
class NetCDFHeaderCheck
{
public:
  NetCDFHeaderCheck(const std::vector<unsigned char>& header, std::uint64_t fileSize)
    : Bytes(header)
    , FileSize(fileSize)
  {
  }

  bool Check(std::string& why)
  {
    const bool ok = this->Parse();
    why = this->Why;
    return ok;
  }

private:
  struct Variable
  {
    std::vector<std::uint64_t> Dimensions;
    int Type = 0;
    std::uint64_t Begin = 0;
  };

  bool Fail(const std::string& why)
  {
    if (this->Why.empty())
    {
      this->Why = why;
    }
    return false;
  }

  bool Get(std::uint64_t& value, int bytes)
  {
    if (this->Bytes.size() - this->At < static_cast<std::size_t>(bytes))
    {
      return this->Fail(this->Bytes.size() < this->FileSize ? "the netCDF header is larger than expected"
                                                            : "the netCDF header ends early");
    }
    value = 0;
    for (int i = 0; i < bytes; ++i)
    {
      value = (value << 8) | this->Bytes[this->At++];
    }
    return true;
  }
  // Counts and lengths: 8 bytes in CDF-5, 4 otherwise.
  bool GetCount(std::uint64_t& value) { return this->Get(value, this->Version == 5 ? 8 : 4); }

  // A count of items of at least `itemBytes` each must fit in what is left of the header.
  bool GetBoundedCount(std::uint64_t& count, std::uint64_t itemBytes, const char* what)
  {
    if (!this->GetCount(count))
    {
      return false;
    }
    if (count > (this->FileSize - this->At) / itemBytes)
    {
      return this->Fail(std::string("the netCDF header's count of ") + what + " (" + std::to_string(count) +
        ") is larger than the file");
    }
    return true;
  }

  bool Skip(std::uint64_t bytes)
  {
    const std::uint64_t padded = (bytes + 3) / 4 * 4;
    if (padded < bytes || this->Bytes.size() - this->At < padded)
    {
      return this->Fail("the netCDF header ends early");
    }
    this->At += static_cast<std::size_t>(padded);
    return true;
  }

  static std::uint64_t TypeSize(int type)
  {
    switch (type)
    {
      case 1: // byte
      case 2: // char
      case 7: // ubyte
        return 1;
      case 3: // short
      case 8: // ushort
        return 2;
      case 4: // int
      case 5: // float
      case 9: // uint
        return 4;
      case 6:  // double
      case 10: // int64
      case 11: // uint64
        return 8;
      default:
        return 0;
    }
  }

  bool Name()
  {
    std::uint64_t length = 0;
    return this->GetBoundedCount(length, 1, "name characters") && this->Skip(length);
  }

  // ABSENT (two zeros) or the tag and a count.
  bool ListHeader(std::uint64_t tag, std::uint64_t& count, std::uint64_t itemBytes, const char* what)
  {
    std::uint64_t found = 0;
    if (!this->Get(found, 4) || !this->GetBoundedCount(count, itemBytes, what))
    {
      return false;
    }
    if (found != tag && !(found == 0 && count == 0))
    {
      return this->Fail(std::string("the netCDF header's list of ") + what + " is malformed");
    }
    return true;
  }

  bool Attributes()
  {
    std::uint64_t count = 0;
    if (!this->ListHeader(0x0C, count, 12, "attributes"))
    {
      return false;
    }
    for (std::uint64_t a = 0; a < count; ++a)
    {
      std::uint64_t type = 0, values = 0;
      if (!this->Name() || !this->Get(type, 4))
      {
        return false;
      }
      const std::uint64_t size = TypeSize(static_cast<int>(type));
      if (size == 0)
      {
        return this->Fail("a netCDF attribute has the unknown type " + std::to_string(type));
      }
      if (!this->GetBoundedCount(values, size, "attribute values") || !this->Skip(values * size))
      {
        return false;
      }
    }
    return true;
  }

  bool Parse()
  {
    std::uint64_t magic = 0, records = 0;
    if (!this->Get(magic, 4))
    {
      return false;
    }
    this->Version = static_cast<int>(magic & 0xFF);
    if ((magic >> 8) != 0x434446 || (this->Version != 1 && this->Version != 2 && this->Version != 5))
    {
      return this->Fail("not a netCDF classic file");
    }
    if (!this->GetCount(records))
    {
      return false;
    }
    const bool streaming = records == (this->Version == 5 ? ~std::uint64_t(0) : 0xFFFFFFFFu);
    std::uint64_t dimensionCount = 0;
    if (!this->ListHeader(0x0A, dimensionCount, 8, "dimensions"))
    {
      return false;
    }
    std::vector<std::uint64_t> lengths;
    for (std::uint64_t d = 0; d < dimensionCount; ++d)
    {
      std::uint64_t length = 0;
      if (!this->Name() || !this->GetCount(length))
      {
        return false;
      }
      lengths.push_back(length);
    }
    if (!this->Attributes())
    {
      return false;
    }
    std::uint64_t variableCount = 0;
    if (!this->ListHeader(0x0B, variableCount, 24, "variables"))
    {
      return false;
    }
    std::vector<Variable> variables;
    for (std::uint64_t v = 0; v < variableCount; ++v)
    {
      Variable var;
      std::uint64_t ids = 0, type = 0, vsize = 0;
      if (!this->Name() || !this->GetBoundedCount(ids, 4, "variable dimensions"))
      {
        return false;
      }
      for (std::uint64_t i = 0; i < ids; ++i)
      {
        std::uint64_t id = 0;
        if (!this->GetCount(id))
        {
          return false;
        }
        if (id >= lengths.size())
        {
          return this->Fail("a netCDF variable refers to the dimension " + std::to_string(id) + " of " +
            std::to_string(lengths.size()));
        }
        var.Dimensions.push_back(lengths[static_cast<std::size_t>(id)]);
      }
      if (!this->Attributes() || !this->Get(type, 4) || !this->GetCount(vsize) ||
        !this->Get(var.Begin, this->Version == 1 ? 4 : 8))
      {
        return false;
      }
      var.Type = static_cast<int>(type);
      if (TypeSize(var.Type) == 0)
      {
        return this->Fail("a netCDF variable has the unknown type " + std::to_string(type));
      }
      variables.push_back(var);
    }
    // Each variable's data (one record of it, for record variables) inside the file; all
    // records of all record variables too, unless the writer was streaming.
    std::uint64_t recordBytes = 0;
    for (const Variable& var : variables)
    {
      const bool record = !var.Dimensions.empty() && var.Dimensions[0] == 0;
      std::uint64_t bytes = TypeSize(var.Type);
      for (std::size_t i = record ? 1 : 0; i < var.Dimensions.size(); ++i)
      {
        const std::uint64_t n = var.Dimensions[i];
        if (n != 0 && bytes > this->FileSize / n)
        {
          return this->Fail("a netCDF variable is larger than the file");
        }
        bytes *= n;
      }
      if (var.Begin > this->FileSize || bytes > this->FileSize - var.Begin)
      {
        return this->Fail("a netCDF variable's data lies beyond the end of the file (truncated?)");
      }
      recordBytes += record ? bytes : 0;
    }
    if (!streaming && recordBytes > 0 && records > this->FileSize / recordBytes)
    {
      return this->Fail("the netCDF header's " + std::to_string(records) + " records are larger than the file");
    }
    return true;
  }

  const std::vector<unsigned char>& Bytes;
  const std::uint64_t FileSize;
  std::size_t At = 0;
  int Version = 1;
  std::string Why;
};

// The header of `path` if it is a netCDF classic file: true if it is sound or not
// netCDF classic at all (HDF5-based netCDF-4 is left to the library).
bool CheckNetCDFHeader(const std::string& path, std::string& why)
{
  vtksys::ifstream file(path.c_str(), std::ios::binary);
  if (!file)
  {
    return true;
  }
  file.seekg(0, std::ios::end);
  const std::uint64_t size = static_cast<std::uint64_t>(file.tellg());
  file.seekg(0, std::ios::beg);
  // Headers are rarely more than a few hundred kilobytes; a larger one is read whole
  // only as far as the file goes.
  std::vector<unsigned char> header(static_cast<std::size_t>(std::min<std::uint64_t>(size, 1 << 24)));
  file.read(reinterpret_cast<char*>(header.data()), static_cast<std::streamsize>(header.size()));
  header.resize(static_cast<std::size_t>(file.gcount()));
  if (header.size() < 4 || header[0] != 'C' || header[1] != 'D' || header[2] != 'F')
  {
    return true;
  }
  NetCDFHeaderCheck check(header, size);
  return check.Check(why);
}

// Notes that the reader it observes reported an error, and passes the message on as if
// nobody observed it (an observed error is not displayed), so that it stays the first.
class ErrorSeen : public vtkCommand
{
public:
  static ErrorSeen* New() { return new ErrorSeen; }
  void Execute(vtkObject*, unsigned long, void* callData) override
  {
    this->Seen = true;
    vtkOutputWindowDisplayErrorText(static_cast<const char*>(callData));
  }
  bool Seen = false;
};

std::string Extension(const char* fileName)
{
  return vtksys::SystemTools::LowerCase(vtksys::SystemTools::GetFilenameLastExtension(fileName ? fileName : ""));
}
}

vtkHexahedralMeshReader::vtkHexahedralMeshReader()
{
  this->SetNumberOfInputPorts(0);
}

vtkHexahedralMeshReader::~vtkHexahedralMeshReader() = default;

bool vtkHexahedralMeshReader::IsSupportedExtension(const char* fileName)
{
  const std::string ext = Extension(fileName);
  for (const char* known : { ".vtu", ".vts", ".vti", ".vtr", ".vtk", ".ex2", ".exo", ".e", ".g" })
  {
    if (ext == known)
    {
      return true;
    }
  }
  return false;
}

int vtkHexahedralMeshReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector, 0);
  const std::string& path = this->FileName;
  if (path.empty())
  {
    vtkErrorMacro("No file name set.");
    return 0;
  }
  if (!vtksys::SystemTools::FileExists(path, true))
  {
    vtkErrorMacro("Cannot read '" << path << "': no such file.");
    return 0;
  }
  const std::string ext = Extension(path.c_str());
  vtkSmartPointer<vtkAlgorithm> reader;
  std::string why;
  if (ext == ".vtu")
  {
    reader = MakeXMLReader<vtkXMLUnstructuredGridReader>(path, why);
  }
  else if (ext == ".vts")
  {
    reader = MakeXMLReader<vtkXMLStructuredGridReader>(path, why);
  }
  else if (ext == ".vti")
  {
    reader = MakeXMLReader<vtkXMLImageDataReader>(path, why);
  }
  else if (ext == ".vtr")
  {
    reader = MakeXMLReader<vtkXMLRectilinearGridReader>(path, why);
  }
  else if (ext == ".vtk")
  {
    auto legacy = vtkSmartPointer<vtkDataSetReader>::New();
    legacy->SetFileName(path.c_str());
    legacy->ReadAllScalarsOn();
    legacy->ReadAllVectorsOn();
    legacy->ReadAllFieldsOn();
    reader = legacy;
  }
  else if (ext == ".ex2" || ext == ".exo" || ext == ".e" || ext == ".g")
  {
    auto exodus = vtkSmartPointer<vtkExodusIIReader>::New();
    if (!CheckNetCDFHeader(path, why))
    {
      vtkErrorMacro("Cannot read '" << path << "': " << why << ".");
      return 0;
    }
    if (!exodus->CanReadFile(path.c_str()))
    {
      vtkErrorMacro("Cannot read '" << path << "': not an Exodus II file.");
      return 0;
    }
    exodus->SetFileName(path.c_str());
    exodus->UpdateInformation();
    exodus->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
    exodus->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK_ATTRIB, 1);
    exodus->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
    reader = exodus;
  }
  else
  {
    vtkErrorMacro("Cannot read '" << path << "': unknown extension '" << ext
                                  << "' (expected .vtu, .vts, .vti, .vtr, .vtk, .ex2, .exo).");
    return 0;
  }
  if (!why.empty())
  {
    vtkErrorMacro("Cannot read '" << path << "': " << why << ".");
    return 0;
  }
  vtkNew<ErrorSeen> error;
  reader->AddObserver(vtkCommand::ErrorEvent, error);
  reader->Update();
  if (error->Seen)
  {
    // What it made is not to be trusted: arrays it could not fill are left as they were
    // allocated, extents and counts as the file said.
    vtkErrorMacro("Cannot read '" << path << "': the " << reader->GetClassName() << " failed.");
    return 0;
  }
  vtkDataObject* data = reader->GetOutputDataObject(0);

  vtkNew<vtkAppendFilter> append;
  append->MergePointsOn();
  std::vector<vtkDataSet*> pieces;
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(data))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (auto* ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject()))
      {
        pieces.push_back(ds);
      }
    }
  }
  else if (auto* ds = vtkDataSet::SafeDownCast(data))
  {
    pieces.push_back(ds);
  }
  for (vtkDataSet* ds : pieces)
  {
    std::string why;
    if (!CheckDataSet(ds, why))
    {
      vtkErrorMacro("Cannot read '" << path << "': " << why << ".");
      return 0;
    }
    append->AddInputData(ds);
  }
  if (append->GetNumberOfInputConnections(0) > 0)
  {
    append->Update();
    output->ShallowCopy(append->GetOutput());
  }
  if (output->GetNumberOfCells() == 0)
  {
    vtkErrorMacro("Cannot read '" << path << "': no cells in the file.");
    return 0;
  }
  return 1;
}

void vtkHexahedralMeshReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << this->FileName << "\n";
}
