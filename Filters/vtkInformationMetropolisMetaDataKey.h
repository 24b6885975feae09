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
#include "vtkInformationIntegerVectorKey.h"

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

/**
 * @class   vtkInformationMetropolisPassKey
 * @brief   the streamed-sampling request (pass, passes) of vtkMetropolisPointSampler::PASS
 *
 * A request key: it travels upstream (copied from a filter's output to its inputs during
 * REQUEST_UPDATE_EXTENT, so pass-through filters forward it), makes the producer execute
 * again when the requested pass differs from the one its data holds, and stores the pass
 * in the data's information (the DATA key) after execution. No request means (0, 1): the
 * whole output.
 */
class METROPOLISSAMPLINGFILTERS_EXPORT vtkInformationMetropolisPassKey
  : public vtkInformationIntegerVectorKey
{
public:
  vtkTypeMacro(vtkInformationMetropolisPassKey, vtkInformationIntegerVectorKey);

  vtkInformationMetropolisPassKey(const char* name,
    const char* location,
    vtkInformationIntegerVectorKey* dataKey)
    : vtkInformationIntegerVectorKey(name, location, 2)
    , DataKey(dataKey)
  {
  }

  /// (pass, passes) requested in info, or (0, 1).
  void GetPass(vtkInformation* info, int pass[2]);

  void CopyDefaultInformation(vtkInformation* request,
    vtkInformation* fromInfo,
    vtkInformation* toInfo) override;
  bool NeedToExecute(vtkInformation* pipelineInfo, vtkInformation* dobjInfo) override;
  void StoreMetaData(vtkInformation* request,
    vtkInformation* pipelineInfo,
    vtkInformation* dobjInfo) override;

private:
  vtkInformationIntegerVectorKey* DataKey;

  vtkInformationMetropolisPassKey(const vtkInformationMetropolisPassKey&) = delete;
  void operator=(const vtkInformationMetropolisPassKey&) = delete;
};

/**
 * @class   vtkMetropolisSamplingKeys
 * @brief   the information keys the sampler publishes and the accumulator reads
 *
 * Kept apart from both filters so that neither depends on the other: the sampler sets
 * them, the accumulator (and any consumer) reads them. vtkMetropolisPointSampler's
 * static methods of the same names return these keys.
 */
class METROPOLISSAMPLINGFILTERS_EXPORT vtkMetropolisSamplingKeys
{
public:
  /// The source grid's geometry for an image-data input, published on port 0 in
  /// RequestInformation: bounds (6), dimensions (3) and axes (9, the direction matrix).
  static vtkInformationDoubleVectorKey* SOURCE_BOUNDS();
  static vtkInformationDoubleVectorKey* SOURCE_DIMENSIONS();
  static vtkInformationDoubleVectorKey* SOURCE_AXES();

  /// Streamed sampling: the request (pass, passes) on output port 0, and the pass an
  /// output holds (pipeline meta-data).
  static vtkInformationIntegerVectorKey* PASS();
  static vtkInformationIntegerVectorKey* DATA_PASS();
};

#endif
