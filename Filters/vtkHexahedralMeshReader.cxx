#include "vtkHexahedralMeshReader.h"

#include "vtkAppendFilter.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataSetReader.h"
#include "vtkExodusIIReader.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkObjectFactory.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLDataParser.h"
#include "vtkXMLImageDataReader.h"
#include "vtkXMLRectilinearGridReader.h"
#include "vtkXMLStructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtksys/SystemTools.hxx"

#include <dlfcn.h>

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

protected:
  void CreateXMLParser() override
  {
    if (this->XMLParser)
    {
      this->DestroyXMLParser();
    }
    this->XMLParser = DeferralFreeXMLDataParser::New();
  }
};

template <typename Reader>
vtkSmartPointer<vtkAlgorithm> MakeXMLReader(const std::string& fileName)
{
  vtkSmartPointer<DeferralFreeReader<Reader>> reader;
  reader.TakeReference(DeferralFreeReader<Reader>::New());
  reader->SetFileName(fileName.c_str());
  return reader;
}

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
  if (ext == ".vtu")
  {
    reader = MakeXMLReader<vtkXMLUnstructuredGridReader>(path);
  }
  else if (ext == ".vts")
  {
    reader = MakeXMLReader<vtkXMLStructuredGridReader>(path);
  }
  else if (ext == ".vti")
  {
    reader = MakeXMLReader<vtkXMLImageDataReader>(path);
  }
  else if (ext == ".vtr")
  {
    reader = MakeXMLReader<vtkXMLRectilinearGridReader>(path);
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
  reader->Update();
  vtkDataObject* data = reader->GetOutputDataObject(0);

  vtkNew<vtkAppendFilter> append;
  append->MergePointsOn();
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(data))
  {
    vtkSmartPointer<vtkCompositeDataIterator> it;
    it.TakeReference(composite->NewIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      if (auto* ds = vtkDataSet::SafeDownCast(it->GetCurrentDataObject()))
      {
        append->AddInputData(ds);
      }
    }
  }
  else if (auto* ds = vtkDataSet::SafeDownCast(data))
  {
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
