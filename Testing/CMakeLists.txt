find_package(GTest REQUIRED)

add_library(SamplerTestData STATIC Cxx/SamplerTestData.cxx)
target_link_libraries(SamplerTestData PUBLIC MetropolisSampling::Filters VTK::CommonDataModel
  OpenMP::OpenMP_CXX)

function (metropolis_gtest name)
  add_executable(${name} Cxx/${name}.cxx)
  target_link_libraries(${name} PRIVATE SamplerTestData GTest::gtest_main ${ARGN})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=2")
endfunction ()

metropolis_gtest(TestCore)
metropolis_gtest(TestSampler)
