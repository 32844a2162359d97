# FractureSystem on the real engines: one conformance suite run against every adapter built in.
fracture_add_test_executable(fracture_tests_conformance test_conformance.cpp)
target_link_libraries(fracture_tests_conformance PRIVATE drop_scene)
