#include "pqMetropolisRefinementBehavior.h"

#include <pqApplicationCore.h>
#include <pqRepresentation.h>
#include <pqServerManagerModel.h>
#include <pqView.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxy.h>

#include <QPointer>
#include <QTimer>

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
  if (view && Refining(view))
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
