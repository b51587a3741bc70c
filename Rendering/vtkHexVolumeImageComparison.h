/**
 * @class   vtkHexVolumeImageComparison
 * @brief   Error metrics between two images: RMSE, maximum absolute error, non-finite pixels.
 *
 * The accuracy tests and the benchmark compare every method against the reference
 * renderer with this one helper. Images must have the same dimensions; any scalar
 * type is accepted, each image's values are multiplied by its scale first (1/255 for
 * 8-bit framebuffers, 1 for float images), and the first NumberOfComponents
 * components are compared (0, the default: all components the two have in common).
 * Pixels where either image has a NaN or infinite value are counted, not compared.
 */
#ifndef vtkHexVolumeImageComparison_h
#define vtkHexVolumeImageComparison_h

#include "HexVolumeModule.h" // For export macro
#include "vtkObject.h"

class vtkImageData;

class HEXVOLUME_EXPORT vtkHexVolumeImageComparison : public vtkObject
{
public:
  static vtkHexVolumeImageComparison* New();
  vtkTypeMacro(vtkHexVolumeImageComparison, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Factor applied to the values of the first and the second image (default 1).
  vtkSetMacro(ScaleA, double);
  vtkGetMacro(ScaleA, double);
  vtkSetMacro(ScaleB, double);
  vtkGetMacro(ScaleB, double);
  ///@}

  ///@{
  /// Number of leading components to compare; 0 compares all common components.
  vtkSetClampMacro(NumberOfComponents, int, 0, 64);
  vtkGetMacro(NumberOfComponents, int);
  ///@}

  /// Compare; returns false (with an error) if the images cannot be compared.
  bool Compare(vtkImageData* a, vtkImageData* b);

  /// Root mean square of the differences over all compared values.
  vtkGetMacro(RMSE, double);
  /// Largest absolute difference, and the pixel (i, j) where it occurs.
  vtkGetMacro(MaximumAbsoluteError, double);
  vtkGetVector2Macro(MaximumErrorPixel, int);
  /// Pixels with a NaN or infinite component in the first / second image.
  vtkGetMacro(NumberOfNonFinitePixelsA, vtkIdType);
  vtkGetMacro(NumberOfNonFinitePixelsB, vtkIdType);
  /// Pixels compared (both finite).
  vtkGetMacro(NumberOfComparedPixels, vtkIdType);
  /// Peak signal-to-noise ratio for a peak of 1, in dB (inf for identical images).
  double GetPSNR() const;

protected:
  vtkHexVolumeImageComparison();
  ~vtkHexVolumeImageComparison() override;

  double ScaleA = 1.0;
  double ScaleB = 1.0;
  int NumberOfComponents = 0;
  double RMSE = 0.0;
  double MaximumAbsoluteError = 0.0;
  int MaximumErrorPixel[2] = { -1, -1 };
  vtkIdType NumberOfNonFinitePixelsA = 0;
  vtkIdType NumberOfNonFinitePixelsB = 0;
  vtkIdType NumberOfComparedPixels = 0;

private:
  vtkHexVolumeImageComparison(const vtkHexVolumeImageComparison&) = delete;
  void operator=(const vtkHexVolumeImageComparison&) = delete;
};

#endif
