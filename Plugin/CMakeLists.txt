paraview_add_plugin(MetropolisSampling
  VERSION "${PROJECT_VERSION}"
  MODULES MetropolisSampling::Filters MetropolisSampling::Representations
  MODULE_FILES
    "${PROJECT_SOURCE_DIR}/Filters/vtk.module"
    "${CMAKE_CURRENT_SOURCE_DIR}/Representations/vtk.module"
  SERVER_MANAGER_XML MetropolisSampling.xml Representations/MetropolisImageRepresentation.xml
  PYTHON_MODULES metropolis_sampling.py
  XML_DOCUMENTATION ON)
