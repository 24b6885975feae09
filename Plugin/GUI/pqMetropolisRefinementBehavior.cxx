#include "pqMetropolisRefinementBehavior.h"

#include <pqApplicationCore.h>
#include <pqDataRepresentation.h>
#include <pqOutputPort.h>
#include <pqPipelineFilter.h>
#include <pqPipelineSource.h>
#include <pqRepresentation.h>
#include <pqServerManagerModel.h>
#include <pqView.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxy.h>

#include <QList>
#include <QPointer>
#include <QSet>
#include <QTimer>
#include <QtGlobal>

#include <cstring>

namespace
{
/// Whether a representation of the view is a Metropolis Image still refining.
bool Refining(pqView* view)
{
  for (pqRepresentation* representation : view->getRepresentations())
  {
    vtkSMProxy* proxy = representation ? representation->getProxy() : nullptr;
    if (!proxy || !representation->isVisible() || !proxy->GetProperty("RefinementSteps") ||
        !proxy->GetProperty("RefinementStep") || !proxy->GetProperty("Representation"))
    {
      continue;
    }
    const char* type = vtkSMPropertyHelper(proxy, "Representation").GetAsString();
    if (!type || std::strcmp(type, "Metropolis Image") != 0 ||
        vtkSMPropertyHelper(proxy, "ImageRenderingModel").GetAsInt() != 3)
    {
      continue;
    }
    const int steps = vtkSMPropertyHelper(proxy, "RefinementSteps").GetAsInt();
    proxy->UpdatePropertyInformation(proxy->GetProperty("RefinementStep"));
    const int step = vtkSMPropertyHelper(proxy, "RefinementStep").GetAsInt();
    if (steps > 1 && step > 0 && step < steps)
    {
      return true;
    }
  }
  return false;
}

/// The GUI's preview: this many points (the sampler draws min(this, NumberOfPoints)), or
/// the environment's METROPOLIS_PREVIEW_POINTS (0: no preview).
vtkIdType PreviewPoints()
{
  bool ok = false;
  const qlonglong asked = qEnvironmentVariableIntValue("METROPOLIS_PREVIEW_POINTS", &ok);
  return ok && asked >= 0 ? static_cast<vtkIdType>(asked) : vtkIdType(1000000);
}
/// How long the preview stays alone on the screen before the full run starts.
constexpr int PreviewDelayMilliseconds = 250;

/// Whether a sampler upstream of the view's visible representations has a preview for its
/// output; with `refine`, asks each such sampler for its full run.
bool Previews(pqView* view, bool refine)
{
  QList<pqPipelineSource*> pending;
  for (pqRepresentation* representation : view->getRepresentations())
  {
    auto* data = qobject_cast<pqDataRepresentation*>(representation);
    if (data && data->isVisible() && data->getInput())
    {
      pending.push_back(data->getInput());
    }
  }
  QSet<pqPipelineSource*> seen;
  bool any = false;
  while (!pending.isEmpty())
  {
    pqPipelineSource* source = pending.takeFirst();
    if (!source || seen.contains(source))
    {
      continue;
    }
    seen.insert(source);
    if (auto* filter = qobject_cast<pqPipelineFilter*>(source))
    {
      for (pqOutputPort* port : filter->getAllInputs())
      {
        pending.push_back(port ? port->getSource() : nullptr);
      }
    }
    vtkSMProxy* sampler = source->getProxy();
    if (!sampler || !sampler->GetProperty("PreviewShown") || !sampler->GetProperty("RefinePreview"))
    {
      continue;
    }
    sampler->UpdatePropertyInformation(sampler->GetProperty("PreviewShown"));
    if (vtkSMPropertyHelper(sampler, "PreviewShown").GetAsInt() != 0)
    {
      if (refine)
      {
        sampler->InvokeCommand("RefinePreview");
        sampler->MarkModified(sampler); // the representations downstream update on the next render
      }
      any = true;
    }
  }
  return any;
}
} // namespace

pqMetropolisRefinementBehavior::pqMetropolisRefinementBehavior(QObject* parent)
  : QObject(parent)
{
}

pqMetropolisRefinementBehavior::~pqMetropolisRefinementBehavior() = default;

void pqMetropolisRefinementBehavior::startup()
{
  pqServerManagerModel* model = pqApplicationCore::instance()->getServerManagerModel();
  QObject::connect(
    model, &pqServerManagerModel::viewAdded, this, &pqMetropolisRefinementBehavior::viewAdded);
  for (pqView* view : model->findItems<pqView*>())
  {
    this->viewAdded(view);
  }
  QObject::connect(
    model, &pqServerManagerModel::sourceAdded, this, &pqMetropolisRefinementBehavior::sourceAdded);
}

void pqMetropolisRefinementBehavior::sourceAdded(pqPipelineSource* source)
{
  vtkSMProxy* proxy = source ? source->getProxy() : nullptr;
  if (proxy && proxy->GetProperty("PreviewPoints") && proxy->GetProperty("RefinePreview"))
  {
    vtkSMPropertyHelper(proxy, "PreviewPoints").Set(PreviewPoints());
    proxy->UpdateProperty("PreviewPoints");
  }
}

void pqMetropolisRefinementBehavior::shutdown() {}

void pqMetropolisRefinementBehavior::viewAdded(pqView* view)
{
  QObject::connect(view,
    &pqView::endRender,
    this,
    &pqMetropolisRefinementBehavior::rendered,
    Qt::UniqueConnection);
}

void pqMetropolisRefinementBehavior::rendered()
{
  QPointer<pqView> view = qobject_cast<pqView*>(this->sender());
  if (!view)
  {
    return;
  }
  if (Previews(view, false))
  {
    // The full run a moment later: the preview's frame reaches the screen first (the full
    // run blocks the event loop for as long as it takes), and nothing before it updates the
    // sampler again.
    QTimer::singleShot(PreviewDelayMilliseconds,
      view,
      [view]()
      {
        if (view && Previews(view, true))
        {
          view->render();
        }
      });
    return;
  }
  if (Refining(view))
  {
    // The next step once the event loop is idle (pqView::render coalesces requests).
    QTimer::singleShot(0,
      view,
      [view]()
      {
        if (view)
        {
          view->render();
        }
      });
  }
}
