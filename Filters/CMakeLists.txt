set(classes
  vtkInformationMetropolisMetaDataKey
  vtkMetropolisPointSampler
  vtkParticleImageAccumulator
  vtkTornadoSource)

# The sampling core: plain C++ (GLM), no VTK types; tests and benchmarks use it directly.
set(core_sources
  Core/AliasTable.cxx
  Core/MetropolisRandom.cxx
  Core/RegularGridDensity.cxx
  Core/TetrahedralMeshDensity.cxx
  Core/TransferFunction.cxx)
set(core_headers
  Core/AliasTable.h
  Core/CellQuadrature.h
  Core/DensityField.h
  Core/ImagePlane.h
  Core/LargeAllocation.h
  Core/ParticleAccumulator.h
  Core/RayIntegration.h
  Core/MetropolisChain.h
  Core/ChainKernel.h
  Core/SamplerPasses.h
  Core/MetropolisSampler.h
  Core/IndependentSampler.h
  Core/EffectiveSampleSize.h
  Core/MetropolisRandom.h
  Core/RegularGridDensity.h
  Core/TetrahedralMeshDensity.h
  Core/Threads.h
  Core/PointShare.h
  Core/SamplingTables.h
  Core/TransferFunction.h)

vtk_module_add_module(MetropolisSampling::Filters
  CLASSES ${classes}
  SOURCES ${core_sources}
    MetropolisDataSetDensity.cxx
    MetropolisImageGeometry.cxx
    MetropolisSupportDepth.cxx
  NOWRAP_HEADERS ${core_headers}
    MetropolisDataSetDensity.h
    MetropolisImageGeometry.h
    MetropolisLargeArrays.h
    MetropolisSupportDepth.h)
vtk_module_link(MetropolisSampling::Filters PUBLIC glm::glm PRIVATE OpenMP::OpenMP_CXX)
vtk_module_include(MetropolisSampling::Filters PUBLIC
  "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core>")
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  vtk_module_compile_options(MetropolisSampling::Filters PRIVATE -Wall -Wextra)
endif ()
