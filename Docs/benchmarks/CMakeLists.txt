# Benchmark programs built with the project (run by hand, not by ctest).
add_executable(MetropolisErrorVsTime error_vs_time.cxx)
target_link_libraries(MetropolisErrorVsTime PRIVATE MetropolisSampling::Filters MetropolisCore
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::FiltersGeneral
  VTK::IOXML OpenMP::OpenMP_CXX)
target_compile_definitions(MetropolisErrorVsTime PRIVATE
  METROPOLIS_DEFAULT_CSV="${CMAKE_CURRENT_SOURCE_DIR}/error_vs_time.csv"
  METROPOLIS_DEFAULT_TETRAHEDRA_CSV="${CMAKE_CURRENT_SOURCE_DIR}/error_vs_time_tetrahedra.csv")
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(MetropolisErrorVsTime PRIVATE -Wall -Wextra)
endif ()

# The engine at scale (issue 14): memory per vertex, set-up against a read pass, re-execution,
# the chains against a plain reference loop, streamed 1024^3.
add_executable(MetropolisScale scale.cxx)
target_link_libraries(MetropolisScale PRIVATE MetropolisSampling::Filters MetropolisCore
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel OpenMP::OpenMP_CXX)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(MetropolisScale PRIVATE -Wall -Wextra)
endif ()

# Each SamplingMethod's seconds at equal N on the real volumes, side by side (issue 15).
add_executable(MetropolisMethodTime method_time.cxx)
target_link_libraries(MetropolisMethodTime PRIVATE MetropolisSampling::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel VTK::IOXML)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(MetropolisMethodTime PRIVATE -Wall -Wextra)
endif ()
