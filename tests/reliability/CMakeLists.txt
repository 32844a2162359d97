# Bad input at every stage (issue 8): each case asserts its own clear error, never a crash or NaN.
# Core (no optional dependency): files of every format, materials, impacts, FractureSystem.
fracture_add_test_executable(fracture_tests_reliability
  test_bad_files.cpp
  test_bad_physics.cpp
)
target_link_libraries(fracture_tests_reliability PRIVATE fracture::fracture)
target_include_directories(fracture_tests_reliability PRIVATE ${PROJECT_SOURCE_DIR}/tests)
