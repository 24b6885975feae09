/**
 * @class   vtkTornadoSource
 * @brief   Crawfis's procedural tornado, the paper's 256^3 regular test volume
 *
 * Generates R. Crawfis's tornado vector field (Ohio State University,
 * gen_tornado) on a regular grid with unit spacing and the origin at 0: point
 * arrays "Velocity" (3 components) and "VelocityMagnitude". The magnitude is
 * largest along the funnel. Only the requested extent is generated, so the
 * source streams and runs in parallel under ParaView.
 */
#ifndef vtkTornadoSource_h
#define vtkTornadoSource_h

#include "MetropolisSamplingFiltersModule.h"
#include "vtkImageAlgorithm.h"

class METROPOLISSAMPLINGFILTERS_EXPORT vtkTornadoSource : public vtkImageAlgorithm
{
public:
  static vtkTornadoSource* New();
  vtkTypeMacro(vtkTornadoSource, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /// Point counts along x, y, z (each at least 2). Default 256 x 256 x 256.
  vtkSetVector3Macro(Dimensions, int);
  vtkGetVector3Macro(Dimensions, int);
  ///@}

  ///@{
  /// The formula's time argument; the funnel turns as it grows. Default 0.
  vtkSetMacro(Time, double);
  vtkGetMacro(Time, double);
  ///@}

  ///@{
  /// Also generate the 3-component "Velocity" array (12 bytes a point); off: only
  /// "VelocityMagnitude" (4 bytes a point), so that a 1024^3 tornado is a 4.3 GB volume,
  /// not 17 GB. Default on.
  vtkSetMacro(GenerateVelocity, bool);
  vtkGetMacro(GenerateVelocity, bool);
  vtkBooleanMacro(GenerateVelocity, bool);
  ///@}

protected:
  vtkTornadoSource();
  ~vtkTornadoSource() override = default;

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int Dimensions[3] = { 256, 256, 256 };
  double Time = 0.0;
  bool GenerateVelocity = true;

private:
  vtkTornadoSource(const vtkTornadoSource&) = delete;
  void operator=(const vtkTornadoSource&) = delete;
};

#endif
