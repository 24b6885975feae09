// A downstream VTK pipeline built against the installed MetropolisSampling package:
// tornado source -> vtkMetropolisPointSampler -> vtkParticleImageAccumulator (X-ray)
// -> vtkXMLImageDataWriter, then the file read back and checked against what the
// X-ray model guarantees: the pixel counts add up to the points that fall in the view, and
// the sum of Estimate x pixel area is the sampler's TotalMass.
//   sample_to_image [--version] <output.vti> [points] [dimension]
#include <vtkMetropolisPointSampler.h>
#include <vtkParticleImageAccumulator.h>
#include <vtkTornadoSource.h>
#include <MetropolisSamplingVersion.h>

#include <vtkDataArray.h>
#include <vtkDataObject.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLImageDataWriter.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  if (argc > 1 && std::string(argv[1]) == "--version")
  {
    // The header the program was built with and the library it runs with.
    std::cout << "sample_to_image (MetropolisSampling) " << METROPOLIS_SAMPLING_VERSION
              << ", library " << vtkMetropolisPointSampler::GetVersion() << "\n";
    return std::string(METROPOLIS_SAMPLING_VERSION) == vtkMetropolisPointSampler::GetVersion()
      ? EXIT_SUCCESS
      : EXIT_FAILURE;
  }
  if (argc < 2)
  {
    std::cerr << "usage: sample_to_image [--version] <output.vti> [points] [dimension]\n";
    return EXIT_FAILURE;
  }
  const vtkIdType points = argc > 2 ? std::atoll(argv[2]) : 200000;
  const int dimension = argc > 3 ? std::atoi(argv[3]) : 64;

  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);
  vtkNew<vtkPiecewiseFunction> opacity; // rho of the velocity magnitude: the funnel
  opacity->AddPoint(0.0, 0.0);
  opacity->AddPoint(0.2, 0.0);
  opacity->AddPoint(0.32, 1.0);
  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(tornado->GetOutputPort());
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
  sampler->SetTransferFunction(opacity);
  sampler->SetNumberOfPoints(points);
  sampler->SetSeed(1);

  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputConnection(sampler->GetOutputPort(0));
  accumulator->SetSourceConnection(sampler->GetOutputPort(1));
  accumulator->SetRenderingModel(vtkParticleImageAccumulator::XRAY);

  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetInputConnection(accumulator->GetOutputPort());
  writer->SetFileName(argv[1]);
  if (writer->Write() != 1)
  {
    std::cerr << "could not write " << argv[1] << "\n";
    return EXIT_FAILURE;
  }
  vtkPolyData* cloud = sampler->GetOutput();
  const double mass = cloud->GetFieldData()->GetArray("TotalMass")->GetTuple1(0);

  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName(argv[1]);
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  vtkDataArray* count = image->GetPointData()->GetArray("Count");
  vtkDataArray* estimate = image->GetPointData()->GetArray("Estimate");
  if (!count || !estimate)
  {
    std::cerr << "the image has no Count or Estimate array\n";
    return EXIT_FAILURE;
  }
  double counted = 0.0, integral = 0.0;
  for (vtkIdType p = 0; p < count->GetNumberOfTuples(); ++p)
  {
    counted += count->GetTuple1(p);
    integral += estimate->GetTuple1(p);
  }
  double spacing[3];
  image->GetSpacing(spacing);
  integral *= spacing[0] * spacing[1];
  int dims[3];
  image->GetDimensions(dims);
  std::cout << "MetropolisSampling " << vtkMetropolisPointSampler::GetVersion() << ": "
            << cloud->GetNumberOfPoints() << " points of a " << dimension << "^3 tornado, "
            << dims[0] << " x " << dims[1] << " X-ray image in " << argv[1] << "\n"
            << "  points counted in pixels: " << counted << "\n"
            << "  sum of Estimate x pixel area: " << integral << ", TotalMass " << mass << "\n";
  const bool ok = cloud->GetNumberOfPoints() == points && counted == static_cast<double>(points) &&
    std::abs(integral - mass) <= 1e-9 * mass;
  std::cout << (ok ? "passed" : "FAILED") << "\n";
  return ok ? EXIT_SUCCESS : EXIT_FAILURE;
}
