// The C++ route: a VTK pipeline built with the module (tornado source -> sampler ->
// XML writer, and sampler -> accumulator -> PNG writer for the attenuated model), then
// the written files read back and checked.
//   MetropolisPipeline <output.vtp> [points] [dimension]
#include "vtkMetropolisPointSampler.h"
#include "vtkParticleImageAccumulator.h"
#include "vtkTornadoSource.h"

#include <vtkDataArray.h>
#include <vtkFieldData.h>
#include <vtkImageCast.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdlib>
#include <iostream>
#include <string>

int main(int argc, char* argv[])
{
  if (argc < 2)
  {
    std::cerr << "usage: " << argv[0] << " output.vtp [points] [dimension]\n";
    return 2;
  }
  const vtkIdType points = argc > 2 ? std::atoll(argv[2]) : 100000;
  const int dimension = argc > 3 ? std::atoi(argv[3]) : 64;

  vtkNew<vtkTornadoSource> tornado;
  tornado->SetDimensions(dimension, dimension, dimension);

  // The funnel: the top tenth of the velocity magnitude.
  vtkNew<vtkPiecewiseFunction> core;
  core->AddPoint(0.0, 0.0);
  core->AddPoint(0.2, 0.0);
  core->AddPoint(0.32, 1.0);

  vtkNew<vtkMetropolisPointSampler> sampler;
  sampler->SetInputConnection(tornado->GetOutputPort());
  sampler->SetInputArrayToProcess(
    0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS, "VelocityMagnitude");
  sampler->SetTransferFunction(core);
  sampler->SetNumberOfPoints(points);

  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetInputConnection(sampler->GetOutputPort());
  writer->SetFileName(argv[1]);
  // Inline binary: the appended section trips the XML reader with expat >= 2.6 (Debian 12
  // updates), so write what every ParaView reads back.
  writer->SetDataModeToBinary();
  if (!writer->Write())
  {
    std::cerr << "writing failed\n";
    return 1;
  }

  vtkNew<vtkXMLPolyDataReader> reader;
  reader->SetFileName(argv[1]);
  reader->Update();
  vtkPolyData* cloud = reader->GetOutput();
  vtkDataArray* rho = cloud->GetPointData()->GetArray("Density");
  vtkDataArray* mass = cloud->GetFieldData()->GetArray("TotalMass");
  if (cloud->GetNumberOfPoints() != points || !rho || !mass || mass->GetComponent(0, 0) <= 0)
  {
    std::cerr << "unexpected output: " << cloud->GetNumberOfPoints() << " points\n";
    return 1;
  }
  double range[2];
  rho->GetRange(range);
  if (range[0] <= 0.0)
  {
    std::cerr << "a point with zero density\n";
    return 1;
  }
  std::cout << cloud->GetNumberOfPoints() << " points written to " << argv[1] << ", TotalMass "
            << mass->GetComponent(0, 0) << ", acceptance "
            << cloud->GetFieldData()->GetArray("AcceptanceRate")->GetComponent(0, 0) << "\n";

  // The same points as an image: attenuated illuminant particles (a = 50), z_max from the
  // sampler's density field (its second output). Changing the view re-runs only this.
  vtkNew<vtkParticleImageAccumulator> accumulator;
  accumulator->SetInputConnection(sampler->GetOutputPort(0));
  accumulator->SetSourceConnection(sampler->GetOutputPort(1));
  accumulator->SetRenderingModelToAttenuatedIlluminant();
  accumulator->SetAttenuationA(50.0);
  vtkNew<vtkImageCast> cast;
  cast->SetInputConnection(accumulator->GetOutputPort());
  cast->SetOutputScalarTypeToUnsignedChar();
  cast->ClampOverflowOn();
  const std::string png = std::string(argv[1]) + ".png";
  vtkNew<vtkPNGWriter> pngWriter;
  pngWriter->SetInputConnection(cast->GetOutputPort());
  pngWriter->SetFileName(png.c_str());
  pngWriter->Write();
  vtkNew<vtkPNGReader> pngReader;
  pngReader->SetFileName(png.c_str());
  pngReader->Update();
  const int* dims = pngReader->GetOutput()->GetDimensions();
  if (dims[0] != dimension || dims[1] != dimension)
  {
    std::cerr << "unexpected image: " << dims[0] << " x " << dims[1] << "\n";
    return 1;
  }
  double intensity[2];
  pngReader->GetOutput()->GetPointData()->GetScalars()->GetRange(intensity);
  if (intensity[1] != 255.0)
  {
    std::cerr << "the brightest pixel is " << intensity[1] << ", not 255\n";
    return 1;
  }
  std::cout << "attenuated illuminant image " << dims[0] << " x " << dims[1] << " written to "
            << png << "\n";
  return 0;
}
