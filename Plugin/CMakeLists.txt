paraview_add_plugin(MetropolisSampling
  VERSION "${PROJECT_VERSION}"
  MODULES MetropolisSampling::Filters
  MODULE_FILES "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
  SERVER_MANAGER_XML MetropolisSampling.xml
  PYTHON_MODULES metropolis_sampling.py
  XML_DOCUMENTATION ON)
