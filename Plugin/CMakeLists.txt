# The GUI's part: the sampler's density follows the Color Map Editor's opacity function
# for its Scalars array, an edit there waiting for Apply (Plugin/GUI).
set(gui_interfaces)
set(gui_sources)
if (PARAVIEW_USE_QT)
  set(CMAKE_AUTOMOC ON)
  paraview_plugin_add_auto_start(
    CLASS_NAME pqMetropolisOpacityBehavior
    STARTUP startup
    SHUTDOWN shutdown
    INTERFACES gui_interfaces
    SOURCES gui_sources)
  # A refining picture is rendered again until its last step.
  paraview_plugin_add_auto_start(
    CLASS_NAME pqMetropolisRefinementBehavior
    STARTUP startup
    SHUTDOWN shutdown
    INTERFACES refinement_interfaces
    SOURCES refinement_sources)
  list(APPEND gui_interfaces ${refinement_interfaces})
  list(APPEND gui_sources ${refinement_sources}
    GUI/pqMetropolisRefinementBehavior.cxx GUI/pqMetropolisRefinementBehavior.h)
  # The Metropolis Image settings at the top of a display's properties.
  paraview_plugin_add_property_widget(
    KIND GROUP_WIDGET
    # The name the XML gives (it lists the labels, for the panel's search box).
    TYPE "metropolis_image_settings Rendering Model Attenuation A Use Point Colors Shade Maximum Intensity Interactive Points"
    CLASS_NAME pqMetropolisImageSettingsWidget
    INTERFACES settings_interfaces
    SOURCES settings_sources)
  list(APPEND gui_interfaces ${settings_interfaces})
  list(APPEND gui_sources ${settings_sources}
    GUI/pqMetropolisOpacityBehavior.cxx GUI/pqMetropolisOpacityBehavior.h
    GUI/pqMetropolisImageSettingsWidget.cxx GUI/pqMetropolisImageSettingsWidget.h)
endif ()

paraview_add_plugin(MetropolisSampling
  VERSION "${PROJECT_VERSION}"
  MODULES MetropolisSampling::Filters MetropolisSampling::Representations
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representations/vtk.module"
  SERVER_MANAGER_XML MetropolisSampling.xml Representations/MetropolisImageRepresentation.xml
  PYTHON_MODULES metropolis_sampling.py
  UI_INTERFACES ${gui_interfaces}
  SOURCES ${gui_sources}
  XML_DOCUMENTATION ON
  # The Metropolis Image representation's page in Help (the filters' pages come from
  # their XML).
  DOCUMENTATION_DIR "${CMAKE_CURRENT_SOURCE_DIR}/GUI/Documentation")
if (PARAVIEW_USE_QT)
  target_include_directories(MetropolisSampling PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/GUI")
  target_link_libraries(MetropolisSampling PRIVATE ParaView::pqApplicationComponents)
endif ()
