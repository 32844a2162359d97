# fracture::bullet against the real Bullet (no mocks).
fracture_add_test_executable(fracture_tests_bullet
  test_bullet_world.cpp
  test_convex_shape.cpp
)
target_link_libraries(fracture_tests_bullet PRIVATE fracture::bullet)
