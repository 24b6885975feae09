// The benchmarks' volumes (real_volumes.py's, in C++): the tornado (VelocityMagnitude through
// the funnel 0:0, 0.2:0, 0.32:1), the brain MRI (T1 through 60:0, 90:1, 140:0.2, 255:0) and
// its uint8 labels (0 below T1 30, 1 to 70, 2 to 110, 3 above) through 1.5:0, 2:1, 2.5:0
// (label 2 only: a thin shell with sharp edges). Shared by MetropolisErrorVsTime and
// MetropolisMethodTime.
#ifndef MetropolisBenchmarkVolumes_h
#define MetropolisBenchmarkVolumes_h

#include "vtkTornadoSource.h"

#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkTrivialProducer.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLImageDataReader.h>

#include <string>
#include <utility>
#include <vector>

struct BenchmarkVolume
{
  vtkNew<vtkTornadoSource> Tornado;
  vtkNew<vtkXMLImageDataReader> Reader;
  vtkNew<vtkTrivialProducer> Labelled;
  vtkNew<vtkImageData> Labels;
  vtkNew<vtkPiecewiseFunction> Function;
  vtkAlgorithm* Source = nullptr; ///< the sampler's input
  std::string ArrayName;

  /// Sets up `volume` (tornado: dimension^3 points, not yet updated; brain and segmented:
  /// read from data, the MRI's .vti). Returns an error message, empty on success.
  std::string Build(const std::string& volume, const std::string& data, int dimension)
  {
    if (volume == "tornado")
    {
      this->Tornado->SetDimensions(dimension, dimension, dimension);
      this->Source = this->Tornado;
      this->ArrayName = "VelocityMagnitude";
      this->Nodes({ { 0.0, 0.0 }, { 0.2, 0.0 }, { 0.32, 1.0 } });
      return "";
    }
    if (volume != "brain" && volume != "segmented")
    {
      return "unknown volume " + volume + " (tornado, brain or segmented)";
    }
    this->Reader->SetFileName(data.c_str());
    this->Reader->Update();
    vtkImageData* grid = this->Reader->GetOutput();
    vtkDataArray* t1 = grid ? grid->GetPointData()->GetArray("T1") : nullptr;
    if (!t1 || grid->GetNumberOfPoints() == 0)
    {
      return data + ": no image with a point array T1";
    }
    if (volume == "brain")
    {
      this->Source = this->Reader;
      this->ArrayName = "T1";
      this->Nodes({ { 60, 0 }, { 90, 1 }, { 140, 0.2 }, { 255, 0 } });
      return "";
    }
    vtkNew<vtkUnsignedCharArray> label;
    label->SetName("Label");
    label->SetNumberOfTuples(t1->GetNumberOfTuples());
    for (vtkIdType i = 0; i < t1->GetNumberOfTuples(); ++i)
    {
      const double v = t1->GetComponent(i, 0);
      label->SetValue(i, static_cast<unsigned char>((v >= 30) + (v >= 70) + (v >= 110)));
    }
    this->Labels->CopyStructure(grid);
    this->Labels->GetPointData()->SetScalars(label);
    this->Labelled->SetOutput(this->Labels);
    this->Labelled->Update();
    this->Source = this->Labelled;
    this->ArrayName = "Label";
    this->Nodes({ { 1.5, 0 }, { 2, 1 }, { 2.5, 0 } });
    return "";
  }
  /// The image the sampler reads (after the source's update).
  vtkImageData* Grid() { return vtkImageData::SafeDownCast(this->Source->GetOutputDataObject(0)); }

private:
  void Nodes(const std::vector<std::pair<double, double>>& nodes)
  {
    for (const auto& [x, y] : nodes)
    {
      this->Function->AddPoint(x, y);
    }
  }
};

#endif
