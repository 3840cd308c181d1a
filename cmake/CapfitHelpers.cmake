# Test registration with labels (docs/testing.md). Every test carries exactly one tier label:
#   unit    kernels, laws, spectral geometry, metrics, writers: milliseconds to a second each
#   io      readers, manifests, the bad-input corpus, import, synth-import and merge
#   solver  capsule, critical and fit-failure cases that run in seconds at the fast preset
#   slow    fits, the fit interrupt tests, the atlas, large-deformation and extreme cases
# and, beside it, `smoke` on the command-line runs of solve, critical, sweep and fit that the
# sanitizer tier of CI runs. capfit_add_test requires a tier; capfit_check_test_labels(), called
# at the end of every directory that registers tests with add_test (CMake 3.25 reads a test's
# properties only in its own directory), refuses one of them without a tier, so that no test
# drops out of every tier.
include(GoogleTest)

set(CAPFIT_TEST_TIERS unit io solver slow)

# capfit_tier_target(LABEL TARGET): TARGET is built by `capfit_tests_<LABEL>`, the target that
# scripts/check.sh and scripts/sanitize.sh build for the labels they run.
function(capfit_tier_target label target)
  if(NOT TARGET capfit_tests_${label})
    add_custom_target(capfit_tests_${label})
  endif()
  add_dependencies(capfit_tests_${label} ${target})
endfunction()

# capfit_add_test(NAME LABEL tier SOURCES... LIBS... [COST c]): one GoogleTest executable, its
# tests registered with CTest under the tier label; COST (default 0) orders them in a parallel
# run, highest first, so that slow ones do not start last.
function(capfit_add_test name)
  cmake_parse_arguments(ARG "" "COST;LABEL" "SOURCES;LIBS" ${ARGN})
  if(NOT ARG_LABEL IN_LIST CAPFIT_TEST_TIERS)
    message(FATAL_ERROR "capfit_add_test(${name}): LABEL must be one of ${CAPFIT_TEST_TIERS}")
  endif()
  if(NOT DEFINED ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60
                       PROPERTIES COST ${ARG_COST} LABELS ${ARG_LABEL})
  capfit_tier_target(${ARG_LABEL} ${name})
endfunction()

# capfit_label_tests(LABELS label[;label...] TESTS test...): labels for tests registered with
# add_test (the command-line and script tests); the first label must be a tier.
function(capfit_label_tests)
  cmake_parse_arguments(ARG "" "" "LABELS;TESTS" ${ARGN})
  list(GET ARG_LABELS 0 tier)
  if(NOT tier IN_LIST CAPFIT_TEST_TIERS)
    message(FATAL_ERROR "capfit_label_tests: the first label must be one of ${CAPFIT_TEST_TIERS}")
  endif()
  set_tests_properties(${ARG_TESTS} PROPERTIES LABELS "${ARG_LABELS}")
endfunction()

# Refuses a test registered with add_test in the calling directory that has no tier label.
function(capfit_check_test_labels)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(test IN LISTS tests)
    get_test_property(${test} LABELS labels)
    set(tiers 0)
    foreach(label IN LISTS labels)
      if(label IN_LIST CAPFIT_TEST_TIERS)
        math(EXPR tiers "${tiers} + 1")
      endif()
    endforeach()
    if(NOT tiers EQUAL 1)
      message(FATAL_ERROR "test ${test} needs exactly one of the labels ${CAPFIT_TEST_TIERS} "
                          "(capfit_label_tests, docs/testing.md); it has '${labels}'")
    endif()
  endforeach()
endfunction()
