// The Metropolis Image settings at the top of a display's properties (Properties panel,
// Display section), right under the colouring: the rendering model is the first thing a
// user of the representation looks for. ParaView places the properties of groups that
// share a label next to each other, in the order of the first; this group shares the
// label of the display's first group ("Coloring") and draws its own header, "Metropolis
// Image", with the standard widget of each of its properties (their decorators, such as
// Attenuation A shown only for AttenuatedIlluminant, and the advanced ones behind the
// gear). PropertyGroup panel_widget="metropolis_image_settings ..."
// (Plugin/Representations/MetropolisImageRepresentation.xml).
#ifndef pqMetropolisImageSettingsWidget_h
#define pqMetropolisImageSettingsWidget_h

#include <pqPropertyWidget.h>

class pqProxyWidget;
class vtkSMPropertyGroup;
class vtkSMProxy;

class pqMetropolisImageSettingsWidget : public pqPropertyWidget
{
  Q_OBJECT
  typedef pqPropertyWidget Superclass;

public:
  pqMetropolisImageSettingsWidget(
    vtkSMProxy* proxy, vtkSMPropertyGroup* group, QWidget* parent = nullptr);
  ~pqMetropolisImageSettingsWidget() override;

  void apply() override;
  void reset() override;
  void updateWidget(bool showing_advanced_properties) override;
  bool isSingleRowItem() const override { return false; }

private:
  pqProxyWidget* Properties;
};

#endif
