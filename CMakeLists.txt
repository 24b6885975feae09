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

# The Debian package (cpack -G DEB in the build folder): everything installed, under /usr;
# its maintainer scripts register the plugin list with ParaView (Plugin/debian).
set(CPACK_GENERATOR DEB)
set(CPACK_PACKAGE_NAME "paraview-plugin-metropolis-sampling")
set(CPACK_PACKAGE_VERSION "${PROJECT_VERSION}")
set(CPACK_PACKAGING_INSTALL_PREFIX "/usr")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
  "Grid-independent Metropolis point sampling for ParaView and VTK")
set(CPACK_PACKAGE_CONTACT "MetropolisSampling developers <metropolis-sampling@localhost>")
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
# Built against this ParaView's VTK: the same minor version only.
math(EXPR next_minor "${ParaView_VERSION_MINOR} + 1")
set(CPACK_DEBIAN_PACKAGE_DEPENDS
  "paraview (>= ${ParaView_VERSION_MAJOR}.${ParaView_VERSION_MINOR}), paraview (<< ${ParaView_VERSION_MAJOR}.${next_minor}), libgomp1")
set(CPACK_DEBIAN_PACKAGE_SUGGESTS "paraview-dev, python3-paraview")
set(METROPOLIS_DEB_PLUGINS_FILE
  "/usr/${CMAKE_INSTALL_LIBDIR}/${PARAVIEW_PLUGIN_SUBDIR}/MetropolisSampling.plugins.xml")
foreach (script IN ITEMS postinst prerm)
  configure_file("Plugin/debian/${script}.in" "${PROJECT_BINARY_DIR}/debian/${script}" @ONLY
    FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
      WORLD_READ WORLD_EXECUTE)
endforeach ()
set(CPACK_DEBIAN_PACKAGE_CONTROL_EXTRA
  "${PROJECT_BINARY_DIR}/debian/postinst;${PROJECT_BINARY_DIR}/debian/prerm")
set(CPACK_DEBIAN_PACKAGE_CONTROL_STRICT_PERMISSION ON)
include(CPack)

add_subdirectory(Docs/benchmarks)

include(CTest)
if (BUILD_TESTING)
  add_subdirectory(Testing)
endif ()
