#include "vtkInformationMetropolisMetaDataKey.h"

#include <vtkInformation.h>
#include <vtkStreamingDemandDrivenPipeline.h>

vtkInformationKeySubclassMacro(vtkMetropolisSamplingKeys,
  SOURCE_BOUNDS,
  MetropolisMetaData,
  DoubleVector);
vtkInformationKeySubclassMacro(vtkMetropolisSamplingKeys,
  SOURCE_DIMENSIONS,
  MetropolisMetaData,
  DoubleVector);
vtkInformationKeySubclassMacro(vtkMetropolisSamplingKeys,
  SOURCE_AXES,
  MetropolisMetaData,
  DoubleVector);
vtkInformationKeyRestrictedMacro(vtkMetropolisSamplingKeys, DATA_PASS, IntegerVector, 2);

vtkInformationIntegerVectorKey* vtkMetropolisSamplingKeys::PASS()
{
  // Never deleted: the key manager would delete it after this library (a plugin) is gone.
  static vtkInformationMetropolisPassKey* key = new vtkInformationMetropolisPassKey(
    "PASS", "vtkMetropolisSamplingKeys", vtkMetropolisSamplingKeys::DATA_PASS());
  return key;
}

void vtkInformationMetropolisMetaDataKey::CopyDefaultInformation(vtkInformation* request,
  vtkInformation* fromInfo,
  vtkInformation* toInfo)
{
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_INFORMATION()))
  {
    this->ShallowCopy(fromInfo, toInfo);
  }
}

void vtkInformationMetropolisPassKey::GetPass(vtkInformation* info, int pass[2])
{
  pass[0] = 0;
  pass[1] = 1;
  if (info && info->Has(this) && info->Length(this) == 2)
  {
    info->Get(this, pass);
  }
}

void vtkInformationMetropolisPassKey::CopyDefaultInformation(vtkInformation* request,
  vtkInformation* fromInfo,
  vtkInformation* toInfo)
{
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
  {
    this->ShallowCopy(fromInfo, toInfo);
  }
}

bool vtkInformationMetropolisPassKey::NeedToExecute(vtkInformation* pipelineInfo,
  vtkInformation* dobjInfo)
{
  int requested[2];
  this->GetPass(pipelineInfo, requested);
  int held[2] = { 0, 1 };
  if (dobjInfo && dobjInfo->Has(this->DataKey) && dobjInfo->Length(this->DataKey) == 2)
  {
    dobjInfo->Get(this->DataKey, held);
  }
  return requested[0] != held[0] || requested[1] != held[1];
}

void vtkInformationMetropolisPassKey::StoreMetaData(vtkInformation*,
  vtkInformation* pipelineInfo,
  vtkInformation* dobjInfo)
{
  int pass[2];
  this->GetPass(pipelineInfo, pass);
  if (pass[1] > 1)
  {
    dobjInfo->Set(this->DataKey, pass, 2);
  }
  else
  {
    dobjInfo->Remove(this->DataKey);
  }
}
