#include "vtkHexahedralVolumeRepresentation.h"

#include "vtkAlgorithmOutput.h"
#include "vtkAppendFilter.h"
#include "vtkColorTransferFunction.h"
#include "vtkCompositeDataSet.h"
#include "vtkContourValues.h"
#include "vtkHexVolumeMapper.h"
#include "vtkHexahedralRayCastMapper.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkMergeBlocks.h"
#include "vtkObjectFactory.h"
#include "vtkPVGeometryFilter.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPolyDataMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

namespace
{
const char* const kMapperName = "HexVolume";

// Any dataset or composite dataset as one unstructured grid with its cells intact
// (hexahedra stay hexahedra; structured cells become hexahedra), without ghost cells.
vtkSmartPointer<vtkUnstructuredGrid> AsUnstructuredGrid(vtkDataObject* input)
{
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  if (auto* composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    vtkNew<vtkMergeBlocks> merge;
    merge->SetInputData(composite);
    merge->MergePointsOff();
    merge->Update();
    grid->ShallowCopy(merge->GetOutputDataObject(0));
  }
  else if (auto* unstructured = vtkUnstructuredGrid::SafeDownCast(input))
  {
    grid->ShallowCopy(unstructured);
  }
  else if (auto* dataset = vtkDataSet::SafeDownCast(input))
  {
    vtkNew<vtkAppendFilter> append;
    append->AddInputData(dataset);
    append->Update();
    grid->ShallowCopy(append->GetOutput());
  }
  grid->RemoveGhostCells();
  return grid;
}
}

vtkStandardNewMacro(vtkHexahedralVolumeRepresentation);

vtkHexahedralVolumeRepresentation::vtkHexahedralVolumeRepresentation()
  : Grid(vtkSmartPointer<vtkUnstructuredGrid>::New())
{
  this->AddVolumeMapper(kMapperName, this->HexVolumeMapper);
  this->Superclass::SetActiveVolumeMapper(kMapperName);
}

vtkHexahedralVolumeRepresentation::~vtkHexahedralVolumeRepresentation() = default;

void vtkHexahedralVolumeRepresentation::SetActiveVolumeMapper(const char*)
{
  this->Superclass::SetActiveVolumeMapper(kMapperName);
}

vtkHexVolumeMapper* vtkHexahedralVolumeRepresentation::GetHexVolumeMapper()
{
  return this->HexVolumeMapper;
}

int* vtkHexahedralVolumeRepresentation::GetHexVolumeUploadCounts()
{
  this->HexVolumeMapper->GetUploadCounts(this->UploadCounts);
  return this->UploadCounts;
}

int vtkHexahedralVolumeRepresentation::GetHexVolumeRenderedCells()
{
  vtkDataSet* input = this->HexVolumeMapper->GetInput();
  return input ? static_cast<int>(input->GetNumberOfCells()) : 0;
}

int vtkHexahedralVolumeRepresentation::GetHexVolumeCurvedCells()
{
  return static_cast<int>(this->HexVolumeMapper->GetHexahedralMapper()->GetNumberOfCurvedCells());
}

int vtkHexahedralVolumeRepresentation::GetHexVolumeLostRays()
{
  return static_cast<int>(this->HexVolumeMapper->GetLastNumberOfLostRays());
}

int vtkHexahedralVolumeRepresentation::GetHexVolumeImageSampleDistance()
{
  return this->HexVolumeMapper->GetLastImageSampleDistance();
}

int vtkHexahedralVolumeRepresentation::GetHexVolumeBlendMode()
{
  return this->HexVolumeMapper->GetBlendMode();
}

int vtkHexahedralVolumeRepresentation::GetHexVolumeNumberOfIsosurfaces()
{
  return this->Property->GetIsoSurfaceValues()->GetNumberOfContours();
}

int vtkHexahedralVolumeRepresentation::GetHexVolumeShade()
{
  return this->Property->GetShade();
}

void vtkHexahedralVolumeRepresentation::SetShade(bool shade)
{
  this->Property->SetShade(shade ? 1 : 0);
}

void vtkHexahedralVolumeRepresentation::SetAmbient(double ambient)
{
  this->Property->SetAmbient(ambient);
}

void vtkHexahedralVolumeRepresentation::SetDiffuse(double diffuse)
{
  this->Property->SetDiffuse(diffuse);
}

void vtkHexahedralVolumeRepresentation::SetSpecular(double specular)
{
  this->Property->SetSpecular(specular);
}

void vtkHexahedralVolumeRepresentation::SetSpecularPower(double power)
{
  this->Property->SetSpecularPower(power);
}

void vtkHexahedralVolumeRepresentation::SetBlendMode(int mode)
{
  this->HexVolumeMapper->SetBlendMode(mode);
}

void vtkHexahedralVolumeRepresentation::SetAverageIPScalarRange(double lo, double hi)
{
  this->HexVolumeMapper->SetAverageIPScalarRange(lo, hi);
}

void vtkHexahedralVolumeRepresentation::SetIsosurfaceValue(int i, double value)
{
  this->Property->GetIsoSurfaceValues()->SetValue(i, value);
}

void vtkHexahedralVolumeRepresentation::SetNumberOfIsosurfaces(int number)
{
  this->Property->GetIsoSurfaceValues()->SetNumberOfContours(number);
}

void vtkHexahedralVolumeRepresentation::SetAutoAdjustSampleDistances(int adjust)
{
  this->HexVolumeMapper->SetAutoAdjustSampleDistances(adjust != 0);
}

void vtkHexahedralVolumeRepresentation::SetMaximumImageSampleDistance(int distance)
{
  this->HexVolumeMapper->SetMaximumImageSampleDistance(distance);
}

void vtkHexahedralVolumeRepresentation::SetMethod(int method)
{
  this->HexVolumeMapper->SetMethod(method);
}

void vtkHexahedralVolumeRepresentation::SetQuadratureOrder(int order)
{
  this->HexVolumeMapper->SetQuadratureOrder(order);
}

void vtkHexahedralVolumeRepresentation::SetErrorTolerance(double tolerance)
{
  this->HexVolumeMapper->SetErrorTolerance(tolerance);
}

void vtkHexahedralVolumeRepresentation::SetHexVolumeSampleDimensions(int x, int y, int z)
{
  this->HexVolumeMapper->SetSampleDimensions(x, y, z);
}

void vtkHexahedralVolumeRepresentation::SetHexVolumeSampleDistance(double distance)
{
  this->HexVolumeMapper->SetSampleDistance(distance);
}

void vtkHexahedralVolumeRepresentation::SetEarlyRayTerminationOpacity(double opacity)
{
  this->HexVolumeMapper->SetEarlyRayTerminationOpacity(opacity);
}

int vtkHexahedralVolumeRepresentation::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  info->Set(vtkAlgorithm::INPUT_IS_OPTIONAL(), 1);
  return 1;
}

int vtkHexahedralVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  // Not the superclass's: its preprocessor would split every hexahedron.
  vtkMath::UninitializeBounds(this->DataBounds);
  if (inputVector[0]->GetNumberOfInformationObjects() == 1)
  {
    this->Grid = AsUnstructuredGrid(vtkDataObject::GetData(inputVector[0], 0));
    if (this->Grid->GetNumberOfCells() > 0)
    {
      this->Grid->GetBounds(this->DataBounds);
    }
    if (this->UseSeparateOpacityArray)
    {
      this->AppendOpacityComponent(this->Grid);
    }
  }
  else
  {
    this->Grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  }
  return this->vtkVolumeRepresentation::RequestData(request, inputVector, outputVector);
}

int vtkHexahedralVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  // The superclass's handling, with this representation's grid as the piece.
  if (!this->vtkVolumeRepresentation::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE())
  {
    outInfo->Set(vtkPVRenderView::NEED_ORDERED_COMPOSITING(), 1);
    vtkPVRenderView::SetPiece(inInfo, this, this->Grid);
    vtkPVRenderView::SetOrderedCompositingConfiguration(inInfo, this,
      this->UseDataPartitions
        ? vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION
        : vtkPVRenderView::DATA_IS_REDISTRIBUTABLE | vtkPVRenderView::USE_DATA_FOR_LOAD_BALANCING);
    vtkPVRenderView::SetRedistributionModeToUniquelyAssignBoundaryCells(inInfo, this);
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix);
    vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, matrix);
    this->Actor->SetMapper(nullptr);
  }
  else if (request_type == vtkPVView::REQUEST_UPDATE_LOD())
  {
    this->LODGeometryFilter->SetInputData(vtkPVView::GetPiece(inInfo, this));
    this->LODGeometryFilter->SetUseOutline(inInfo->Has(vtkPVRenderView::USE_OUTLINE_FOR_LOD()) ? 1 : 0);
    this->LODGeometryFilter->Update();
    vtkPVRenderView::SetPieceLOD(inInfo, this, this->LODGeometryFilter->GetOutputDataObject(0));
  }
  else if (request_type == vtkPVView::REQUEST_RENDER())
  {
    this->UpdateMapperParameters();
    this->Actor->SetEnableLOD(inInfo->Has(vtkPVRenderView::USE_LOD()) ? 1 : 0);
    vtkAlgorithmOutput* producer = vtkPVRenderView::GetPieceProducer(inInfo, this);
    if (producer && vtkUnstructuredGrid::SafeDownCast(producer->GetProducer()->GetOutputDataObject(0)))
    {
      this->HexVolumeMapper->SetInputConnection(producer);
    }
    else
    {
      this->Actor->SetMapper(nullptr);
    }
    this->LODMapper->SetInputConnection(vtkPVRenderView::GetPieceProducerLOD(inInfo, this));
  }
  return 1;
}

void vtkHexahedralVolumeRepresentation::UpdateMapperParameters()
{
  this->Superclass::UpdateMapperParameters();
  // A vector array is coloured by its magnitude or one component, as the map says.
  vtkColorTransferFunction* color = this->Property->GetRGBTransferFunction(0);
  const bool component = color && color->GetVectorMode() == vtkScalarsToColors::COMPONENT;
  this->HexVolumeMapper->SetScalarComponent(component ? color->GetVectorComponent() : -1);
}

void vtkHexahedralVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "HexVolumeMapper: " << this->HexVolumeMapper << "\n";
}
