<?xml version="1.0" ?>
<!-- The Metropolis Image display settings, played in the real GUI (run_gui_player.sh): the
     volume (the shell writes it, File > Open, Apply), Filters > Alphabetical > Metropolis
     Point Sampler, Apply. The settings are in the Display section's first group, under
     the colouring; Attenuation A and Use Point Colors show for AttenuatedIlluminant. The
     user picks XRay in the Rendering Model combo: both hide, and the colour legend goes
     (the picture is grey); AttenuatedIlluminant again: they and the legend come back.
     The panel's search box finds the settings; the advanced ones are behind the gear.
     panel_check.py checks the display and the legends after each step. -->
<pqevents>
  <pqevent object="pqClientMainWindow/menubar/menu_View" command="activate" arguments="Python Shell" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/route_volume.py" />
  <pqevent object="pqClientMainWindow/MainControlsToolbar/actionOpenData" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/FileOpenDialog" command="filesSelected" arguments="$PARAVIEW_TEST_ROOT/tornado48.vti" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/menubar/menuFilters/Alphabetical" command="activate" arguments="MetropolisPointSampler" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/panel_check.py" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageAttenuationA" property="visible" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageUseColors" property="visible" arguments="true" />
  <!-- the panel's search box finds the settings by their labels; Maximum Intensity is
       behind the gear -->
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="attenuation" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/SearchLineEdit" command="set_string" arguments="" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageMaximumIntensity" property="visible" arguments="false" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="true" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageMaximumIntensity" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/SearchBox/AdvancedButton" command="set_boolean" arguments="false" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageRenderingModel/ComboBox" command="activated" arguments="XRay" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageAttenuationA" property="visible" arguments="false" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageUseColors" property="visible" arguments="false" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/panel_check.py" />
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageRenderingModel/ComboBox" command="activated" arguments="AttenuatedIlluminant" />
  <pqcheck object="pqClientMainWindow/propertiesDock/propertiesPanel/scrollArea/qt_scrollarea_viewport/scrollAreaWidgetContents/DisplayFrame/ProxyPanel/metropolis_image_settingsRenderingModelAttenuationAUsePointColorsShadeMaximumIntensityInteractivePoints/MetropolisImageProperties/ImageAttenuationA" property="visible" arguments="true" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/runScriptButton" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/pythonShellDock/pythonShell/PythonShellRunScriptDialog" command="filesSelected" arguments="$PARAVIEW_DATA_ROOT/panel_check.py" />
</pqevents>
