paraview_add_plugin(MetropolisSampling
  VERSION "${PROJECT_VERSION}"
  MODULES MetropolisSampling::Filters
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML MetropolisSampling.xml
  XML_DOCUMENTATION ON)
