cmake_minimum_required(VERSION 3.12)
# C as well as C++: ParaView's MPI dependency needs MPI::MPI_C.
project(MetropolisSampling VERSION 0.1.0 LANGUAGES C CXX)

if (NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif ()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

find_package(ParaView REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(glm REQUIRED)

# Debian's layout in the build tree as in the package: with the default prefix /usr,
# GNUInstallDirs puts libraries in lib/<multiarch>, and the plugin goes where Debian's
# ParaView keeps its own, lib/<multiarch>/paraview-5.11/plugins/MetropolisSampling/.
# `cmake --install build --prefix <dir>` installs the same tree under <dir>.
if (CMAKE_INSTALL_PREFIX_INITIALIZED_TO_DEFAULT)
  set(CMAKE_INSTALL_PREFIX "/usr" CACHE PATH "Install prefix (the .deb's is /usr)" FORCE)
endif ()
include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
set(BUILD_SHARED_LIBS ON)

# The warning flags of the project's own targets, linked privately (tests, benchmarks).
add_library(MetropolisWarnings INTERFACE)
if (CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(MetropolisWarnings INTERFACE -Wall -Wextra)
endif ()

paraview_plugin_scan(
  PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
  PROVIDES_PLUGINS plugins
  ENABLE_BY_DEFAULT ON
  HIDE_PLUGINS_FROM_CACHE ON)
# The plugin where ParaView looks for plugins, with a plugin list (auto-load on) for the
# package to register; the module's public headers and an exported CMake package
# (find_package(MetropolisSampling): MetropolisSampling::Filters) for other projects.
paraview_plugin_build(
  PLUGINS ${plugins}
  TARGET MetropolisSampling::paraview_plugins
  INSTALL_EXPORT MetropolisSamplingPlugins
  CMAKE_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MetropolisSampling"
  HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}"
  RUNTIME_DESTINATION "${CMAKE_INSTALL_BINDIR}"
  LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
  LIBRARY_SUBDIRECTORY "${PARAVIEW_PLUGIN_SUBDIR}"
  PLUGINS_FILE_NAME "MetropolisSampling.plugins.xml"
  AUTOLOAD MetropolisSampling
  TARGET_COMPONENT development
  PLUGINS_COMPONENT plugins)
set(METROPOLIS_PLUGIN_DIRECTORY "${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}")

include(CMakePackageConfigHelpers)
configure_package_config_file(Plugin/MetropolisSamplingConfig.cmake.in
  "${PROJECT_BINARY_DIR}/MetropolisSamplingConfig.cmake"
  INSTALL_DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MetropolisSampling"
  PATH_VARS METROPOLIS_PLUGIN_DIRECTORY)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/MetropolisSamplingConfigVersion.cmake"
  VERSION "${PROJECT_VERSION}"
  COMPATIBILITY SameMinorVersion)
install(FILES
  "${PROJECT_BINARY_DIR}/MetropolisSamplingConfig.cmake"
  "${PROJECT_BINARY_DIR}/MetropolisSamplingConfigVersion.cmake"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/cmake/MetropolisSampling"
  COMPONENT development)

# The Debian package (cpack -G DEB in the build folder): cmake/Packaging.cmake.
include(cmake/Packaging.cmake)

# The compiled benchmarks (Testing/Benchmarks) and the benchmarks' smoke tests: off for
# users, on in CI (setup.sh test).
option(METROPOLIS_BUILD_BENCHMARKS "Build the benchmark programs and their smoke tests" OFF)
if (METROPOLIS_BUILD_BENCHMARKS)
  add_subdirectory(Testing/Benchmarks)
endif ()

include(CTest)
if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
