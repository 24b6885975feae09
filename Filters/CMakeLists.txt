set(classes
  vtkInformationMetropolisMetaDataKey
  vtkMetropolisPointSampler
  vtkParticleImageAccumulator
  vtkTornadoSource)

# The sampling core: plain C++ (GLM), no VTK types; tests and benchmarks use it directly.
set(core_sources
  Core/AliasTable.cxx
  Core/Avx512.cxx
  Core/ClassifyRows.cxx
  Core/MetropolisRandom.cxx
  Core/RecycledMemory.cxx
  Core/RegularGridDensity.cxx
  Core/TetrahedralMeshDensity.cxx
  Core/TransferFunction.cxx)
set(core_headers
  Core/AliasTable.h
  Core/Avx512.h
  Core/ClassifyRows.h
  Core/CellQuadrature.h
  Core/DensityField.h
  Core/ImagePlane.h
  Core/LargeAllocation.h
  Core/ParticleAccumulator.h
  Core/PointShading.h
  Core/MethodChoice.h
  Core/MetropolisChain.h
  Core/ChainKernel.h
  Core/SamplerPasses.h
  Core/MetropolisSampler.h
  Core/IndependentSampler.h
  Core/EffectiveSampleSize.h
  Core/EmissionAbsorption.h
  Core/MetropolisRandom.h
  Core/RegularGridDensity.h
  Core/ScalarGradient.h
  Core/TetrahedralMeshDensity.h
  Core/Threads.h
  Core/PointShare.h
  Core/BlockSampler.h
  Core/PreviewBlocks.h
  Core/PairBits.h
  Core/RecycledMemory.h
  Core/ReferenceSampler.h
  Core/SamplingTables.h
  Core/BuildSamplingTables.h
  Core/TransferFunction.h)

# The core as its own static library: it links no VTK. The VTK module uses it privately;
# the tests and benchmarks link it directly. Its headers are private to this project.
list(TRANSFORM core_sources PREPEND "${CMAKE_CURRENT_SOURCE_DIR}/")
add_library(MetropolisCore STATIC ${core_sources})
target_include_directories(MetropolisCore PUBLIC "$<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/Core>")
# OpenMP is public: the samplers are templates whose parallel loops compile in the caller.
target_link_libraries(MetropolisCore PUBLIC glm::glm OpenMP::OpenMP_CXX)
set_target_properties(MetropolisCore PROPERTIES POSITION_INDEPENDENT_CODE ON)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  # No contraction into fused multiply-adds: the AVX-512 kernels (TransferFunction.cxx's
  # Evaluate) must give the plain path's doubles, which the baseline x86-64 computes with
  # separate products and sums.
  target_compile_options(MetropolisCore PRIVATE -Wall -Wextra -ffp-contract=off)
endif ()
# The sanitizer tests compile the same sources again with their own flags.
set_property(GLOBAL PROPERTY METROPOLIS_CORE_SOURCES "${core_sources}")

configure_file(MetropolisSamplingVersion.h.in
  "${CMAKE_CURRENT_BINARY_DIR}/MetropolisSamplingVersion.h" @ONLY)

vtk_module_add_module(MetropolisSampling::Filters
  CLASSES ${classes}
  HEADERS "${CMAKE_CURRENT_BINARY_DIR}/MetropolisSamplingVersion.h"
  SOURCES
    MetropolisComputedDensity.cxx
    MetropolisDataSetDensity.cxx
    MetropolisImageGeometry.cxx
    MetropolisPipelineHelpers.cxx
    MetropolisSamplerDistribution.cxx
    MetropolisSamplerLeaves.cxx
    MetropolisSamplerNormals.cxx
    MetropolisSamplerOutput.cxx
    MetropolisSamplerPoints.cxx
    MetropolisSamplerBlocks.cxx
    MetropolisSamplerPreview.cxx
    MetropolisSamplerRun.cxx
    MetropolisSamplerScalars.cxx
    MetropolisSamplerSetUp.cxx
    MetropolisSupportDepth.cxx
    MetropolisSupportMask.cxx
    ParticleImageDepth.cxx
    ParticleImageEmission.cxx
    ParticleImageInputs.cxx
    ParticleImageReduction.cxx
    ParticleImageRun.cxx
    ParticleImageWriter.cxx
  PRIVATE_HEADERS ${core_headers}
    MetropolisComputedDensity.h
    MetropolisDataSetDensity.h
    MetropolisImageGeometry.h
    MetropolisLargeArrays.h
    MetropolisPipelineHelpers.h
    MetropolisSamplerDistribution.h
    MetropolisSamplerExecution.h
    MetropolisSamplerLeaves.h
    MetropolisSamplerNormals.h
    MetropolisSamplerOptions.h
    MetropolisSamplerPreview.h
    MetropolisSamplerOutput.h
    MetropolisSamplerPoints.h
    MetropolisSamplerRun.h
    MetropolisSamplerScalars.h
    MetropolisSamplerSetUp.h
    MetropolisSupportDepth.h
    MetropolisSupportMask.h
    ParticleImageDepth.h
    ParticleImageEmission.h
    ParticleImageInputs.h
    ParticleImageReduction.h
    ParticleImageRun.h
    ParticleImageWriter.h)
vtk_module_link(MetropolisSampling::Filters PRIVATE MetropolisCore)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  vtk_module_compile_options(MetropolisSampling::Filters PRIVATE -Wall -Wextra)
endif ()
