#include "pqMetropolisOpacityBehavior.h"

#include <pqActiveObjects.h>
#include <pqApplicationCore.h>
#include <pqDataRepresentation.h>
#include <pqRepresentation.h>
#include <pqView.h>
#include <pqOutputPort.h>
#include <pqPipelineSource.h>
#include <pqPropertiesPanel.h>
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

#include <QApplication>
#include <QTimer>
#include <QVariant>

#include <string>
#include <vector>

const char* const pqMetropolisOpacityBehavior::CopyAnnotation = "MetropolisSampling.OpacityCopy";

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
  QObject::connect(model,
    &pqServerManagerModel::representationAdded,
    this,
    &pqMetropolisOpacityBehavior::representationAdded);
  QObject::connect(model,
    &pqServerManagerModel::preRepresentationRemoved,
    this,
    &pqMetropolisOpacityBehavior::representationRemoved);
}

void pqMetropolisOpacityBehavior::shutdown()
{
  this->Connections->Disconnect();
  this->Followers.clear();
  this->HiddenLegends.clear();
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
  Follower& follower = this->Followers[source];
  follower.Source = source;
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
  vtkSMProxy* given = vtkSMPropertyHelper(proxy, "TransferFunction").GetAsProxy();
  if (given && isCopyOf(given, source))
  {
    // A state file brought back the sampler with its copy: the link is restored once the
    // whole state is loaded (the array's colour map and opacity function with it), as it
    // was saved, and nothing re-samples.
    follower.Copy = given;
    follower.Colored = true;
    QPointer<pqPipelineSource> guard(source);
    QTimer::singleShot(0,
      this,
      [this, guard]()
      {
        auto found = guard ? this->Followers.find(guard.data()) : this->Followers.end();
        if (found != this->Followers.end())
        {
          this->relink(*found, /*rescale=*/false);
          showToPanels(found->Source);
          this->markIfStale(*found);
        }
      });
    return;
  }
  if (given)
  {
    // A function given when the sampler was made (a script) is the user's choice: the
    // sampler keeps it and follows nothing until Follow Color Map Opacity is ticked.
    vtkSMPropertyHelper(proxy, "FollowColorMapOpacity").Set(0);
    return;
  }
  this->makeCopy(follower);
  this->relink(follower, /*rescale=*/true);
  copyPoints(follower); // the first Apply samples the editor's function as it is now
  proxy->UpdateVTKObjects();
}

bool pqMetropolisOpacityBehavior::isCopyOf(vtkSMProxy* function, pqPipelineSource* source)
{
  // Marked so when made (the mark is saved in state files); a state saved before the mark
  // is recognised by the name the copy is registered under.
  if (function->HasAnnotation(CopyAnnotation))
  {
    return true;
  }
  vtkSMSessionProxyManager* pxm = function->GetSessionProxyManager();
  const char* name = pxm ? pxm->GetProxyName("piecewise_functions", function) : nullptr;
  return name && std::string(name) == copyName(source);
}

std::string pqMetropolisOpacityBehavior::copyName(pqPipelineSource* source)
{
  return std::string(source->getSMName().toUtf8().constData()) + "_Opacity";
}

void pqMetropolisOpacityBehavior::makeCopy(Follower& follower)
{
  // The sampler's own copy, registered so that state files and traces keep it.
  vtkSMProxy* proxy = follower.Source->getProxy();
  vtkSMSessionProxyManager* pxm = proxy->GetSessionProxyManager();
  vtkSmartPointer<vtkSMProxy> copy;
  copy.TakeReference(pxm->NewProxy("piecewise_functions", "PiecewiseFunction"));
  copy->SetAnnotation(CopyAnnotation, "1");
  const std::string name = copyName(follower.Source);
  pxm->RegisterProxy("piecewise_functions", name.c_str(), copy);
  follower.Copy = copy;
  vtkSMPropertyHelper(proxy, "TransferFunction").Set(copy);
}

void pqMetropolisOpacityBehavior::showToPanels(pqPipelineSource* source)
{
  // The Properties panel's Apply covers only the sources it has shown (the ones selected
  // so far): a sampler loaded from a state and not selected yet would stay modified with
  // Apply grey after an opacity edit. Each panel shows it once, out of sight (nothing is
  // drawn in between), and goes back to the active source; the selection is unchanged.
  pqActiveObjects& active = pqActiveObjects::instance();
  pqProxy* current = active.activePort();
  if (!current)
  {
    current = active.activeSource();
  }
  for (QWidget* window : QApplication::topLevelWidgets())
  {
    for (pqPropertiesPanel* panel : window->findChildren<pqPropertiesPanel*>())
    {
      panel->setPipelineProxy(source);
      panel->setPipelineProxy(current);
    }
  }
}

void pqMetropolisOpacityBehavior::markIfStale(Follower& follower)
{
  // Saved with an opacity edit not applied yet: the editor's curve differs from the one
  // sampled, and Apply samples it, as before saving.
  if (!follower.Opacity || !follower.Copy || !follower.Source)
  {
    return;
  }
  const std::vector<double> edited =
    vtkSMPropertyHelper(follower.Opacity, "Points").GetDoubleArray();
  const std::vector<double> sampled = vtkSMPropertyHelper(follower.Copy, "Points").GetDoubleArray();
  if (edited != sampled)
  {
    follower.Pending = true;
    if (follower.Source->modifiedState() == pqProxy::UNMODIFIED)
    {
      follower.Source->setModifiedState(pqProxy::MODIFIED);
    }
  }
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

void pqMetropolisOpacityBehavior::relink(Follower& follower, bool rescale)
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
  if (range && rescale)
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
  if (!found->Copy && vtkSMPropertyHelper(found->Source->getProxy(), "FollowColorMapOpacity").GetAsInt())
  {
    // Ticked on a sampler that had a function of its own: from now on it samples a copy
    // of the editor's.
    this->makeCopy(*found);
  }
  this->relink(*found, /*rescale=*/true);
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

namespace
{
/// The properties of a display that decide whether a Metropolis Image shows colours.
const char* const LegendProperties[] = { "Representation", "ImageRenderingModel",
  "ImageUseColors", "ColorArrayName", "LookupTable", "Visibility" };
}

void pqMetropolisOpacityBehavior::representationAdded(pqRepresentation* representation)
{
  auto* display = qobject_cast<pqDataRepresentation*>(representation);
  vtkSMProxy* proxy = display ? display->getProxy() : nullptr;
  // Every geometry display has the Metropolis Image among its representation types.
  if (!proxy || !proxy->GetProperty("ImageRenderingModel") || !proxy->GetProperty("Representation"))
  {
    return;
  }
  for (const char* name : LegendProperties)
  {
    if (vtkSMProperty* property = proxy->GetProperty(name))
    {
      this->Connections->Connect(property,
        vtkCommand::ModifiedEvent,
        this,
        SLOT(legendInputChanged(vtkObject*, unsigned long, void*)),
        display);
    }
  }
}

void pqMetropolisOpacityBehavior::representationRemoved(pqRepresentation* representation)
{
  vtkSMProxy* proxy = representation ? representation->getProxy() : nullptr;
  if (!proxy || !proxy->GetProperty("ImageRenderingModel"))
  {
    return;
  }
  for (const char* name : LegendProperties)
  {
    if (vtkSMProperty* property = proxy->GetProperty(name))
    {
      this->Connections->Disconnect(property);
    }
  }
}

void pqMetropolisOpacityBehavior::legendInputChanged(vtkObject*, unsigned long, void* clientData)
{
  // Once the change is complete (ParaView's colour widget shows a legend for a new
  // colouring after setting it): one update for the view however many properties moved.
  QPointer<pqDataRepresentation> display(static_cast<pqDataRepresentation*>(clientData));
  if (!display)
  {
    return;
  }
  QPointer<pqView> view(display->getView());
  if (!view || this->LegendUpdates.contains(view))
  {
    return;
  }
  this->LegendUpdates.insert(view);
  pqView* queued = view;
  QTimer::singleShot(0,
    this,
    [this, view, queued]()
    {
      this->LegendUpdates.remove(queued);
      if (view)
      {
        this->updateLegends(view);
      }
    });
}

bool pqMetropolisOpacityBehavior::showsGrey(vtkSMProxy* display)
{
  const char* type = vtkSMPropertyHelper(display, "Representation").GetAsString();
  if (!type || std::string(type) != "Metropolis Image")
  {
    return false;
  }
  // X-ray counts points: grey whatever the colour map; the illuminant models draw the
  // particles' colours only with Use Point Colors.
  return vtkSMPropertyHelper(display, "ImageRenderingModel").GetAsInt() == 0 ||
    !vtkSMPropertyHelper(display, "ImageUseColors").GetAsInt();
}

void pqMetropolisOpacityBehavior::updateLegends(pqView* view)
{
  // A colour map's legend in this view is hidden while the only visible displays coloured
  // by it are Metropolis Images drawn in grey, and shown again (if this hid it) once a
  // display shows that map's colours again.
  vtkSMProxy* viewProxy = view->getProxy();
  QMap<vtkSMProxy*, QPair<bool, bool>> tables; // map: (a grey picture, a coloured display)
  for (pqRepresentation* representation : view->getRepresentations())
  {
    auto* display = qobject_cast<pqDataRepresentation*>(representation);
    vtkSMProxy* proxy = display ? display->getProxy() : nullptr;
    if (!proxy || !display->isVisible() || !proxy->GetProperty("LookupTable") ||
        !proxy->GetProperty("ColorArrayName"))
    {
      continue;
    }
    vtkSMProxy* table = vtkSMPropertyHelper(proxy, "LookupTable").GetAsProxy();
    const char* array = vtkSMPropertyHelper(proxy, "ColorArrayName").GetInputArrayNameToProcess();
    if (!table || !array || !*array)
    {
      continue;
    }
    QPair<bool, bool>& seen = tables[table];
    if (proxy->GetProperty("ImageRenderingModel") && showsGrey(proxy))
    {
      seen.first = true;
    }
    else
    {
      seen.second = true;
    }
  }
  bool changed = false;
  for (auto it = tables.begin(); it != tables.end(); ++it)
  {
    vtkSMProxy* bar = vtkSMTransferFunctionProxy::FindScalarBarRepresentation(it.key(), viewProxy);
    const QPair<vtkSMProxy*, vtkSMProxy*> key(it.key(), viewProxy);
    if (!bar)
    {
      continue;
    }
    const bool shown = vtkSMPropertyHelper(bar, "Visibility").GetAsInt() != 0;
    if (it.value().first && !it.value().second && shown)
    {
      vtkSMPropertyHelper(bar, "Visibility").Set(0);
      bar->UpdateVTKObjects();
      this->HiddenLegends.insert(key);
      changed = true;
    }
    else if (it.value().second && !shown && this->HiddenLegends.contains(key))
    {
      vtkSMPropertyHelper(bar, "Visibility").Set(1);
      bar->UpdateVTKObjects();
      this->HiddenLegends.remove(key);
      changed = true;
    }
  }
  if (changed)
  {
    view->render();
  }
}
