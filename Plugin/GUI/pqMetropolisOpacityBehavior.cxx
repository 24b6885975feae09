#include "pqMetropolisOpacityBehavior.h"

#include <pqApplicationCore.h>
#include <pqDataRepresentation.h>
#include <pqOutputPort.h>
#include <pqPipelineSource.h>
#include <pqProxy.h>
#include <pqServer.h>
#include <pqServerManagerModel.h>
#include <vtkCommand.h>
#include <vtkDataObject.h>
#include <vtkEventQtSlotConnect.h>
#include <vtkNew.h>
#include <vtkPVArrayInformation.h>
#include <vtkPVDataInformation.h>
#include <vtkSMPVRepresentationProxy.h>
#include <vtkSMProperty.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxy.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSMTransferFunctionManager.h>
#include <vtkSMTransferFunctionProxy.h>
#include <vtkSMViewProxy.h>
#include <vtkSmartPointer.h>

#include <QTimer>
#include <QVariant>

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
  if (proxy && std::string(proxy->GetXMLName()) == "ParticleImageAccumulator")
  {
    this->Images.insert(source); // shown as the paper's images after each Apply
    return;
  }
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
  this->Images.remove(source);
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
  vtkSMSessionProxyManager* pxm = proxy->GetSessionProxyManager();
  // The array's colour map and its opacity function take the input's range of the array
  // when they are new (a fresh map spans [0, 1] whatever the data), and grow to it
  // otherwise, as ParaView does when a display is coloured by the array (grow on Apply).
  const bool fresh =
    !pxm->GetProxy("lookup_tables", (std::string(array) + ".PVLookupTable").c_str());
  vtkSMPropertyHelper inputs(proxy, "Input");
  auto* input = vtkSMSourceProxy::SafeDownCast(inputs.GetAsProxy(0));
  vtkPVDataInformation* info = input ? input->GetDataInformation(inputs.GetOutputPort(0)) : nullptr;
  const int association = vtkSMPropertyHelper(proxy, "Scalars").GetAsInt(3) == 1
                            ? vtkDataObject::FIELD_ASSOCIATION_CELLS
                            : vtkDataObject::FIELD_ASSOCIATION_POINTS;
  vtkPVArrayInformation* range = info ? info->GetArrayInformation(array, association) : nullptr;
  if (range)
  {
    double bounds[2];
    range->GetComponentRange(-1, bounds);
    vtkSMProxy* colors = manager->GetColorTransferFunction(array, pxm);
    vtkSMTransferFunctionProxy::RescaleTransferFunction(colors, bounds, /*extend=*/!fresh);
    vtkSMTransferFunctionProxy::RescaleTransferFunction(
      manager->GetOpacityTransferFunction(array, pxm), bounds, /*extend=*/!fresh);
  }
  follower.Opacity = manager->GetOpacityTransferFunction(array, pxm);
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
  if (this->Images.contains(source) && source->modifiedState() == pqProxy::UNMODIFIED)
  {
    // Applied: once the Apply has shown the image (after this signal), show it as the
    // paper's image, in colour where it has colours.
    QPointer<pqPipelineSource> guard(source);
    QTimer::singleShot(0,
      this,
      [guard]()
      {
        if (guard)
        {
          showImage(guard);
        }
      });
    return;
  }
  auto found = this->Followers.find(source);
  if (found == this->Followers.end())
  {
    return;
  }
  if (!found->Colored && source->modifiedState() == pqProxy::UNMODIFIED)
  {
    // The first Apply: once it has shown the points (after this signal), colour them.
    found->Colored = true;
    QPointer<pqPipelineSource> guard(source);
    QTimer::singleShot(0,
      this,
      [this, guard]()
      {
        if (guard)
        {
          this->colorByScalars(guard);
        }
      });
  }
  if (!found->Pending)
  {
    return;
  }
  if (source->modifiedState() == pqProxy::UNMODIFIED) // applied
  {
    copyPoints(*found);
  }
}

void pqMetropolisOpacityBehavior::colorByScalars(pqPipelineSource* source)
{
  // The points' displays colour by the Scalars array, as the Volume representation colours
  // by the array it takes its opacity from: the Color Map Editor, opened with the sampler
  // selected, then edits the colour map and the opacity curve the sampler follows, and the
  // legend is that array's.
  vtkSMProxy* sampler = source->getProxy();
  const char* array = vtkSMPropertyHelper(sampler, "Scalars").GetAsString(4);
  pqOutputPort* port = source->getOutputPort(0);
  vtkPVDataInformation* info = port ? port->getDataInformation() : nullptr;
  if (!array || !*array || !info ||
      !info->GetArrayInformation(array, vtkDataObject::FIELD_ASSOCIATION_POINTS))
  {
    return;
  }
  for (pqDataRepresentation* display : port->getRepresentations(nullptr))
  {
    if (!display || !display->getView() || !display->getProxy()->GetProperty("ColorArrayName"))
    {
      continue;
    }
    vtkSMPVRepresentationProxy::SetScalarColoring(display->getProxy(), array, vtkDataObject::POINT);
    vtkNew<vtkSMTransferFunctionManager> manager;
    manager->UpdateScalarBars(display->getViewProxy(),
      vtkSMTransferFunctionManager::HIDE_UNUSED_SCALAR_BARS |
        vtkSMTransferFunctionManager::SHOW_USED_SCALAR_BARS);
    display->renderViewEventually();
  }
}

void pqMetropolisOpacityBehavior::showImage(pqPipelineSource* source)
{
  // The accumulator's image: the illuminant models' colour image (RGB) as its colours,
  // with no colour map and no legend; otherwise Intensity in grey over [0, I_max], the
  // paper's figures, with its legend. Only displays coloured by Intensity or RGB change
  // (a user's other colouring stays), and the grey map is set once a display.
  pqOutputPort* port = source->getOutputPort(0);
  vtkPVDataInformation* info = port ? port->getDataInformation() : nullptr;
  if (!info)
  {
    return;
  }
  const bool rgb = info->GetArrayInformation("RGB", vtkDataObject::FIELD_ASSOCIATION_POINTS);
  const double maximum = vtkSMPropertyHelper(source->getProxy(), "MaximumIntensity").GetAsDouble();
  vtkNew<vtkSMTransferFunctionManager> manager;
  for (pqDataRepresentation* display : port->getRepresentations(nullptr))
  {
    vtkSMProxy* proxy = display ? display->getProxy() : nullptr;
    if (!proxy || !display->getView() || !proxy->GetProperty("ColorArrayName") ||
        !proxy->GetProperty("MapScalars"))
    {
      continue;
    }
    const char* colored = vtkSMPropertyHelper(proxy, "ColorArrayName").GetInputArrayNameToProcess();
    const std::string current = colored ? colored : "";
    if (current != "Intensity" && current != "RGB")
    {
      continue;
    }
    if (rgb)
    {
      vtkSMPVRepresentationProxy::SetScalarColoring(proxy, "RGB", vtkDataObject::POINT);
      vtkSMPropertyHelper(proxy, "MapScalars").Set(0);
      vtkSMPVRepresentationProxy::SetScalarBarVisibility(proxy, display->getViewProxy(), false);
    }
    else
    {
      vtkSMPVRepresentationProxy::SetScalarColoring(proxy, "Intensity", vtkDataObject::POINT);
      vtkSMPropertyHelper(proxy, "MapScalars").Set(1);
      vtkSMProxy* table = vtkSMPropertyHelper(proxy, "LookupTable").GetAsProxy();
      // The grey map once, for a display this Apply made (a user's own map stays).
      if (table && !display->property("MetropolisStyled").toBool())
      {
        vtkSMTransferFunctionProxy::ApplyPreset(table, "Grayscale", false);
        vtkSMTransferFunctionProxy::RescaleTransferFunction(table, 0.0, maximum, false);
        vtkSMPropertyHelper(table, "AutomaticRescaleRangeMode").Set(-1); // Never
        table->UpdateVTKObjects();
      }
      if (current != "Intensity")
      {
        vtkSMPVRepresentationProxy::SetScalarBarVisibility(proxy, display->getViewProxy(), true);
      }
    }
    display->setProperty("MetropolisStyled", true);
    proxy->UpdateVTKObjects();
    manager->UpdateScalarBars(
      display->getViewProxy(), vtkSMTransferFunctionManager::HIDE_UNUSED_SCALAR_BARS);
    if (rgb)
    {
      // The colour widget shows a legend for the new colouring once it sees it (queued):
      // a colour image has none.
      QPointer<pqDataRepresentation> guard(display);
      QTimer::singleShot(0,
        [guard]()
        {
          if (guard && guard->getViewProxy())
          {
            vtkSMPVRepresentationProxy::SetScalarBarVisibility(
              guard->getProxy(), guard->getViewProxy(), false);
            guard->renderViewEventually();
          }
        });
    }
    display->renderViewEventually();
  }
}
