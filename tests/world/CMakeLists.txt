# FractureSystem on the real engines: one conformance suite run against every adapter built in.
fracture_add_test_executable(fracture_tests_conformance test_conformance.cpp)
target_link_libraries(fracture_tests_conformance PRIVATE drop_scene)
# The same suite with FractureSystem's workers off (every pipeline inside update()); the default
# run above has them on. (A different --name keeps Catch's discovery files apart.)
catch_discover_tests(fracture_tests_conformance TEST_PREFIX "fracture_tests_conformance_synchronous:"
  EXTRA_ARGS --warn NoTests --name synchronous PROPERTIES TIMEOUT ${FRACTURE_TEST_TIMEOUT} ENVIRONMENT FRACTURE_WORKER_THREADS=0)
