#include "pqMetropolisOpacityBehavior.h"

#include <pqApplicationCore.h>
#include <pqPipelineSource.h>
#include <pqProxy.h>
#include <pqServer.h>
#include <pqServerManagerModel.h>
#include <vtkCommand.h>
#include <vtkEventQtSlotConnect.h>
#include <vtkNew.h>
#include <vtkSMProperty.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxy.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMTransferFunctionManager.h>
#include <vtkSmartPointer.h>

#include <string>

pqMetropolisOpacityBehavior::pqMetropolisOpacityBehavior(QObject* parent)
  : QObject(parent)
  , Connections(vtkEventQtSlotConnect::New())
{
}

pqMetropolisOpacityBehavior::~pqMetropolisOpacityBehavior()
{
  this->Connections->Delete();
}

void pqMetropolisOpacityBehavior::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(
    model, &pqServerManagerModel::sourceAdded, this, &pqMetropolisOpacityBehavior::sourceAdded);
  QObject::connect(model,
    &pqServerManagerModel::preSourceRemoved,
    this,
    &pqMetropolisOpacityBehavior::sourceRemoved);
  QObject::connect(model,
    &pqServerManagerModel::modifiedStateChanged,
    this,
    &pqMetropolisOpacityBehavior::modifiedStateChanged);
}

void pqMetropolisOpacityBehavior::shutdown()
{
  this->Connections->Disconnect();
  this->Followers.clear();
}

void pqMetropolisOpacityBehavior::sourceAdded(pqPipelineSource* source)
{
  vtkSMProxy* proxy = source ? source->getProxy() : nullptr;
  if (!proxy || std::string(proxy->GetXMLName()) != "MetropolisPointSampler" ||
      !proxy->GetProperty("FollowColorMapOpacity"))
  {
    return;
  }
  // A function given when the sampler was made (a script, a state file) is the user's
  // choice: the sampler keeps it and follows nothing.
  if (vtkSMPropertyHelper(proxy, "TransferFunction").GetAsProxy())
  {
    vtkSMPropertyHelper(proxy, "FollowColorMapOpacity").Set(0);
    return;
  }
  Follower& follower = this->Followers[source];
  follower.Source = source;
  // The sampler's own copy, registered so that state files and traces keep it.
  vtkSMSessionProxyManager* pxm = proxy->GetSessionProxyManager();
  vtkSmartPointer<vtkSMProxy> copy;
  copy.TakeReference(pxm->NewProxy("piecewise_functions", "PiecewiseFunction"));
  const std::string name = std::string(source->getSMName().toUtf8().constData()) + "_Opacity";
  pxm->RegisterProxy("piecewise_functions", name.c_str(), copy);
  follower.Copy = copy;
  vtkSMPropertyHelper(proxy, "TransferFunction").Set(copy);
  this->Connections->Connect(proxy->GetProperty("Scalars"),
    vtkCommand::ModifiedEvent,
    this,
    SLOT(linkChanged(vtkObject*, unsigned long, void*)),
    source);
  this->Connections->Connect(proxy->GetProperty("FollowColorMapOpacity"),
    vtkCommand::ModifiedEvent,
    this,
    SLOT(linkChanged(vtkObject*, unsigned long, void*)),
    source);
  this->relink(follower);
  copyPoints(follower); // the first Apply samples the editor's function as it is now
  proxy->UpdateVTKObjects();
}

void pqMetropolisOpacityBehavior::sourceRemoved(pqPipelineSource* source)
{
  auto found = this->Followers.find(source);
  if (found == this->Followers.end())
  {
    return;
  }
  if (found->Opacity)
  {
    this->Connections->Disconnect(found->Opacity->GetProperty("Points"));
  }
  vtkSMProxy* proxy = source->getProxy();
  this->Connections->Disconnect(proxy->GetProperty("Scalars"));
  this->Connections->Disconnect(proxy->GetProperty("FollowColorMapOpacity"));
  if (found->Copy)
  {
    vtkSMSessionProxyManager* pxm = proxy->GetSessionProxyManager();
    const char* name = pxm->GetProxyName("piecewise_functions", found->Copy);
    if (name)
    {
      pxm->UnRegisterProxy("piecewise_functions", name, found->Copy);
    }
  }
  this->Followers.erase(found);
}

void pqMetropolisOpacityBehavior::relink(Follower& follower)
{
  vtkSMProxy* proxy = follower.Source->getProxy();
  if (follower.Opacity)
  {
    this->Connections->Disconnect(follower.Opacity->GetProperty("Points"));
    follower.Opacity = nullptr;
  }
  if (!vtkSMPropertyHelper(proxy, "FollowColorMapOpacity").GetAsInt())
  {
    return;
  }
  const char* array = vtkSMPropertyHelper(proxy, "Scalars").GetAsString(4);
  if (!array || !*array)
  {
    return;
  }
  vtkNew<vtkSMTransferFunctionManager> manager;
  follower.Opacity = manager->GetOpacityTransferFunction(array, proxy->GetSessionProxyManager());
  if (follower.Opacity)
  {
    this->Connections->Connect(follower.Opacity->GetProperty("Points"),
      vtkCommand::ModifiedEvent,
      this,
      SLOT(opacityEdited(vtkObject*, unsigned long, void*)),
      follower.Source.data());
  }
}

void pqMetropolisOpacityBehavior::copyPoints(Follower& follower)
{
  if (!follower.Opacity || !follower.Copy)
  {
    return;
  }
  follower.Copy->GetProperty("Points")->Copy(follower.Opacity->GetProperty("Points"));
  follower.Copy->UpdateVTKObjects();
  follower.Pending = false;
}

void pqMetropolisOpacityBehavior::linkChanged(vtkObject*, unsigned long, void* clientData)
{
  auto found = this->Followers.find(static_cast<pqPipelineSource*>(clientData));
  if (found == this->Followers.end() || !found->Source)
  {
    return;
  }
  this->relink(*found);
  // The new array's function takes effect with the Apply the Scalars change waits for.
  found->Pending = found->Opacity != nullptr;
}

void pqMetropolisOpacityBehavior::opacityEdited(vtkObject*, unsigned long, void* clientData)
{
  auto found = this->Followers.find(static_cast<pqPipelineSource*>(clientData));
  if (found == this->Followers.end() || !found->Source)
  {
    return;
  }
  // Apply (or auto-apply) re-samples once; nothing runs while the curve is dragged.
  found->Pending = true;
  if (found->Source->modifiedState() == pqProxy::UNMODIFIED)
  {
    found->Source->setModifiedState(pqProxy::MODIFIED); // (not applied yet: it waits anyway)
  }
}

void pqMetropolisOpacityBehavior::modifiedStateChanged(pqServerManagerModelItem* item)
{
  auto* source = qobject_cast<pqPipelineSource*>(item);
  auto found = this->Followers.find(source);
  if (found == this->Followers.end() || !found->Pending)
  {
    return;
  }
  if (source->modifiedState() == pqProxy::UNMODIFIED) // applied
  {
    copyPoints(*found);
  }
}
