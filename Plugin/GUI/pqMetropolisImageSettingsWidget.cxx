#include "pqMetropolisImageSettingsWidget.h"

#include <pqPropertiesPanel.h>
#include <pqProxyWidget.h>
#include <vtkSMPropertyGroup.h>
#include <vtkSMProxy.h>

#include <QStringList>
#include <QVBoxLayout>

pqMetropolisImageSettingsWidget::pqMetropolisImageSettingsWidget(
  vtkSMProxy* proxy, vtkSMPropertyGroup* group, QWidget* parent)
  : Superclass(proxy, parent)
{
  // No "Coloring" header: the group's label only places it (see the header file).
  this->setShowLabel(false);
  QStringList names;
  for (unsigned int i = 0; i < group->GetNumberOfProperties(); ++i)
  {
    if (const char* name = proxy->GetPropertyName(group->GetProperty(i)))
    {
      names << name;
    }
  }
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->setSpacing(0);
  layout->addWidget(pqProxyWidget::newGroupLabelWidget(tr("Metropolis Image"), this));
  // The properties' own widgets, laid out as the panel lays them out; chosen by name, so
  // they are shown as single properties, not again as this group.
  this->Properties = new pqProxyWidget(proxy, names, /*showHeadersFooters=*/false, this);
  this->Properties->setObjectName("MetropolisImageProperties");
  this->Properties->layout()->setContentsMargins(0, 0, 0, 0);
  this->Properties->setApplyChangesImmediately(false);
  layout->addWidget(this->Properties);
  this->connect(this->Properties, SIGNAL(changeAvailable()), SIGNAL(changeAvailable()));
  this->connect(this->Properties, SIGNAL(changeFinished()), SIGNAL(changeFinished()));
  this->Properties->filterWidgets(false);
}

pqMetropolisImageSettingsWidget::~pqMetropolisImageSettingsWidget() = default;

void pqMetropolisImageSettingsWidget::apply()
{
  this->Properties->apply();
  this->Superclass::apply();
}

void pqMetropolisImageSettingsWidget::reset()
{
  this->Properties->reset();
  this->Superclass::reset();
}

void pqMetropolisImageSettingsWidget::updateWidget(bool showing_advanced_properties)
{
  this->Properties->filterWidgets(showing_advanced_properties);
  this->Superclass::updateWidget(showing_advanced_properties);
}
