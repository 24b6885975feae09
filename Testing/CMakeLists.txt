# The tests, in tiers by what they need (as ParaView's plugin examples do): the C++ unit
# tests GoogleTest; the Python tests ParaView's Python, pvpython and pvbatch; the rendering
# ones an X server (xvfb-run); the GUI ones ParaView's client; the MPI ones mpirun and
# pvserver; the packages' readelf and dpkg; the benchmarks' smoke tests
# METROPOLIS_BUILD_BENCHMARKS. What a tier misses turns it off with a status line, never
# the configure. With everything installed (CI) every tier is on.

# metropolis_find_tool(<var> <program>): find_program, and the status line of a tier
# that needs it when it is not found.
macro (metropolis_find_tool var program)
  find_program(${var} ${program})
  set(_metropolis_missing_${var} "${program} not found")
endmacro ()

# metropolis_test_tier(<flag> <label> <var>...): <flag> is ON when every <var> is true (a
# tool or package found, a condition met), otherwise OFF, with a status line naming the
# first one missing.
function (metropolis_test_tier flag label)
  foreach (need IN LISTS ARGN)
    if (NOT ${need})
      message(STATUS "MetropolisSampling: ${label} tests off: ${_metropolis_missing_${need}}")
      set(${flag} OFF PARENT_SCOPE)
      return ()
    endif ()
  endforeach ()
  set(${flag} ON PARENT_SCOPE)
endfunction ()

find_package(GTest)
set(_metropolis_missing_GTest_FOUND "GoogleTest not found (libgtest-dev)")
set(_metropolis_missing_PARAVIEW_USE_PYTHON "ParaView's Python not found (PARAVIEW_USE_PYTHON)")
set(paraview_client OFF)
if (TARGET ParaView::paraview)
  set(paraview_client ON)
endif ()
set(_metropolis_missing_paraview_client "ParaView's client not found (ParaView::paraview)")
set(system_prefix OFF)
if (CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(system_prefix ON)
endif ()
set(_metropolis_missing_system_prefix "the install prefix is not /usr")
set(_metropolis_missing_METROPOLIS_BUILD_BENCHMARKS "METROPOLIS_BUILD_BENCHMARKS is OFF")
metropolis_find_tool(PVPYTHON pvpython)
metropolis_find_tool(PVBATCH pvbatch)
metropolis_find_tool(PVSERVER pvserver)
metropolis_find_tool(PARAVIEW_GUI paraview)
metropolis_find_tool(XVFB_RUN xvfb-run)
metropolis_find_tool(MPIRUN mpirun)
metropolis_find_tool(PYTHON3 python3)
metropolis_find_tool(READELF readelf)
metropolis_find_tool(DPKG dpkg)

set(python PARAVIEW_USE_PYTHON PVPYTHON)
metropolis_test_tier(unit_tests "C++ unit" GTest_FOUND)
metropolis_test_tier(python_tests "Python" ${python} PVBATCH)
metropolis_test_tier(render_tests "Rendering (Xvfb)" ${python} XVFB_RUN)
metropolis_test_tier(gui_tests "GUI" paraview_client PARAVIEW_GUI XVFB_RUN)
metropolis_test_tier(mpi_tests "MPI" ${python} PVBATCH MPIRUN PVSERVER)
metropolis_test_tier(install_tests "Installed package" ${python} READELF)
metropolis_test_tier(deb_tests "Debian package"
  system_prefix ${python} paraview_client PARAVIEW_GUI XVFB_RUN DPKG)
metropolis_test_tier(benchmark_tests "Benchmark smoke" METROPOLIS_BUILD_BENCHMARKS)
if (benchmark_tests)
  metropolis_test_tier(benchmark_python_tests "Benchmark smoke (pvpython)" ${python})
  metropolis_test_tier(benchmark_plot_tests "Benchmark plots" ${python} XVFB_RUN PYTHON3)
endif ()

set(plugin_file "$<TARGET_FILE:MetropolisSampling>")
set(plugin_subdir "${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}")

# The C++ pipeline route (no test framework).
add_executable(MetropolisPipeline Cxx/MetropolisPipeline.cxx)
target_link_libraries(MetropolisPipeline PRIVATE MetropolisSampling::Filters VTK::IOXML VTK::IOImage
  VTK::ImagingCore VTK::FiltersCore)
add_test(NAME MetropolisPipeline
  COMMAND MetropolisPipeline "${CMAKE_CURRENT_BINARY_DIR}/pipeline.vtp" 100000 64)

if (unit_tests)
  add_library(SamplerTestData STATIC Cxx/SamplerTestData.cxx)
  target_link_libraries(SamplerTestData PUBLIC MetropolisSampling::Filters MetropolisCore
    VTK::CommonDataModel)

  function (metropolis_gtest name)
    add_executable(${name} Cxx/${name}.cxx)
    target_link_libraries(${name} PRIVATE SamplerTestData GTest::gtest_main MetropolisWarnings
      ${ARGN})
    add_test(NAME ${name} COMMAND ${name})
    set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
  endfunction ()

  metropolis_gtest(TestCore)
  # The draws' plain path (their numbers one at a time, without AVX-512), on any processor.
  add_test(NAME TestCorePlain COMMAND TestCore)
  set_tests_properties(TestCorePlain PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2;METROPOLIS_NO_AVX512=1")
  metropolis_gtest(TestRandomAndTables)
  # The same numbers without AVX-512 (SplitMixUniforms' plain path, on any processor).
  add_test(NAME TestRandomAndTablesPlain COMMAND TestRandomAndTables --gtest_filter=Random.*)
  set_tests_properties(TestRandomAndTablesPlain PROPERTIES ENVIRONMENT
    "OMP_NUM_THREADS=2;METROPOLIS_NO_AVX512=1")
  metropolis_gtest(TestRecycledMemory)
  metropolis_gtest(TestTransferFunction)
  # The same doubles without AVX-512 (Evaluate's and ClassifyRow's plain paths).
  add_test(NAME TestTransferFunctionPlain COMMAND TestTransferFunction)
  set_tests_properties(TestTransferFunctionPlain PROPERTIES ENVIRONMENT
    "OMP_NUM_THREADS=2;METROPOLIS_NO_AVX512=1")
  metropolis_gtest(TestReference)
  metropolis_gtest(TestEmissionAbsorption)
  metropolis_gtest(TestSampler VTK::RenderingCore)
  metropolis_gtest(TestSamplerSetUp VTK::RenderingCore)
  metropolis_gtest(TestSamplerOutput VTK::RenderingCore)
  metropolis_gtest(TestSamplerNormals VTK::RenderingCore)
  metropolis_gtest(TestAccumulatorCore)
  metropolis_gtest(TestAccumulator VTK::RenderingCore VTK::FiltersCore)
  metropolis_gtest(TestEmissionAbsorptionPipeline VTK::RenderingCore)
  metropolis_gtest(TestObliqueImages VTK::RenderingCore)
  metropolis_gtest(TestPointAttributes VTK::RenderingCore)
  target_include_directories(TestEmissionAbsorptionPipeline
    PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Reference")
  metropolis_gtest(TestExtremes)
  metropolis_gtest(TestSweep)
  metropolis_gtest(TestPreview VTK::RenderingCore)
  metropolis_gtest(TestBlockDraws)
  metropolis_gtest(TestComputedDensity VTK::ImagingCore VTK::IOXML)
  metropolis_gtest(TestSupportMask)
  metropolis_gtest(TestStreaming VTK::RenderingCore)
  metropolis_gtest(TestRayIntegration)
  # The test oracle (deterministic ray integration, its quadrature), not part of the product.
  target_include_directories(TestRayIntegration PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Reference")
  target_include_directories(TestAccumulator PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}/Reference")
  metropolis_gtest(TestComposite VTK::ImagingCore VTK::FiltersGeneral VTK::RenderingCore)
  metropolis_gtest(TestAccumulatorPower VTK::RenderingCore)
  metropolis_gtest(TestPower)
  include(DataObjectTypes.cmake)

  # The plain-C++ core again, compiled into the tests under AddressSanitizer and
  # UndefinedBehaviorSanitizer (any finding stops the test).
  set(core_dir "${PROJECT_SOURCE_DIR}/Filters/Core")
  get_property(sanitized_core_sources GLOBAL PROPERTY METROPOLIS_CORE_SOURCES)
  foreach (name IN ITEMS TestCore TestRandomAndTables TestRecycledMemory TestTransferFunction
      TestAccumulatorCore)
    add_executable(${name}Sanitized Cxx/${name}.cxx ${sanitized_core_sources})
    target_include_directories(${name}Sanitized PRIVATE "${PROJECT_SOURCE_DIR}/Filters" "${core_dir}")
    target_compile_options(${name}Sanitized PRIVATE -O1 -g -fno-omit-frame-pointer
      -fsanitize=address,undefined -fno-sanitize-recover=all -ffp-contract=off)
    target_link_options(${name}Sanitized PRIVATE -fsanitize=address,undefined)
    target_link_libraries(${name}Sanitized PRIVATE GTest::gtest_main glm::glm OpenMP::OpenMP_CXX
      VTK::CommonDataModel)
    add_test(NAME ${name}Sanitized COMMAND ${name}Sanitized)
    # Leak checks off: VTK's and OpenMP's process-lifetime singletons are not ours.
    set_tests_properties(${name}Sanitized PROPERTIES ENVIRONMENT
      "OMP_NUM_THREADS=2;ASAN_OPTIONS=detect_leaks=0:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
  endforeach ()
endif ()

# pvpython and pvbatch with the plugin.
if (python_tests)
  # Under Xvfb: the test renders a view (the output's memory between executions).
  add_test(NAME PvpythonSampler
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_sampler.py" "${plugin_file}")
  add_test(NAME PvbatchSampler
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVBATCH} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_sampler.py" "${plugin_file}")
  add_test(NAME DocsExample
    COMMAND ${PVPYTHON} --force-offscreen-rendering "${PROJECT_SOURCE_DIR}/Docs/examples/default_scene.py"
      --plugin "${plugin_file}" --dimension 64 --points 200000
      --output "${CMAKE_CURRENT_BINARY_DIR}/docs-example")
  # The user guide's composite, Exodus, AMR and time-series examples, with the figures it quotes.
  add_test(NAME DocsCompositeExamples
    COMMAND ${PVPYTHON} --force-offscreen-rendering
      "${PROJECT_SOURCE_DIR}/Docs/examples/composite_examples.py" --plugin "${plugin_file}")
  set_tests_properties(PvpythonSampler PvbatchSampler DocsExample DocsCompositeExamples PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2")
  add_test(NAME PvpythonAccumulator
    COMMAND ${PVPYTHON} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_accumulator.py" "${plugin_file}")
  add_test(NAME PvbatchAccumulator
    COMMAND ${PVBATCH} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_accumulator.py" "${plugin_file}")
  set_tests_properties(PvpythonAccumulator PvbatchAccumulator PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2")

  add_test(NAME PvpythonTraceState
    COMMAND ${PVPYTHON} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_trace_state.py" "${plugin_file}")
  set_tests_properties(PvpythonTraceState PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")

  add_test(NAME PvpythonAccuracyKnob
    COMMAND ${PVPYTHON} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_accuracy.py" "${plugin_file}")
  set_tests_properties(PvpythonAccuracyKnob PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")

  # Composite, AMR, Exodus (through ParaView's own reader) and time-series inputs through
  # both filters in pvpython and pvbatch.
  foreach (runner IN ITEMS PVPYTHON PVBATCH)
    string(TOLOWER "${runner}" label)
    add_test(NAME Composite_${label}
      COMMAND ${${runner}} --force-offscreen-rendering
        "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_composite.py" "${plugin_file}")
    set_tests_properties(Composite_${label} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  endforeach ()
endif ()

if (gui_tests)
  # The real application: the ParaView GUI under Xvfb runs Testing/GUI/test_gui.py and
  # leaves its screenshots in the build folder (gui/).
  add_test(NAME GuiApplication
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/GUI/run_gui_test.sh" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/gui")
  # It and BenchmarkVolumeMappers start an X server with `xvfb-run -a`, which races when two
  # start at once (both pick the same free display and one fails): never run them together.
  # Each also starts its search at a display number of its own (-n), for runs outside this
  # ctest.
  set_tests_properties(GuiApplication PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300
    RESOURCE_LOCK xvfb)
  # The route a user clicks, from an opened volume to a picture that follows the camera
  # (4 clicks), played in the real GUI: the picture against the accumulator's numbers before
  # and after a drag rotates the view, the sampler run once.
  add_test(NAME GuiRoute
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/GUI/run_gui_player.sh" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/gui-route" ROUTE route.xml)
  set_tests_properties(GuiRoute PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300
    RESOURCE_LOCK xvfb)
  # The link to the Color Map Editor across a state file, in two real GUIs: saved by one,
  # loaded by a fresh one, where an opacity edit enables Apply and Apply re-samples once.
  add_test(NAME GuiStateOpacityLink
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/GUI/run_gui_player.sh" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/gui-state" STATE state_save.xml state_load.xml)
  set_tests_properties(GuiStateOpacityLink PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 400
    RESOURCE_LOCK xvfb)
  # The Metropolis Image display settings in the real GUI: under the colouring in the
  # Display section, Attenuation A and Use Point Colors shown for the models that use them,
  # and no colour legend over a grey X-ray picture.
  add_test(NAME GuiDisplayPanel
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/GUI/run_gui_player.sh" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/gui-panel" PANEL panel.xml)
  set_tests_properties(GuiDisplayPanel PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300
    RESOURCE_LOCK xvfb)
  # The preview of a large volume (36M vertices): the first picture a preview, then the full
  # run asked for by the GUI's behaviour and drawn with no click; both pictures against the
  # sampler's numbers.
  add_test(NAME GuiPreview
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/GUI/run_gui_player.sh" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/gui-preview" PREVIEW preview.xml)
  set_tests_properties(GuiPreview PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300
    RESOURCE_LOCK xvfb)
endif ()

if (render_tests)
  # The Metropolis Image representation in a render view, under Xvfb: the picture against
  # the accumulator's image for each camera, nothing upstream re-executed.
  add_test(NAME PvpythonImageRepresentation
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_image_representation.py" "${plugin_file}")
  set_tests_properties(PvpythonImageRepresentation PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2"
    RESOURCE_LOCK xvfb)
  # The picture composited with opaque geometry by depth: a slab in the cloud and a plane
  # behind it, every model, parallel and perspective, against the occluded accumulator image.
  add_test(NAME PvpythonPictureDepth
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_picture_depth.py" "${plugin_file}")
  set_tests_properties(PvpythonPictureDepth PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2"
    RESOURCE_LOCK xvfb TIMEOUT 300)
  # Two render views, the points as Metropolis Image in both, a Box and a Plane shown and
  # hidden, screenshots: exit status 0. And the same ended by sys.exit with the views alive,
  # ParaView 5.11's own crash at exit (with or without the plugin; WILL_FAIL documents it).
  add_test(NAME PvpythonTwoViews
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_two_views.py" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/two-views")
  add_test(NAME PvpythonTwoViewsSysExitUpstream
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_two_views.py" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/two-views-sys-exit" --exit sys-exit --no-plugin)
  # The workaround: importing metropolis_sampling installs an exit hook that deletes the
  # views while Python ends, so the same script ended by sys.exit exits 0.
  add_test(NAME PvpythonTwoViewsSysExit
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_two_views.py" "${plugin_file}"
      "${CMAKE_CURRENT_BINARY_DIR}/two-views-hook" --exit sys-exit --import-module)
  set_tests_properties(PvpythonTwoViews PvpythonTwoViewsSysExit PvpythonTwoViewsSysExitUpstream PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 120 RESOURCE_LOCK xvfb)
  set_tests_properties(PvpythonTwoViewsSysExitUpstream PROPERTIES WILL_FAIL TRUE)
  # VTK's volume mappers in the accumulator's window against closed forms (no plugin), and
  # the EmissionAbsorption picture against them within a derived bound.
  add_test(NAME PvpythonVolumeMapperReference
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_volume_mapper_reference.py")
  add_test(NAME PvpythonEmissionAbsorptionMappers
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_emission_absorption_mappers.py" "${plugin_file}")
  set_tests_properties(PvpythonVolumeMapperReference PvpythonEmissionAbsorptionMappers PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 120 RESOURCE_LOCK xvfb)
endif ()

if (install_tests)
  # The installed package as other projects use it (Docs/examples/cxx, installed_plugin.py),
  # from a scratch prefix.
  add_test(NAME InstalledPackage
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Install/run_install_test.sh" "${PROJECT_BINARY_DIR}"
      "${PROJECT_SOURCE_DIR}" "${PROJECT_VERSION}" "${plugin_subdir}")
  set_tests_properties(InstalledPackage PROPERTIES TIMEOUT 600)
endif ()

if (deb_tests)
  # The Debian package, installed, checked in the GUI and removed.
  add_test(NAME DebianPackage
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Install/run_deb_test.sh" "${PROJECT_BINARY_DIR}"
      "${PROJECT_SOURCE_DIR}" "${PROJECT_VERSION}" "${plugin_subdir}")
  # Installed, the plugin auto-loads into every ParaView process: nothing else runs then.
  set_tests_properties(DebianPackage PROPERTIES RUN_SERIAL TRUE TIMEOUT 600)
endif ()

if (mpi_tests)
  # MPI: the serial reference, then 2 ranks under mpirun against it.
  add_test(NAME MpiReference
    COMMAND ${PVBATCH} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi.py"
      "${plugin_file}" reference "${CMAKE_CURRENT_BINARY_DIR}/mpi_reference.npz")
  add_test(NAME MpiTwoRanks
    COMMAND ${MPIRUN} --allow-run-as-root --oversubscribe -np 2
      ${PVBATCH} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi.py"
      "${plugin_file}" compare "${CMAKE_CURRENT_BINARY_DIR}/mpi_reference.npz")
  set_tests_properties(MpiReference PROPERTIES FIXTURES_SETUP mpi_reference
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  set_tests_properties(MpiTwoRanks PROPERTIES FIXTURES_REQUIRED mpi_reference
    ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
  add_test(NAME MpiPvserverClient
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_pvserver_test.sh" ${MPIRUN} ${PVSERVER} ${PVPYTHON}
      "${plugin_file}" "${CMAKE_CURRENT_BINARY_DIR}/mpi_reference.npz"
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi.py")
  set_tests_properties(MpiPvserverClient PROPERTIES FIXTURES_REQUIRED mpi_reference
    ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
  # MPI, EmissionAbsorption: two ranks' bricks composited front to back, against serial.
  add_test(NAME MpiEmissionReference
    COMMAND ${PVBATCH} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi_emission.py"
      "${plugin_file}" reference "${CMAKE_CURRENT_BINARY_DIR}/mpi_emission.npz")
  add_test(NAME MpiEmissionTwoRanks
    COMMAND ${MPIRUN} --allow-run-as-root --oversubscribe -np 2
      ${PVBATCH} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi_emission.py"
      "${plugin_file}" compare "${CMAKE_CURRENT_BINARY_DIR}/mpi_emission.npz")
  set_tests_properties(MpiEmissionReference PROPERTIES FIXTURES_SETUP mpi_emission
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  set_tests_properties(MpiEmissionTwoRanks PROPERTIES FIXTURES_REQUIRED mpi_emission
    ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
  # MPI with a composite input: ranks hold pieces of the leaves, the share is global.
  add_test(NAME MpiCompositeReference
    COMMAND ${PVBATCH} --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi_composite.py"
      "${plugin_file}" reference "${CMAKE_CURRENT_BINARY_DIR}/mpi_composite_reference.npz")
  add_test(NAME MpiCompositeTwoRanks
    COMMAND ${MPIRUN} --allow-run-as-root --oversubscribe -np 2
      ${PVBATCH} --symmetric --force-offscreen-rendering "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_mpi_composite.py"
      "${plugin_file}" compare "${CMAKE_CURRENT_BINARY_DIR}/mpi_composite_reference.npz")
  set_tests_properties(MpiCompositeReference PROPERTIES FIXTURES_SETUP mpi_composite_reference
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  set_tests_properties(MpiCompositeTwoRanks PROPERTIES FIXTURES_REQUIRED mpi_composite_reference
    ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300)
endif ()

if (mpi_tests AND render_tests)
  # The picture in the other sessions users meet, each against the accumulator's image of
  # the same points with the same occluding slab (test_picture_depth.py): pvbatch under
  # mpirun (2 ranks, SaveScreenshot), and a pvpython client of a pvserver of 1, 2 or 4 ranks
  # with the client rendering (RemoteRenderThreshold high: the points delivered to it, z_max
  # from the points) or the server rendering (threshold 0: the ranks reduce the depth
  # buffer and the pixels' sums, IceT composites). Without the representation's empty
  # placeholder the client aborts ("Wrong tag but don't know how to handle it... 23490");
  # drawn as an overlay, 2 remote ranks showed the background only.
  # Under a watchdog (run_watchdog.sh): a rare pvbatch deadlock at a frame's first IceT
  # compositing is shown with its stacks and run once more; a second hang fails.
  add_test(NAME PvbatchPictureDepth
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_watchdog.sh" 150
      "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh" ${MPIRUN} --allow-run-as-root
      --oversubscribe -np 2 ${PVBATCH} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_picture_depth.py"
      "${plugin_file}")
  set_tests_properties(PvbatchPictureDepth PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1"
    TIMEOUT 480 RESOURCE_LOCK xvfb)
  # Port 1's computed Density (a volume drawn by blocks stores no rho) as a ParaView user
  # meets it: data information, fetched, filtered, saved, shown as a Slice and a Volume
  # (pixel for pixel the stored floats' pictures), builtin and as a 1-rank server's client.
  add_test(NAME PvpythonComputedDensity
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_computed_density.py" "${plugin_file}")
  set_tests_properties(PvpythonComputedDensity PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2"
    TIMEOUT 300 RESOURCE_LOCK xvfb)
  foreach (mode IN ITEMS client remote)
    add_test(NAME PvserverComputedDensity_${mode}
      COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_client_modes.sh" ${MPIRUN} ${PVSERVER}
        ${PVPYTHON} 1 "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_computed_density.py"
        "${plugin_file}" --connect @PORT@ --render ${mode})
    set_tests_properties(PvserverComputedDensity_${mode} PROPERTIES
      ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 300 RESOURCE_LOCK xvfb)
  endforeach ()
  foreach (ranks IN ITEMS 1 2 4)
    foreach (mode IN ITEMS client remote)
      if (ranks EQUAL 4 AND mode STREQUAL "client")
        continue () # the client renders alone: as with 2 ranks
      endif ()
      set(scope "")
      if (NOT ranks EQUAL 1)
        set(scope --models XRay,AttenuatedIlluminant,EmissionAbsorption --projections parallel)
      endif ()
      add_test(NAME PvserverPictureDepth_${mode}_${ranks}
        COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_client_modes.sh" ${MPIRUN} ${PVSERVER}
          ${PVPYTHON} ${ranks} "${CMAKE_CURRENT_SOURCE_DIR}/Python/test_picture_depth.py"
          "${plugin_file}" --connect @PORT@ --render ${mode} ${scope})
      set_tests_properties(PvserverPictureDepth_${mode}_${ranks} PROPERTIES
        ENVIRONMENT "OMP_NUM_THREADS=1" TIMEOUT 400 RESOURCE_LOCK xvfb)
    endforeach ()
  endforeach ()
endif ()

# The benchmarks run from a clean build with their documented commands (tiny sizes here:
# not how fast, but that every configuration runs and its results have their basic shape;
# each program checks itself and exits non-zero otherwise, at any size: see its header).
if (benchmark_tests)
  set(bench "${PROJECT_SOURCE_DIR}/Testing/Benchmarks")
  set(smoke "${CMAKE_CURRENT_BINARY_DIR}/benchmark-smoke")
  file(MAKE_DIRECTORY "${smoke}")
  # Error vs time: N spans a factor 16 in steps of 4 (the 1/sqrt(N) law: the error halves
  # per step) with 6 seeds per N (the noise of the error, measured from their spread, sets
  # each bound); at 40000 points the least massive counted pixel expects 19 (image) / 28
  # (tetrahedra) points, so the law holds from the first N. Tetrahedra: 20^3 (231 counted
  # pixels instead of 80 at 12^3: a 1.7x smaller noise) and the default reference, whose
  # change to coarser settings (2.5e-6) must be 10x below every reported error.
  add_test(NAME BenchmarkErrorVsTime
    COMMAND MetropolisErrorVsTime --dimension 24 --points 40000,160000,640000 --seeds 6
      --csv "${smoke}/error.csv")
  add_test(NAME BenchmarkErrorVsTimeTetrahedra
    COMMAND MetropolisErrorVsTime --mesh tetrahedra --dimension 20 --points 40000,160000,640000
      --seeds 6 --csv "${smoke}/error_tetrahedra.csv")
  set_tests_properties(BenchmarkErrorVsTime BenchmarkErrorVsTimeTetrahedra PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300 FIXTURES_SETUP benchmark_csvs)
  # The scale benchmark at smoke size: it fails when a run returns the wrong number of
  # points, a chain knob (Seed, NumberOfPoints) rebuilds the set-up, or the streamed image
  # misses points.
  add_test(NAME BenchmarkScale
    COMMAND MetropolisScale --dimensions 24,40 --points 20000 --threads 1,2 --stream 60000:3)
  set_tests_properties(BenchmarkScale PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # Each SamplingMethod's seconds side by side (the real volumes with --data in
  # Docs/PERFORMANCE.md), pre- and post-classified.
  add_test(NAME BenchmarkMethodTime
    COMMAND MetropolisMethodTime --volumes tornado --tornado-dimension 32 --points 20000
      --rounds 2 --methods Metropolis,Independent,Automatic)
  add_test(NAME BenchmarkMethodTimePost
    COMMAND MetropolisMethodTime --volumes tornado --tornado-dimension 32 --points 20000
      --rounds 2 --methods Metropolis,Independent --post)
  set_tests_properties(BenchmarkMethodTime BenchmarkMethodTimePost PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # The default draws beside the plain loop of Docs/PERFORMANCE.md (smoke size).
  add_test(NAME BenchmarkDefaultDraws
    COMMAND MetropolisDefaultDraws --dimension 32 --points 20000 --threads 1,2 --rounds 2)
  set_tests_properties(BenchmarkDefaultDraws PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # A re-execution after a transfer-function edit (smoke size; --hold-field 1 as well).
  add_test(NAME BenchmarkTransferFunctionEdit
    COMMAND MetropolisTransferFunctionEdit --dimension 32 --points 20000 --rounds 2)
  add_test(NAME BenchmarkTransferFunctionEditHeld
    COMMAND MetropolisTransferFunctionEdit --dimension 32 --points 20000 --rounds 2 --hold-field 1)
  set_tests_properties(BenchmarkTransferFunctionEdit BenchmarkTransferFunctionEditHeld PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # The preview beside the full first execution (smoke size: fails when the first execution
  # is not a preview or the refined one is not the full run).
  add_test(NAME BenchmarkPreview
    COMMAND MetropolisPreview --dimension 40 --points 50000 --preview 10000 --rounds 1)
  set_tests_properties(BenchmarkPreview PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # The fresh-page floor and the transfer function's pass (smoke size: fails when the
  # prepared lookup's floats are not the node-by-node formula's).
  add_test(NAME BenchmarkFirstTouch
    COMMAND MetropolisFirstTouch --megabytes 16 --dimension 48 --rounds 1)
  set_tests_properties(BenchmarkFirstTouch PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # The compact (pairs) layout beside the in-place one (--pairs: one NaN scalar).
  add_test(NAME BenchmarkScalePairs
    COMMAND MetropolisScale --dimensions 24 --points 20000 --threads 1 --pairs)
  set_tests_properties(BenchmarkScalePairs PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # GenerateNormals' cost at smoke size: fails when a run lacks its arrays or sets up again.
  add_test(NAME BenchmarkNormalsCost
    COMMAND MetropolisNormalsCost --dimension 24 --points 20000 --tetra-dimension 12
      --tetra-points 20000 --rounds 1)
  set_tests_properties(BenchmarkNormalsCost PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
endif ()

if (benchmark_python_tests)
  # Performance: N = 1e6 (2e5 on the slow general path of the mixed cells) so that the chains'
  # time (0.14-0.34 s) stands well above the N = 1000 set-up's, including the tens of
  # milliseconds a 2-thread run loses on a loaded 2-core machine; Table 1 at 1/8 of each side.
  add_test(NAME BenchmarkPerformance
    COMMAND ${PVPYTHON} "${bench}/performance.py" --plugin "${plugin_file}" --sizes 16
      --tetra-sizes 8 --mixed-size 10 --points 1000000 --mixed-points 200000 --repeats 3
      --table1-scale 0.125 --csv "${smoke}/performance.csv")
  add_test(NAME BenchmarkStreaming
    COMMAND ${PVPYTHON} "${bench}/streaming.py" --plugin "${plugin_file}" --dimension 24
      --configurations 20000:1,20000:4 --csv "${smoke}/streaming.csv")
  set_tests_properties(BenchmarkPerformance BenchmarkStreaming PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  set_tests_properties(BenchmarkPerformance PROPERTIES FIXTURES_SETUP benchmark_csvs)
  # The script checks its output itself (point count, the halves' mass shares against masses
  # it computes independently) and exits non-zero otherwise; both modes.
  add_test(NAME BenchmarkCompositeCost
    COMMAND ${PVPYTHON} "${bench}/composite_cost.py" --plugin "${plugin_file}"
      --mode composite --dimension 24 --points 20000)
  add_test(NAME BenchmarkCompositeCostSingle
    COMMAND ${PVPYTHON} "${bench}/composite_cost.py" --plugin "${plugin_file}"
      --mode single --dimension 24 --points 20000)
  set_tests_properties(BenchmarkCompositeCost BenchmarkCompositeCostSingle PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # Tetrahedra: set-up, chains on the kept set-up, first image (a Wavelet here; the brain MRI
  # with --data in Docs/PERFORMANCE.md).
  add_test(NAME BenchmarkTetraSetup
    COMMAND ${PVPYTHON} "${bench}/tetra_setup.py" --plugin "${plugin_file}" --wavelet 24
      --points 20000)
  set_tests_properties(BenchmarkTetraSetup PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  # Each method's image tau against iid draws and its time (the real volumes need
  # ../shared/data, outside this repository: the smoke run takes the tornado only).
  add_test(NAME BenchmarkRealVolumes
    COMMAND ${PVPYTHON} "${bench}/real_volumes.py" --plugin "${plugin_file}" --volumes tornado
      --stride 8 --points 20000 --reference-seeds 3 --resolution 32 --csv "${smoke}/real_volumes.csv")
  set_tests_properties(BenchmarkRealVolumes PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
endif ()

if (benchmark_plot_tests)
  # Under Xvfb, never beside GuiApplication (see there).
  add_test(NAME BenchmarkVolumeMappers
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${bench}/volume_mappers.py" --plugin "${plugin_file}"
      --dimension 20 --resolution 32 --tets-dimension 8 --points 20000 --tets-points 10000
      --repeat 1 --csv "${smoke}/volume_mappers.csv")
  add_test(NAME BenchmarkRefinement
    COMMAND "${CMAKE_CURRENT_SOURCE_DIR}/Python/run_xvfb.sh"
      ${PVPYTHON} "${bench}/refinement.py" --plugin "${plugin_file}"
      --points 20000 --steps 4 --size 64 48 --dimension 16)
  set_tests_properties(BenchmarkRefinement PROPERTIES RESOURCE_LOCK xvfb TIMEOUT 120)
  add_test(NAME BenchmarkFirstPicture
    COMMAND ${PVPYTHON} "${bench}/first_picture.py" "${plugin_file}" 32 20000)
  set_tests_properties(BenchmarkFirstPicture PROPERTIES TIMEOUT 120)
  # The plots of the smoke runs' own CSVs (the committed ones are checked by the same code
  # whenever the documented command regenerates Docs/images).
  add_test(NAME BenchmarkPlots
    COMMAND ${PYTHON3} "${bench}/plots.py" --output "${smoke}/plots"
      --performance "${smoke}/performance.csv" --error "${smoke}/error.csv"
      --error-tetrahedra "${smoke}/error_tetrahedra.csv" --mappers "${smoke}/volume_mappers.csv")
  set_tests_properties(BenchmarkVolumeMappers BenchmarkPlots PROPERTIES
    ENVIRONMENT "OMP_NUM_THREADS=2" TIMEOUT 300)
  set_tests_properties(BenchmarkVolumeMappers PROPERTIES FIXTURES_SETUP benchmark_csvs
    RESOURCE_LOCK xvfb)
  set_tests_properties(BenchmarkPlots PROPERTIES FIXTURES_REQUIRED benchmark_csvs)
endif ()
