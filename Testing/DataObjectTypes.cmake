# Every data-object type through both filters, one ctest per (filter, case) so that a crash
# fails only its own test: DataObjectTypes.<filter>.<case>, filter = sampler (the sampler),
# points (the accumulator's port 0) or source (a good cloud on port 0, the case on port 1).
# The cases and what each expects are the table in Cxx/TestDataObjectTypes.cxx (its
# DOT_CASE rows are read here). Included from Testing/CMakeLists.txt.

set(_dot_source "${CMAKE_CURRENT_LIST_DIR}/Cxx/TestDataObjectTypes.cxx")
add_executable(TestDataObjectTypes "${_dot_source}")
target_link_libraries(TestDataObjectTypes PRIVATE SamplerTestData MetropolisSampling::Filters
  VTK::CommonCore VTK::CommonDataModel VTK::CommonExecutionModel)
target_link_libraries(TestDataObjectTypes PRIVATE MetropolisWarnings)
# The hypertree-grid and AMR Gaussian-pulse cases use these sources (ParaView ships both).
target_link_libraries(TestDataObjectTypes PRIVATE VTK::FiltersSources VTK::FiltersAMR)
target_compile_definitions(TestDataObjectTypes PRIVATE DOT_HAVE_HTG_SOURCE DOT_HAVE_AMR_PULSE)

# The case names, from the table (re-read when the file changes).
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${_dot_source}")
file(STRINGS "${_dot_source}" _dot_rows REGEX "^[ \t]*DOT_CASE\\(\"[^\"]+\"")
set(_dot_cases)
foreach (_dot_row IN LISTS _dot_rows)
  string(REGEX REPLACE "^[ \t]*DOT_CASE\\(\"([^\"]+)\".*$" "\\1" _dot_case "${_dot_row}")
  list(APPEND _dot_cases "${_dot_case}")
endforeach ()
list(LENGTH _dot_cases _dot_count)
if (_dot_count LESS 10)
  message(FATAL_ERROR "DataObjectTypes.cmake: found only ${_dot_count} DOT_CASE rows in ${_dot_source}")
endif ()

foreach (_dot_filter IN ITEMS sampler points source)
  foreach (_dot_case IN LISTS _dot_cases)
    set(_dot_test "DataObjectTypes.${_dot_filter}.${_dot_case}")
    add_test(NAME ${_dot_test} COMMAND TestDataObjectTypes ${_dot_filter} ${_dot_case})
    set_tests_properties(${_dot_test} PROPERTIES
      TIMEOUT 60
      ENVIRONMENT "OMP_NUM_THREADS=2"
      LABELS DataObjectTypes)
  endforeach ()
endforeach ()
