# The Debian package (cpack -G DEB in the build folder): everything installed, under /usr;
# its maintainer scripts register the plugin list with ParaView (Plugin/debian). Included
# by the top-level CMakeLists.txt after the plugin is set up (PARAVIEW_PLUGIN_SUBDIR).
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
