# Bad input at every stage (issue 8): each case asserts its own clear error, never a crash or NaN.
# Core (no optional dependency): files of every format, materials, impacts, FractureSystem.
fracture_add_test_executable(fracture_tests_reliability HEADER_ONLY
  test_bad_files.cpp
  test_bad_physics.cpp
)
target_link_libraries(fracture_tests_reliability PRIVATE fracture::fracture)
target_include_directories(fracture_tests_reliability PRIVATE ${PROJECT_SOURCE_DIR}/tests)

# The mesher and the whole pipeline at absurd scales: needs the OpenVDB component.
if(TARGET fracture::openvdb)
  fracture_add_test_executable(fracture_tests_reliability_scale test_bad_bodies.cpp)
  target_link_libraries(fracture_tests_reliability_scale PRIVATE fracture::openvdb)
  target_include_directories(fracture_tests_reliability_scale PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(TARGET fracture::cholmod)
    target_link_libraries(fracture_tests_reliability_scale PRIVATE fracture::cholmod)
  endif()
endif()

# Zero-mass and kinematic partners in the real engines (each adapter built in).
if(TARGET fracture::bullet OR TARGET fracture::ode)
  fracture_add_test_executable(fracture_tests_reliability_engines test_bad_partners.cpp)
  target_include_directories(fracture_tests_reliability_engines PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  if(TARGET fracture::bullet)
    target_link_libraries(fracture_tests_reliability_engines PRIVATE fracture::bullet)
    target_compile_definitions(fracture_tests_reliability_engines PRIVATE FRACTURE_TEST_BULLET=1)
  endif()
  if(TARGET fracture::ode)
    target_link_libraries(fracture_tests_reliability_engines PRIVATE fracture::ode)
    target_compile_definitions(fracture_tests_reliability_engines PRIVATE FRACTURE_TEST_ODE=1)
  endif()
endif()

# The command-line tools on bad input: exit status 2 and the JSON error naming the problem (on
# good input at absurd scales: 0 and closed pieces). tests/tools/expect_tool.cmake checks both.
set(_bad ${CMAKE_CURRENT_SOURCE_DIR}/data)
function(reliability_cli_test name tool rc regex)
  add_test(NAME reliability:${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${tool}>;${ARGN}"
    -DEXPECT_RC=${rc} "-DEXPECT_REGEX=${regex}" -P ${PROJECT_SOURCE_DIR}/tests/tools/expect_tool.cmake)
endfunction()
if(TARGET fracture_tool)
  set(_fem ${PROJECT_SOURCE_DIR}/tests/fem/data)
  reliability_cli_test(tool_flat_surface fracture_tool 2 "\"error\": \".*flat.obj' encloses no volume: volume 0 m\\^3"
    mesh ${_bad}/flat.obj)
  reliability_cli_test(tool_non_manifold fracture_tool 2 "\"error\": \".*nonmanifold.obj' is non-manifold: 1 edge\\(s\\) shared by three or more faces"
    mesh ${_bad}/nonmanifold.obj)
  reliability_cli_test(tool_nan_vertex fracture_tool 2 "\"error\": \".*nan.obj': 1 vertex\\(es\\) with NaN or Inf coordinates; first on line 3"
    mesh ${_bad}/nan.obj)
  reliability_cli_test(tool_empty_obj fracture_tool 2 "\"error\": \".*empty.obj' is empty"
    mesh ${_bad}/empty.obj)
  reliability_cli_test(tool_truncated_vtk fracture_tool 2 "\"error\": \".*truncated.vtk' is truncated: line 5 announces 15 point coordinates"
    mesh ${_bad}/truncated.vtk)
  reliability_cli_test(tool_degenerate_tet fracture_tool 2 "\"error\": \".*degenerate.msh': 1 tet\\(s\\) with zero volume.*first: tet 1"
    impact ${_bad}/degenerate.msh --material glass --point 0 0 0 --impulse 0 0 1)
  reliability_cli_test(tool_index_out_of_range fracture_tool 2 "\"error\": \".*outofrange.msh' line 15: tetrahedron references node 9, which is not in \\$Nodes"
    impact ${_bad}/outofrange.msh --material glass --point 0 0 0 --impulse 0 0 1)
  reliability_cli_test(tool_overlapping_tets fracture_tool 2 "\"error\": \".*overlapping.node/.ele': tet 1 is inverted and cannot be re-oriented.*overlaps tet 0"
    fracture ${_bad}/overlapping.node --material glass --point 0 0 0 --impulse 0 0 1)
  reliability_cli_test(tool_nan_impulse fracture_tool 2 "\"error\": \"impact: the impulse of contact 0 is not finite"
    impact ${_fem}/block.node --material glass --point 1 0.5 1 --impulse nan 0 -5)
  reliability_cli_test(tool_zero_youngs_modulus fracture_tool 2 "\"error\": \"material: Young's modulus E = 0; must be finite and > 0"
    solve ${_fem}/block.node --fixed ${_fem}/block_fixed.txt --forces ${_fem}/block_forces.txt --E 0 --nu 0.3)
  reliability_cli_test(tool_incompressible fracture_tool 2 "\"error\": \"material: Poisson's ratio nu = 0.5; must be finite and in \\[0, 0.5\\)"
    solve ${_fem}/block.node --fixed ${_fem}/block_fixed.txt --forces ${_fem}/block_forces.txt --E 1e9 --nu 0.5)
  # Absurd scales are handled: a 0.1 mm and a 10 km cube break into closed pieces. The crack costs
  # Gc x area (~L^2) while the stored energy of a given speed change goes with the mass (~L^3): the
  # tiny glass cube needs 3e-7 N s (a 120 m/s speed change; at 2e-8 N s, E_S = 1e-9 J is below the
  # 8e-8 J of one crack, and it rightly stays whole). The corner contact as given (engine share):
  # with the stiffness share the flat ground holds the whole bottom face. --length 0: glass's
  # material length (0.09 mm) is the tiny cube's own size, so its contact would cover the face.
  reliability_cli_test(tool_tiny_cube fracture_tool 0 "\"fractured\": true.*\"all_surfaces_closed\": true"
    fracture ${_bad}/tiny_cube.obj --material glass --target-tets 2000 --point 5e-5 5e-5 0 --impulse 0 0 3e-7 --velocity 0 0 -4 --strength 0 --length 0 --contact-share engine)
  reliability_cli_test(tool_huge_cube fracture_tool 0 "\"fractured\": true.*\"all_surfaces_closed\": true"
    fracture ${_bad}/huge_cube.obj --material glass --target-tets 2000 --point 5e3 5e3 0 --impulse 0 0 2e16 --velocity 0 0 -4 --strength 0 --contact-share engine)
endif()
if(TARGET drop_benchmark)
  # The drop scales its body to --size: sizes the engines cannot simulate are refused with the range.
  reliability_cli_test(drop_tiny_body drop_benchmark 2 "\"error\": \"--size must be in \\(1e-3, 1e3\\) m" --size 1e-4)
  reliability_cli_test(drop_huge_body drop_benchmark 2 "\"error\": \"--size must be in \\(1e-3, 1e3\\) m" --size 1e4)
  reliability_cli_test(drop_negative_toughness drop_benchmark 2 "\"error\": \"--Gc must be a positive number" --Gc -1)
  reliability_cli_test(drop_nan_height drop_benchmark 2 "\"error\": \"--height must be in" --height nan)
  reliability_cli_test(drop_flat_mesh drop_benchmark 2 "\"error\": \".*flat.obj' encloses no volume" --mesh ${_bad}/flat.obj)
  reliability_cli_test(drop_nan_mesh drop_benchmark 2 "\"error\": \".*nan.obj': 1 vertex\\(es\\) with NaN or Inf" --mesh ${_bad}/nan.obj)
  reliability_cli_test(drop_non_manifold_mesh drop_benchmark 2 "\"error\": \".*nonmanifold.obj' is non-manifold" --mesh ${_bad}/nonmanifold.obj)
endif()
