/**
 * @class   vtkPremultipliedOverBackground
 * @brief   Composite a premultiplied RGBA image over a background colour, to 8-bit RGB.
 *
 * out = clamp(255 * (C + (1 - A) * Background)), rounded; what a framebuffer
 * cleared to Background shows after front-to-back volume compositing. Used to write
 * the reference renderer's float images as PNG and to compare them with screenshots.
 */
#ifndef vtkPremultipliedOverBackground_h
#define vtkPremultipliedOverBackground_h

#include "HexVolumeModule.h" // For export macro
#include "vtkImageAlgorithm.h"

class HEXVOLUME_EXPORT vtkPremultipliedOverBackground : public vtkImageAlgorithm
{
public:
  static vtkPremultipliedOverBackground* New();
  vtkTypeMacro(vtkPremultipliedOverBackground, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Background colour, components in [0, 1] (default black).
  vtkSetVector3Macro(Background, double);
  vtkGetVector3Macro(Background, double);
  ///@}

protected:
  vtkPremultipliedOverBackground();
  ~vtkPremultipliedOverBackground() override;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double Background[3] = { 0.0, 0.0, 0.0 };

private:
  vtkPremultipliedOverBackground(const vtkPremultipliedOverBackground&) = delete;
  void operator=(const vtkPremultipliedOverBackground&) = delete;
};

#endif
