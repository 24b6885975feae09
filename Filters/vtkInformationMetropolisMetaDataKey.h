/**
 * @class   vtkInformationMetropolisMetaDataKey
 * @brief   a double-vector information key that travels downstream
 *
 * The pipeline copies it from a filter's first input to all its outputs during
 * REQUEST_INFORMATION, so meta-data published by vtkMetropolisPointSampler (the source
 * grid's geometry) reaches the accumulator through pass-through filters (ParaView
 * inserts one between every pair of filters).
 */
#ifndef vtkInformationMetropolisMetaDataKey_h
#define vtkInformationMetropolisMetaDataKey_h

#include "MetropolisSamplingFiltersModule.h"
#include "vtkInformationDoubleVectorKey.h"

class METROPOLISSAMPLINGFILTERS_EXPORT vtkInformationMetropolisMetaDataKey
  : public vtkInformationDoubleVectorKey
{
public:
  vtkTypeMacro(vtkInformationMetropolisMetaDataKey, vtkInformationDoubleVectorKey);

  vtkInformationMetropolisMetaDataKey(const char* name, const char* location, int length = -1)
    : vtkInformationDoubleVectorKey(name, location, length)
  {
  }

  void CopyDefaultInformation(vtkInformation* request,
    vtkInformation* fromInfo,
    vtkInformation* toInfo) override;

private:
  vtkInformationMetropolisMetaDataKey(const vtkInformationMetropolisMetaDataKey&) = delete;
  void operator=(const vtkInformationMetropolisMetaDataKey&) = delete;
};

#endif
