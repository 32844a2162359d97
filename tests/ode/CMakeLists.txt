# The ODE adapter against the real ODE (no mocks).
fracture_add_test_executable(fracture_tests_ode test_ode_world.cpp)
target_link_libraries(fracture_tests_ode PRIVATE fracture::ode)
