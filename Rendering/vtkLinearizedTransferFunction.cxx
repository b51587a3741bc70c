#include "vtkLinearizedTransferFunction.h"

#include "vtkColorTransferFunction.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <array>
#include <cmath>

vtkStandardNewMacro(vtkLinearizedTransferFunction);

namespace
{
// Colour (3) and opacity (1) of the property at one scalar, as VTK evaluates them.
using Sample = std::array<double, 4>;

struct PropertySampler
{
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkPiecewiseFunction* Opacity = nullptr;

  Sample operator()(double s) const
  {
    Sample v{ 0.0, 0.0, 0.0, 0.0 };
    if (this->Color)
    {
      // The continuous function, as VTK's volume mappers read it (GetTable): a
      // discretized map (ParaView's default vtkDiscretizableColorTransferFunction)
      // overrides GetColor with its surface colouring's lookup table.
      this->Color->vtkColorTransferFunction::GetColor(s, v.data());
    }
    else if (this->Gray)
    {
      v[0] = v[1] = v[2] = this->Gray->GetValue(s);
    }
    v[3] = this->Opacity ? this->Opacity->GetValue(s) : 0.0;
    return v;
  }
};

double Deviation(const Sample& a, const Sample& b)
{
  double d = 0.0;
  for (int c = 0; c < 4; ++c)
  {
    d = std::max(d, std::abs(a[c] - b[c]));
  }
  return d;
}

Sample Lerp(const Sample& a, const Sample& b, double w)
{
  Sample v;
  for (int c = 0; c < 4; ++c)
  {
    v[c] = a[c] + w * (b[c] - a[c]);
  }
  return v;
}

struct Node
{
  double S;
  Sample V;
};

// Inserts nodes into (a, b) until the chord is within tolerance at the probe points.
struct Refiner
{
  const PropertySampler& Sampler;
  double Tolerance;
  size_t MaxNodes;
  std::vector<Node>& Out;
  double MaxDeviation = 0.0;
  bool HitCap = false;

  static constexpr int MaxDepth = 30;

  void Refine(double a, const Sample& va, double b, const Sample& vb, int depth)
  {
    static const double probes[3] = { 0.25, 0.5, 0.75 };
    double worst = 0.0;
    Sample mid{};
    for (double w : probes)
    {
      const double x = a + w * (b - a);
      const Sample v = this->Sampler(x);
      worst = std::max(worst, Deviation(v, Lerp(va, vb, w)));
      if (w == 0.5)
      {
        mid = v;
      }
    }
    const double m = 0.5 * (a + b);
    const bool canSplit = depth < MaxDepth && m > a && m < b;
    if (worst <= this->Tolerance || !canSplit || this->Out.size() + 2 > this->MaxNodes)
    {
      this->HitCap = this->HitCap || (worst > this->Tolerance && canSplit);
      this->MaxDeviation = std::max(this->MaxDeviation, worst);
      return;
    }
    this->Refine(a, va, m, mid, depth + 1);
    this->Out.push_back(Node{ m, mid });
    this->Refine(m, mid, b, vb, depth + 1);
  }
};

// One-sided limits at a breakpoint: VTK's functions are continuous except at
// duplicate nodes and where clamping is off at the ends of their range.
double Offset(double s, double width)
{
  return std::max(std::abs(s), width) * 1e-10;
}
}

vtkLinearizedTransferFunction::vtkLinearizedTransferFunction() = default;
vtkLinearizedTransferFunction::~vtkLinearizedTransferFunction() = default;

bool vtkLinearizedTransferFunction::Build(vtkVolumeProperty* property, int component)
{
  if (!property)
  {
    vtkErrorMacro("Build: no volume property given.");
    return false;
  }
  if (component < 0 || component >= VTK_MAX_VRCOMP)
  {
    vtkErrorMacro("Build: component " << component << " is outside [0, " << VTK_MAX_VRCOMP << ").");
    return false;
  }
  PropertySampler sampler;
  if (property->GetColorChannels(component) == 1)
  {
    sampler.Gray = property->GetGrayTransferFunction(component);
  }
  else
  {
    sampler.Color = property->GetRGBTransferFunction(component);
  }
  sampler.Opacity = property->GetScalarOpacity(component);
  double unitDistance = property->GetScalarOpacityUnitDistance(component);
  if (!(unitDistance > 0.0) || !std::isfinite(unitDistance))
  {
    vtkWarningMacro("ScalarOpacityUnitDistance " << unitDistance << " is not positive; using 1.");
    unitDistance = 1.0;
  }

  // Breakpoints: every node of both functions.
  std::vector<double> breaks;
  auto addNodes = [&breaks](auto* function, int width) {
    if (!function)
    {
      return;
    }
    std::vector<double> value(static_cast<size_t>(width));
    for (int i = 0; i < function->GetSize(); ++i)
    {
      function->GetNodeValue(i, value.data());
      if (std::isfinite(value[0]))
      {
        breaks.push_back(value[0]);
      }
    }
  };
  addNodes(sampler.Color, 6);
  addNodes(sampler.Gray, 4);
  addNodes(sampler.Opacity, 4);
  std::sort(breaks.begin(), breaks.end());
  breaks.erase(std::unique(breaks.begin(), breaks.end()), breaks.end());

  std::vector<Node> nodes;
  Refiner refiner{ sampler, this->Tolerance, static_cast<size_t>(this->MaximumNumberOfNodes), nodes };
  const double width = breaks.empty() ? 0.0 : breaks.back() - breaks.front();
  for (size_t i = 0; i < breaks.size(); ++i)
  {
    const double s = breaks[i];
    const double delta = Offset(s, width);
    const Sample left = sampler(s - delta);
    const Sample right = sampler(s + delta);
    const Sample at = sampler(s);
    if (Deviation(left, right) > this->Tolerance)
    {
      nodes.push_back(Node{ s, left });
      nodes.push_back(Node{ s, right });
    }
    else
    {
      nodes.push_back(Node{ s, at });
    }
    if (i + 1 < breaks.size())
    {
      const double next = breaks[i + 1];
      const Sample nextLeft = sampler(next - Offset(next, width));
      refiner.Refine(s, nodes.back().V, next, nextLeft, 0);
    }
  }
  if (refiner.HitCap)
  {
    vtkWarningMacro("Transfer function needs more than " << this->MaximumNumberOfNodes
                                                         << " nodes for tolerance "
                                                         << this->Tolerance
                                                         << "; largest deviation "
                                                         << refiner.MaxDeviation << ".");
  }

  std::vector<double> scalars, colors, opacities, extinctions;
  for (const Node& n : nodes)
  {
    scalars.push_back(n.S);
    for (int c = 0; c < 3; ++c)
    {
      colors.push_back(n.V[c]);
    }
    const double alpha = std::max(n.V[3], 0.0);
    opacities.push_back(alpha);
    extinctions.push_back(alpha / unitDistance);
  }
  this->MaximumDeviation = refiner.MaxDeviation;
  if (scalars == this->Scalars && colors == this->Colors && extinctions == this->Extinctions &&
    unitDistance == this->UnitDistance)
  {
    return true;
  }
  this->Scalars.swap(scalars);
  this->Colors.swap(colors);
  this->Opacities.swap(opacities);
  this->Extinctions.swap(extinctions);
  this->UnitDistance = unitDistance;
  this->FloatScalars.assign(this->Scalars.begin(), this->Scalars.end());
  this->FloatColors.assign(this->Colors.begin(), this->Colors.end());
  this->FloatExtinctions.assign(this->Extinctions.begin(), this->Extinctions.end());
  this->Modified();
  return true;
}

void vtkLinearizedTransferFunction::GetNodeColor(int i, double rgb[3]) const
{
  for (int c = 0; c < 3; ++c)
  {
    rgb[c] = this->Colors[3 * i + c];
  }
}

void vtkLinearizedTransferFunction::Evaluate(double s, double rgb[3], double* tau) const
{
  vtkHexVolumeNumerics::Vec3<double> kappa;
  vtkHexVolumeNumerics::EvaluateTransferFunction(this->GetView(), s, kappa, *tau);
  rgb[0] = kappa.x;
  rgb[1] = kappa.y;
  rgb[2] = kappa.z;
}

bool vtkLinearizedTransferFunction::IsTransparent() const
{
  return std::none_of(
    this->Extinctions.begin(), this->Extinctions.end(), [](double t) { return t > 0.0; });
}

bool vtkLinearizedTransferFunction::HasExtinctionIn(double lo, double hi) const
{
  if (this->Scalars.empty() || !(lo <= hi))
  {
    return !this->Scalars.empty() && !this->IsTransparent(); // NaN bounds: assume so
  }
  // The maximum of a piecewise-linear function over [lo, hi] is at an end or a node.
  double rgb[3];
  double tau = 0.0;
  for (double s : { lo, hi })
  {
    this->Evaluate(s, rgb, &tau);
    if (tau > 0.0)
    {
      return true;
    }
  }
  const auto first = std::lower_bound(this->Scalars.begin(), this->Scalars.end(), lo);
  const auto last = std::upper_bound(this->Scalars.begin(), this->Scalars.end(), hi);
  for (auto it = first; it != last; ++it)
  {
    if (this->Extinctions[static_cast<size_t>(it - this->Scalars.begin())] > 0.0)
    {
      return true;
    }
  }
  return false;
}

void vtkLinearizedTransferFunction::GetScalarRange(double range[2]) const
{
  range[0] = this->Scalars.empty() ? 0.0 : this->Scalars.front();
  range[1] = this->Scalars.empty() ? 0.0 : this->Scalars.back();
}

vtkHexVolumeNumerics::TransferFunctionView<double> vtkLinearizedTransferFunction::GetView() const
{
  vtkHexVolumeNumerics::TransferFunctionView<double> view;
  view.NumberOfNodes = this->GetNumberOfNodes();
  view.Scalars = this->Scalars.data();
  view.Colors = this->Colors.data();
  view.Extinctions = this->Extinctions.data();
  return view;
}

vtkHexVolumeNumerics::TransferFunctionView<float> vtkLinearizedTransferFunction::GetFloatView() const
{
  vtkHexVolumeNumerics::TransferFunctionView<float> view;
  view.NumberOfNodes = this->GetNumberOfNodes();
  view.Scalars = this->FloatScalars.data();
  view.Colors = this->FloatColors.data();
  view.Extinctions = this->FloatExtinctions.data();
  return view;
}

void vtkLinearizedTransferFunction::ToImageMapperConvention(
  vtkVolumeProperty* source, double lo, double hi, vtkVolumeProperty* target)
{
  vtkNew<vtkPiecewiseFunction> opacity;
  vtkPiecewiseFunction* alpha = source->GetScalarOpacity();
  constexpr int kSamples = 256;
  for (int i = 0; i <= kSamples; ++i)
  {
    const double s = lo + (hi - lo) * i / kSamples;
    opacity->AddPoint(s, 1.0 - std::exp(-alpha->GetValue(s)));
  }
  target->SetColor(source->GetRGBTransferFunction());
  target->SetScalarOpacity(opacity);
  target->SetScalarOpacityUnitDistance(source->GetScalarOpacityUnitDistance());
  target->SetInterpolationTypeToLinear();
}

std::vector<float> vtkLinearizedTransferFunction::GetShaderTable(double origin, double scale) const
{
  std::vector<float> table;
  table.reserve(5 * this->Scalars.size());
  for (size_t i = 0; i < this->Scalars.size(); ++i)
  {
    for (double v : { (this->Scalars[i] - origin) * scale, this->Extinctions[i], this->Colors[3 * i], this->Colors[3 * i + 1],
           this->Colors[3 * i + 2] })
    {
      table.push_back(static_cast<float>(v));
    }
  }
  return table;
}

void vtkLinearizedTransferFunction::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Tolerance: " << this->Tolerance << "\n";
  os << indent << "MaximumNumberOfNodes: " << this->MaximumNumberOfNodes << "\n";
  os << indent << "NumberOfNodes: " << this->GetNumberOfNodes() << "\n";
  os << indent << "UnitDistance: " << this->UnitDistance << "\n";
  os << indent << "MaximumDeviation: " << this->MaximumDeviation << "\n";
}
