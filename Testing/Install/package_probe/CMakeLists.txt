# find_package(MetropolisSampling) from an installed prefix, as another project calls it;
# writes what the package gives (its version and MetropolisSampling_PLUGIN_DIRECTORY) to
# package.txt for run_install_test.sh to check.
cmake_minimum_required(VERSION 3.12)
project(MetropolisSamplingPackageProbe LANGUAGES C CXX)
find_package(MetropolisSampling REQUIRED)
file(WRITE "${CMAKE_BINARY_DIR}/package.txt"
  "version=${MetropolisSampling_VERSION}\n"
  "plugin_directory=${MetropolisSampling_PLUGIN_DIRECTORY}\n")
