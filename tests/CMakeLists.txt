find_package(Catch2 2.13 REQUIRED)
include(Catch)

# Where tests find their meshes (tests/data, assets).
set(FRACTURE_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")
set(FRACTURE_ASSETS_DIR "${PROJECT_SOURCE_DIR}/assets")

# Per-test time limit (a test's TIMEOUT property overrides ctest --timeout): the sanitized build
# runs several times slower (ODE's convex contact about 15x), so it gets a longer one.
if(FRACTURE_SANITIZE)
  set(FRACTURE_TEST_TIMEOUT 3000)
else()
  set(FRACTURE_TEST_TIMEOUT 600)
endif()

# The Catch2 main is compiled once, alone (it is slow to compile).
add_library(fracture_catch_main OBJECT catch_main.cpp)
target_link_libraries(fracture_catch_main PUBLIC Catch2::Catch2)

# HEADER_ONLY: the executable instantiates the pipeline from the headers, as a header-only user
# does, instead of linking fracture::compiled (the core's suites, so both ways are tested).
function(fracture_add_test_executable name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "HEADER_ONLY" "" "")
  add_executable(${name} ${arg_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:fracture_catch_main>)
  target_link_libraries(${name} PRIVATE Catch2::Catch2)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # shared test helpers: "fem/box_mesh.hpp", ...
  if(NOT arg_HEADER_ONLY)
    fracture_use_compiled(${name} PRIVATE)
  endif()
  set_target_properties(${name} PROPERTIES UNITY_BUILD ${FRACTURE_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 0)
  target_compile_definitions(${name} PRIVATE
    FRACTURE_TEST_DATA_DIR="${FRACTURE_TEST_DATA_DIR}" FRACTURE_ASSETS_DIR="${FRACTURE_ASSETS_DIR}")
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  endif()
  # --warn NoTests: a test whose name CTest mangled (e.g. a ";") fails instead of running nothing.
  catch_discover_tests(${name} TEST_PREFIX "${name}:" EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT ${FRACTURE_TEST_TIMEOUT})
endfunction()

# Core: no optional dependency.
fracture_add_test_executable(fracture_tests HEADER_ONLY
  mesh/test_tet_mesh.cpp
  mesh/test_stuffing.cpp
  split/test_tet_split.cpp
  fracture/test_fracture_body.cpp
  fracture/test_build_pieces.cpp
  fracture/test_convex_parts.cpp
  fracture/test_collision_hull.cpp
  mesh/test_make_tet_mesh.cpp
  mesh/test_check_surface.cpp
  mesh/test_io_obj.cpp
  mesh/test_io_tetgen.cpp
  mesh/test_io_gmsh.cpp
  mesh/test_io_vtk.cpp
  mesh/test_read_tet_mesh.cpp
)
target_link_libraries(fracture_tests PRIVATE fracture::fracture)


# The mesher: needs the OpenVDB component.
if(TARGET fracture::openvdb)
  fracture_add_test_executable(fracture_tests_openvdb
    mesh/test_tetrahedralize.cpp
  )
  target_link_libraries(fracture_tests_openvdb PRIVATE fracture::openvdb)
endif()

# FEM: elements, assembly, solver backends, impact loads, quasi-static solve, strain energy.
# Links CHOLMOD when available so that backend is tested too (the Eigen backend always is).
fracture_add_test_executable(fracture_tests_fem
  fem/test_material.cpp
  fem/test_rotation.cpp
  fem/test_elements.cpp
  fem/test_quasi_static.cpp
  fem/test_impact_load.cpp
  fem/test_contact_share.cpp
  fem/test_cantilever.cpp
  solve/test_solvers.cpp
  energy/test_strain_energy.cpp
  energy/test_nonlocal_average.cpp
  fem/test_shared_preparation.cpp
)
target_link_libraries(fracture_tests_fem PRIVATE fracture::fracture)
if(TARGET fracture::cholmod)
  target_link_libraries(fracture_tests_fem PRIVATE fracture::cholmod)
endif()

# The fracture core fed by the real mesher and FEM stage.
if(TARGET fracture::openvdb)
  fracture_add_test_executable(fracture_tests_pipeline
    fracture/test_fracture_pipeline.cpp
    fracture/test_break_body.cpp
    fracture/test_local_energy_limit.cpp
  )
  target_link_libraries(fracture_tests_pipeline PRIVATE fracture::openvdb)
  if(TARGET fracture::cholmod)
    target_link_libraries(fracture_tests_pipeline PRIVATE fracture::cholmod)
  endif()
endif()

# The house style (.clang-format): every source is as clang-format 14 would write it. Fix with
#   git ls-files '*.hpp' '*.cpp' | xargs clang-format -i
find_program(FRACTURE_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(FRACTURE_CLANG_FORMAT)
  file(GLOB_RECURSE _formatted_sources CONFIGURE_DEPENDS
    ${PROJECT_SOURCE_DIR}/include/*.hpp ${PROJECT_SOURCE_DIR}/src/*.cpp ${PROJECT_SOURCE_DIR}/adapters/*.hpp
    ${PROJECT_SOURCE_DIR}/adapters/*.cpp ${PROJECT_SOURCE_DIR}/examples/*.hpp ${PROJECT_SOURCE_DIR}/examples/*.cpp
    ${PROJECT_SOURCE_DIR}/tests/*.hpp ${PROJECT_SOURCE_DIR}/tests/*.cpp ${PROJECT_SOURCE_DIR}/bench/*.hpp
    ${PROJECT_SOURCE_DIR}/bench/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.cpp ${PROJECT_SOURCE_DIR}/fuzz/*.hpp)
  add_test(NAME format:clang_format COMMAND ${FRACTURE_CLANG_FORMAT} --dry-run --Werror ${_formatted_sources})
elseif(FRACTURE_REQUIRE_ALL_BACKENDS)
  message(FATAL_ERROR "the format test needs clang-format (apt-get install clang-format)")
endif()

# Install test: install this build into a scratch prefix, then configure, build and run a
# consumer that uses find_package(fracture CONFIG REQUIRED ...), so packaging cannot rot.
string(REPLACE ";" "," _install_components "${FRACTURE_COMPONENTS}")  # one argument
add_test(NAME install_consumer
  COMMAND ${CMAKE_COMMAND}
    -DFRACTURE_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DCONSUMER_SOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/install/consumer
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install_test
    -DCOMPONENTS=${_install_components}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run_install_test.cmake)
set_tests_properties(install_consumer PROPERTIES TIMEOUT 900)

# fracture_tool: exit statuses and the JSON last line, on good and bad input.
if(TARGET fracture_tool)
  # fracture_tool_test(name rc regex [BOUNDS "field<=value,..."] tool arguments...)
  function(fracture_tool_test name rc regex)
    cmake_parse_arguments(PARSE_ARGV 3 T "" "BOUNDS" "")
    add_test(NAME tool:${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:fracture_tool>;${T_UNPARSED_ARGUMENTS}"
      -DEXPECT_RC=${rc} "-DEXPECT_REGEX=${regex}" "-DEXPECT_BOUNDS=${T_BOUNDS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/expect_tool.cmake)
  endfunction()
  fracture_tool_test(mesh_spot 0 "\"tets\": [0-9]+.*\"inverted\": 0.*\"input_open\": false"
    mesh ${FRACTURE_ASSETS_DIR}/spot.obj --target-tets 3000 --out ${CMAKE_CURRENT_BINARY_DIR}/spot_tool.vtk)
  fracture_tool_test(mesh_vtk_roundtrip 0 "\"surface_volume\": null.*\"inverted\": 0"
    mesh ${CMAKE_CURRENT_BINARY_DIR}/spot_tool.vtk)
  set_tests_properties(tool:mesh_spot PROPERTIES FIXTURES_SETUP spot_vtk)
  set_tests_properties(tool:mesh_vtk_roundtrip PROPERTIES FIXTURES_REQUIRED spot_vtk)
  fracture_tool_test(mesh_open_surface 2 "\"error\": \".*stanford-bunny.obj.* is open: 223 boundary edges"
    mesh ${FRACTURE_TEST_DATA_DIR}/stanford-bunny.obj)
  fracture_tool_test(mesh_missing_file 2 "\"error\": \".*no-such-file.obj"
    mesh ${CMAKE_CURRENT_BINARY_DIR}/no-such-file.obj)
  fracture_tool_test(mesh_bad_cell 2 "\"error\": \".*cell size"
    mesh ${FRACTURE_ASSETS_DIR}/spot.obj --cell -1)
  fracture_tool_test(mesh_bad_option 2 "\"error\": \"command line"
    mesh ${FRACTURE_ASSETS_DIR}/spot.obj --target-tets many)
endif()

# fracture_tool solve / impact: exit statuses and the JSON last line on good and bad input.
if(TARGET fracture_tool)
  set(_fem_data ${CMAKE_CURRENT_SOURCE_DIR}/fem/data)
  fracture_tool_test(solve_block 0 "\"strain_energy\": [0-9.e+-]+, \"max_displacement\": [0-9.e+-]+, \"iterations\": 1, \"residual\".*\"converged\": true"
    solve ${_fem_data}/block.node --fixed ${_fem_data}/block_fixed.txt --forces ${_fem_data}/block_forces.txt --material concrete)
  fracture_tool_test(solve_block_corotational 0 "\"iterations\": [2-9].*\"converged\": true"
    solve ${_fem_data}/block.node --fixed ${_fem_data}/block_fixed.txt --forces ${_fem_data}/block_forces.txt --E 1e9 --nu 0.3
    --mode corotational)
  fracture_tool_test(solve_collinear_fixed 2 "\"error\": \".*non-collinear"
    solve ${_fem_data}/block.node --fixed ${_fem_data}/block_fixed_collinear.txt --forces ${_fem_data}/block_forces.txt)
  fracture_tool_test(solve_bad_fixed_file 2 "\"error\": \".*block_forces.txt:2: expected one node index"
    solve ${_fem_data}/block.node --fixed ${_fem_data}/block_forces.txt --forces ${_fem_data}/block_forces.txt)
  fracture_tool_test(solve_e_without_nu 2 "\"error\": \"--E and --nu must be given together"
    solve ${_fem_data}/block.node --fixed ${_fem_data}/block_fixed.txt --forces ${_fem_data}/block_forces.txt --E 1e9)
  fracture_tool_test(impact_spot 0 "\"strain_energy\": [0-9.e+-]+, \"contact_time\": [0-9.e+-]+, \"patch_radius\": [0-9.e+-]+, \"net_force_rel\": [0-9.e-]+, \"net_moment_rel\": [0-9.e-]+, \"iterations\": [0-9]+, \"converged\": true.*\"point\": \\[.*\"ms\": {\"prepare\": [0-9.e+-]+, \"solve\""
    BOUNDS "net_force_rel<=1e-10,net_moment_rel<=1e-10"  # the contact load and the body's inertia balance (d'Alembert)
    impact ${FRACTURE_ASSETS_DIR}/spot.obj --target-tets 3000 --material porcelain --point 0.06 0.2 -0.7 --impulse 0 0 3000
    --velocity 0 0 -4.4 --mode corotational)
  fracture_tool_test(impact_local_radius 0 "\"strain_energy\": [0-9.e+-]+.*\"converged\": true"
    impact ${_fem_data}/block.node --material glass --point 1 0.5 1 --impulse 0 0 -5 --bc local-radius --radius 0.8 --contact-time 1e-4)
  fracture_tool_test(impact_local_radius_without_radius 2 "\"error\": \"--bc local-radius needs --radius"
    impact ${_fem_data}/block.node --material glass --point 1 0.5 1 --impulse 0 0 -5 --bc local-radius)
  fracture_tool_test(impact_unknown_material 2 "\"error\": \"unknown material 'cheese'"
    impact ${_fem_data}/block.node --material cheese --point 1 0.5 1 --impulse 0 0 -5)
  fracture_tool_test(fracture_spot 0 "\"fractured\": true.*\"all_surfaces_closed\": true.*\"hash\": \"[0-9a-f]+\""
    fracture ${FRACTURE_ASSETS_DIR}/spot.obj --target-tets 3000 --material glass --point 0 0 -1 --impulse 0 0 3000
    --velocity 0 0 -2 --strength 0 --out ${CMAKE_CURRENT_BINARY_DIR}/spot_pieces)
  fracture_tool_test(fracture_touch 0 "\"fractured\": false.*\"reason\": \"two pieces"
    fracture ${FRACTURE_ASSETS_DIR}/spot.obj --target-tets 3000 --material glass --point 0 0 -1 --impulse 0 0 3 --strength 0)
  fracture_tool_test(fracture_below_strength 0 "\"fractured\": false.*\"max_principal_stress\": [0-9.e+]+.*\"reason\": \"the largest principal stress"
    fracture ${FRACTURE_ASSETS_DIR}/spot.obj --target-tets 3000 --material glass --point 0 0 -1 --impulse 0 0 3000)
  fracture_tool_test(fracture_bad_strength 2 "\"error\": \"--strength"
    fracture ${FRACTURE_ASSETS_DIR}/spot.obj --material glass --point 0 0 -1 --impulse 0 0 3 --strength -5)
  fracture_tool_test(fracture_bad_cut 2 "\"error\": \"unknown cut placement"
    fracture ${FRACTURE_ASSETS_DIR}/spot.obj --material glass --point 0 0 -1 --impulse 0 0 3 --cut zigzag)
  fracture_tool_test(fracture_bad_toughness 2 "\"error\": \"--Gc"
    fracture ${FRACTURE_ASSETS_DIR}/spot.obj --material glass --point 0 0 -1 --impulse 0 0 3 --Gc -5)
endif()

# Engine adapters, against the real engines (no mocks).
if(TARGET fracture::bullet AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bullet/CMakeLists.txt)
  add_subdirectory(bullet)
endif()
if(TARGET fracture::ode AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ode/CMakeLists.txt)
  add_subdirectory(ode)
endif()
if(TARGET drop_scene)
  add_subdirectory(world)
endif()

# Bad input (every stage) and the stability suite (where naive methods fail).
add_subdirectory(reliability)
add_subdirectory(stability)

# drop_benchmark: the main job. The reference drop's hash is pinned: the same inputs and seed
# must give the same pieces (update the pin only for an intended change of the pieces). Last
# re-pinned (c17357c83a1c8a1a -> a9a8d9952186f4e7) when pieces started entering the world three
# steps after their impact (placed with the parent's pose then), with Qhull collision hulls of
# 24 vertices (48 for the registered body), Bullet's default world using two friction directions
# and the default debris policy; the same hash with the workers on (paced) and off (unpaced).
# CHOLMOD's supernodal factorization calls the BLAS, and OpenBLAS picks its kernels by CPU and
# splits work by its thread count: the last bits of the solve, and so the pieces of this chaotic
# drop, differ between machines (an AMD EPYC's Haswell kernels gave another hash than the
# earlier machine's) and with one thread. The drop tests pin both (Prescott kernels run on every
# x86-64), so the pinned hash does not depend on the CPU or its core count. The compiler still
# changes the last bits: the pin is GCC 12's (Release and the -O1 sanitized build); Clang 14 gives
# other pieces.
# Re-pinned 2026-12-22 (second time): the impact's force is shared among the body's contacts by
# its stiffness (ContactShare::Stiffness), the impulse is the one that stops the approach, and the
# velocities before an impact are measured in free flight; the default drop is now from 4 m (the
# four feet share the landing: 2 m no longer breaks it). The thesis' rules (--crack-energy total
# --piece-speeds global --contact-share engine) on the earlier 2 m scene:
# drop:reference_hash_thesis_rules (its hash moved from a9a8d9952186f4e7 with the free-flight
# velocities).
set(FRACTURE_REFERENCE_HASH b34180196eff9c1a)
set(FRACTURE_REFERENCE_HASH_THESIS_RULES a0cd158356f5b53d)
if(TARGET drop_benchmark)
  # drop_test(name rc regex [BOUNDS "field<=value,..."] drop_benchmark arguments...)
  function(drop_test name rc regex)
    cmake_parse_arguments(PARSE_ARGV 3 T "" "BOUNDS" "")
    add_test(NAME drop:${name} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:drop_benchmark>;${T_UNPARSED_ARGUMENTS}"
      -DEXPECT_RC=${rc} "-DEXPECT_REGEX=${regex}" "-DEXPECT_BOUNDS=${T_BOUNDS}" -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/expect_tool.cmake)
    set_tests_properties(drop:${name} PROPERTIES ENVIRONMENT "OPENBLAS_CORETYPE=Prescott;OPENBLAS_NUM_THREADS=1")
  endfunction()
  # The swap keeps mass and momentum (to the engines' float rounding) and adds no energy beyond
  # E_S - E_F; no piece leaves faster than twice the impact's speed change (9.22 m/s) with local energy.
  drop_test(reference_hash 0 "\"engine\": \"bullet\".*\"fractured\": true.*\"hash\": \"${FRACTURE_REFERENCE_HASH}\""
    BOUNDS "mass_rel_error<=1e-6,momentum_rel_error<=1e-6,max_swap_energy_excess<=1e-5,max_piece_speed<=18.44,dissipated_energy>=0,insert_latency_steps<=3")
  drop_test(reference_hash_thesis_rules 0 "\"fractured\": true.*\"hash\": \"${FRACTURE_REFERENCE_HASH_THESIS_RULES}\"" --piece-speeds global --crack-energy total --contact-share engine --height 2)
  # CHOLMOD's BLAS runs on one thread whatever OPENBLAS_NUM_THREADS says (solve/blas_threads.hpp):
  # before, two BLAS threads gave other pieces.
  drop_test(reference_hash_blas_threads 0 "\"fractured\": true.*\"hash\": \"${FRACTURE_REFERENCE_HASH}\"")
  set_tests_properties(drop:reference_hash_blas_threads PROPERTIES ENVIRONMENT "OPENBLAS_CORETYPE=Prescott;OPENBLAS_NUM_THREADS=2")
  drop_test(gentle_drop 0 "\"fractured\": false.*\"pieces\": 1," --height 0.02 --seconds 1 --tets 2000)
  drop_test(unknown_material 2 "\"error\": \"unknown material 'cheese'" --material cheese)
  drop_test(open_mesh 2 "\"error\": \".*stanford-bunny.obj.* is open" --mesh ${FRACTURE_TEST_DATA_DIR}/stanford-bunny.obj)
  drop_test(missing_mesh 2 "\"error\": \".*no-such.obj" --mesh ${CMAKE_CURRENT_BINARY_DIR}/no-such.obj)
  drop_test(bad_dt 2 "\"error\": \"--dt" --dt 0)
  drop_test(bad_engine 2 "\"error\": \"engine 'havok'" --engine havok)
  drop_test(bad_option 2 "\"error\": \"command line" --height tall)
  # --render: pictures of a small drop (drop:render writes them, drop:pictures reads them back);
  # rendering the reference drop leaves its pinned hash unchanged.
  get_target_property(_drop_defs drop_benchmark COMPILE_DEFINITIONS)
  if("DROP_HAS_RENDER=1" IN_LIST _drop_defs)
    set(_render_dir ${CMAKE_CURRENT_BINARY_DIR}/drop_render)
    drop_test(render 0 "\"fractured\": true" --tets 2000 --height 6 --seconds 1.6 --render ${_render_dir} --render-size 640 360)
    set_tests_properties(drop:render PROPERTIES FIXTURES_SETUP drop_render)
    add_executable(drop_pictures_tests render/test_drop_pictures.cpp $<TARGET_OBJECTS:fracture_catch_main>)
    target_link_libraries(drop_pictures_tests PRIVATE Catch2::Catch2)
    target_compile_definitions(drop_pictures_tests PRIVATE DROP_RENDER_DIR="${_render_dir}")
    if("DROP_HAS_GLTF=1" IN_LIST _drop_defs)
      target_compile_definitions(drop_pictures_tests PRIVATE DROP_RENDER_GLTF=1)
    endif()
    add_test(NAME drop:pictures COMMAND drop_pictures_tests --warn NoTests)
    set_tests_properties(drop:pictures PROPERTIES FIXTURES_REQUIRED drop_render)
    drop_test(reference_hash_rendered 0 "\"fractured\": true.*\"hash\": \"${FRACTURE_REFERENCE_HASH}\"" --render ${CMAKE_CURRENT_BINARY_DIR}/drop_render_reference --render-size 320 180)
  endif()
endif()

# The README's examples build, run, and break their glass cow.
foreach(example hello_bullet hello_ode)
  if(TARGET ${example})
    # The exit status counts too (a sanitizer report after the line must fail the test).
    add_test(NAME example:${example} COMMAND ${CMAKE_COMMAND} "-DCOMMAND=$<TARGET_FILE:${example}>" -DEXPECT_RC=0
      "-DEXPECT_OUTPUT=broke into [0-9]+ pieces" -P ${CMAKE_CURRENT_SOURCE_DIR}/tools/expect_output.cmake)
    set_tests_properties(example:${example} PROPERTIES TIMEOUT ${FRACTURE_TEST_TIMEOUT})
  endif()
endforeach()
