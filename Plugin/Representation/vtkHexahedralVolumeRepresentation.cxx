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
#include "vtkMultiProcessController.h"
#include "vtkObjectFactory.h"
#include "vtkPVGeometryFilter.h"
#include "vtkPVLODVolume.h"
#include "vtkPVRenderView.h"
#include "vtkPolyDataMapper.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cstddef>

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

// The world box of data bounds under the actor's matrix (all eight corners: a rotation
// moves the extremes to other corners).
vtkBoundingBox WorldBox(const double bounds[6], vtkMatrix4x4* matrix)
{
  vtkBoundingBox box;
  if (!vtkMath::AreBoundsInitialized(bounds))
  {
    return box;
  }
  for (int corner = 0; corner < 8; ++corner)
  {
    double point[4] = { bounds[corner & 1], bounds[2 + ((corner >> 1) & 1)],
      bounds[4 + ((corner >> 2) & 1)], 1.0 };
    matrix->MultiplyPoint(point, point);
    box.AddPoint(point[0] / point[3], point[1] / point[3], point[2] / point[3]);
  }
  return box;
}

// Cuts `cell`, which holds the boxes of `ranks`, until each holds one (see
// ComputeOrderingBoxes); false where boxes that no plane parts were left as they are.
bool Partition(const std::vector<vtkBoundingBox>& pieces, std::vector<int> ranks,
  const vtkBoundingBox& cell, std::vector<vtkBoundingBox>& cells)
{
  if (ranks.size() == 1)
  {
    cells[ranks[0]] = cell;
    return true;
  }
  // The widest space between the boxes along any axis, found by sweeping them in the
  // order of their lower sides: a plane fits wherever a box starts at or beyond the
  // farthest upper side of those before it.
  int bestAxis = -1;
  size_t bestSplit = 0;
  double bestGap = -1.0;
  double bestPlane = 0.0;
  std::vector<int> bestOrder;
  for (int axis = 0; axis < 3; ++axis)
  {
    std::sort(ranks.begin(), ranks.end(), [&](int a, int b) {
      return pieces[a].GetMinPoint()[axis] < pieces[b].GetMinPoint()[axis];
    });
    double reach = pieces[ranks[0]].GetMaxPoint()[axis];
    for (size_t i = 1; i < ranks.size(); ++i)
    {
      const double start = pieces[ranks[i]].GetMinPoint()[axis];
      if (start >= reach && start - reach > bestGap)
      {
        bestAxis = axis;
        bestSplit = i;
        bestGap = start - reach;
        bestPlane = 0.5 * (reach + start);
        bestOrder = ranks;
      }
      reach = std::max(reach, pieces[ranks[i]].GetMaxPoint()[axis]);
    }
  }
  if (bestAxis < 0)
  {
    for (int rank : ranks)
    {
      cells[rank] = pieces[rank];
    }
    return false;
  }
  double lower[6], upper[6];
  cell.GetBounds(lower);
  cell.GetBounds(upper);
  lower[2 * bestAxis + 1] = bestPlane;
  upper[2 * bestAxis] = bestPlane;
  const auto middle = bestOrder.begin() + static_cast<std::ptrdiff_t>(bestSplit);
  const bool first =
    Partition(pieces, std::vector<int>(bestOrder.begin(), middle), vtkBoundingBox(lower), cells);
  const bool second =
    Partition(pieces, std::vector<int>(middle, bestOrder.end()), vtkBoundingBox(upper), cells);
  return first && second;
}
}

bool vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(
  const std::vector<vtkBoundingBox>& pieces, std::vector<vtkBoundingBox>& cells)
{
  cells.assign(pieces.size(), vtkBoundingBox());
  std::vector<int> ranks;
  vtkBoundingBox all;
  for (size_t rank = 0; rank < pieces.size(); ++rank)
  {
    if (pieces[rank].IsValid())
    {
      ranks.push_back(static_cast<int>(rank));
      all.AddBox(pieces[rank]);
    }
  }
  return ranks.empty() || Partition(pieces, ranks, all, cells);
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
  this->OverlapReported = false;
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

bool vtkHexahedralVolumeRepresentation::ComputeOrderingBounds(
  vtkMatrix4x4* matrix, double bounds[6])
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  const int ranks = controller ? controller->GetNumberOfProcesses() : 1;
  if (ranks < 2)
  {
    return false;
  }
  // Collective: every rank processes REQUEST_UPDATE for a visible representation, in
  // the same order, as every rank then redistributes for ordered compositing. World
  // coordinates: the ranks are ordered for the camera.
  double local[6];
  WorldBox(this->DataBounds, matrix).GetBounds(local);
  std::vector<double> gathered(6 * static_cast<size_t>(ranks));
  controller->AllGather(local, gathered.data(), 6);
  std::vector<vtkBoundingBox> pieces(ranks);
  for (int rank = 0; rank < ranks; ++rank)
  {
    pieces[rank].SetBounds(&gathered[6 * static_cast<size_t>(rank)]);
  }
  std::vector<vtkBoundingBox> cells;
  const int self = controller->GetLocalProcessId();
  if (!vtkHexahedralVolumeRepresentation::ComputeOrderingBoxes(pieces, cells) && self == 0 &&
    !this->OverlapReported)
  {
    vtkWarningMacro("Use Data Partitions: the bounding boxes of some ranks' pieces overlap, "
                    "so no order of those ranks suits every view, and where they overlap on "
                    "screen the image can be wrong. Turn Use Data Partitions off to let "
                    "ParaView redistribute the cells.");
    this->OverlapReported = true;
  }
  vtkMath::UninitializeBounds(bounds);
  if (cells[self].IsValid())
  {
    cells[self].GetBounds(bounds);
  }
  return true;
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
    vtkNew<vtkMatrix4x4> matrix;
    this->Actor->GetMatrix(matrix);
    double ordering[6];
    if (this->UseDataPartitions && this->ComputeOrderingBounds(matrix, ordering))
    {
      // ParaView 5.11 orders the ranks by the geometry bounds each reports (it reads
      // those even where bounds for ordered compositing are given), so this rank's cell
      // goes in both. The cells' union is the pieces', so the view's bounds stay theirs.
      vtkPVRenderView::SetOrderedCompositingConfiguration(
        inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION, ordering);
      vtkPVRenderView::SetGeometryBounds(inInfo, this, ordering);
    }
    else
    {
      const int redistributable =
        vtkPVRenderView::DATA_IS_REDISTRIBUTABLE | vtkPVRenderView::USE_DATA_FOR_LOAD_BALANCING;
      vtkPVRenderView::SetOrderedCompositingConfiguration(inInfo, this,
        this->UseDataPartitions ? vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION : redistributable);
      vtkPVRenderView::SetGeometryBounds(inInfo, this, this->DataBounds, matrix);
    }
    vtkPVRenderView::SetRedistributionModeToUniquelyAssignBoundaryCells(inInfo, this);
    vtkPVRenderView::SetRequiresDistributedRendering(inInfo, this, true);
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
