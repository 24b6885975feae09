vtk_module_add_module(MetropolisSampling::Representations
  CLASSES vtkMetropolisImageRepresentation
  SOURCES MetropolisPictureCompositing.cxx MetropolisPictureRefinement.cxx
  PRIVATE_HEADERS MetropolisPictureCompositing.h MetropolisPictureRefinement.h)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  vtk_module_compile_options(MetropolisSampling::Representations PRIVATE -Wall -Wextra)
endif ()
