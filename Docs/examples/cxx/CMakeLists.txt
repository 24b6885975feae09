# A project of its own that uses the installed package, as another team's would:
#   cmake -S Docs/examples/cxx -B <build> -DCMAKE_PREFIX_PATH=<install prefix>
#   cmake --build <build> && <build>/sample_to_image --version
# (with the .deb installed, CMAKE_PREFIX_PATH is not needed: the package is under /usr).
cmake_minimum_required(VERSION 3.12)
project(MetropolisSamplingExample LANGUAGES C CXX)

# MetropolisSampling::Filters, with ParaView's VTK found for it.
find_package(MetropolisSampling 0.1 REQUIRED)

add_executable(sample_to_image sample_to_image.cxx)
# VTK::IOXML for the writer and reader: one of ParaView's VTK modules, found with it.
target_link_libraries(sample_to_image PRIVATE MetropolisSampling::Filters VTK::IOXML)
target_compile_features(sample_to_image PRIVATE cxx_std_17)
install(TARGETS sample_to_image)
