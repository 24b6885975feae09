# The benchmark programs (METROPOLIS_BUILD_BENCHMARKS); Testing/CMakeLists.txt runs each at
# smoke size.

# Error against time, per rendering model, against the exact limits (the test oracle
# Testing/Reference/RayIntegration.h).
add_executable(MetropolisErrorVsTime error_vs_time.cxx)
target_include_directories(MetropolisErrorVsTime PRIVATE "${PROJECT_SOURCE_DIR}/Testing/Reference")
target_link_libraries(MetropolisErrorVsTime PRIVATE MetropolisSampling::Filters MetropolisCore
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersGeneral
  VTK::IOXML OpenMP::OpenMP_CXX MetropolisWarnings)
target_compile_definitions(MetropolisErrorVsTime PRIVATE
  METROPOLIS_DEFAULT_CSV="${CMAKE_CURRENT_SOURCE_DIR}/error_vs_time.csv"
  METROPOLIS_DEFAULT_TETRAHEDRA_CSV="${CMAKE_CURRENT_SOURCE_DIR}/error_vs_time_tetrahedra.csv")

# The engine at scale: memory per vertex, set-up against a read pass, re-execution, the
# chains against a plain reference loop, streamed 1024^3.
add_executable(MetropolisScale scale.cxx)
target_link_libraries(MetropolisScale PRIVATE MetropolisSampling::Filters MetropolisCore
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel OpenMP::OpenMP_CXX
  MetropolisWarnings)

# Each SamplingMethod's seconds at equal N on the real volumes, side by side.
add_executable(MetropolisMethodTime method_time.cxx)
target_link_libraries(MetropolisMethodTime PRIVATE MetropolisSampling::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML MetropolisWarnings)

# What GenerateNormals costs: seconds and peak memory with and without, image and tetrahedra.
add_executable(MetropolisNormalsCost normals_cost.cxx)
target_link_libraries(MetropolisNormalsCost PRIVATE MetropolisSampling::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersGeneral
  MetropolisWarnings)

# The default draws (Automatic) against the plain Metropolis loop of Docs/PERFORMANCE.md,
# side by side in one process (issue 28).
add_executable(MetropolisDefaultDraws default_draws.cxx)
target_link_libraries(MetropolisDefaultDraws PRIVATE MetropolisSampling::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML OpenMP::OpenMP_CXX
  MetropolisWarnings)

# A re-execution after an edit of the transfer function: time, fresh pages (issue 28).
add_executable(MetropolisTransferFunctionEdit transfer_function_edit.cxx)
target_link_libraries(MetropolisTransferFunctionEdit PRIVATE MetropolisSampling::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML MetropolisWarnings)

# The preview of a large volume before its set-up, against the full first execution (issue 28).
add_executable(MetropolisPreview preview.cxx)
target_link_libraries(MetropolisPreview PRIVATE MetropolisSampling::Filters MetropolisCore
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel OpenMP::OpenMP_CXX
  MetropolisWarnings)

# What bounds a large volume's set-up here: fresh pages (4 KiB, huge, after the host took
# them back) and the transfer function's pass, node by node against the prepared lookup.
add_executable(MetropolisFirstTouch first_touch.cxx)
target_link_libraries(MetropolisFirstTouch PRIVATE MetropolisSampling::Filters MetropolisCore
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel OpenMP::OpenMP_CXX
  MetropolisWarnings)
