# capfit_add_test(NAME SOURCES... LIBS... [COST c]): one GoogleTest executable, its tests
# registered with CTest; COST (default 0) orders them in a parallel run, highest first, so that
# slow ones do not start last.
include(GoogleTest)
function(capfit_add_test name)
  cmake_parse_arguments(ARG "" "COST" "SOURCES;LIBS" ${ARGN})
  if(NOT DEFINED ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES COST ${ARG_COST})
endfunction()
