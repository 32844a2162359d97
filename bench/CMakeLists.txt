# Benchmarks (Release): speed and memory of each stage. Not tests: they measure, never assert.
find_package(CLI11 CONFIG REQUIRED)

function(fracture_add_bench name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(${name} PRIVATE CLI11::CLI11)
  fracture_use_compiled(${name} PRIVATE)
  target_compile_definitions(${name} PRIVATE FRACTURE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
endfunction()

if(TARGET fracture::openvdb)
  fracture_add_bench(bench_mesh bench_mesh.cpp)
  target_link_libraries(bench_mesh PRIVATE fracture::openvdb)
endif()

if(TARGET fracture::openvdb)
  fracture_add_bench(bench_fem bench_fem.cpp)
  target_link_libraries(bench_fem PRIVATE fracture::openvdb)
  if(TARGET fracture::cholmod)
    target_link_libraries(bench_fem PRIVATE fracture::cholmod)
  endif()
endif()

# voro++ (Debian voro++-dev) ships no CMake or pkg-config files.
find_path(FRACTURE_VORO_INCLUDE_DIR voro++/voro++.hh)
find_library(FRACTURE_VORO_LIBRARY voro++)
if(TARGET fracture::openvdb AND FRACTURE_VORO_INCLUDE_DIR AND FRACTURE_VORO_LIBRARY)
  fracture_add_bench(bench_fracture bench_fracture.cpp)
  target_include_directories(bench_fracture PRIVATE ${FRACTURE_VORO_INCLUDE_DIR})
  target_link_libraries(bench_fracture PRIVATE fracture::openvdb ${FRACTURE_VORO_LIBRARY})
  if(TARGET fracture::cholmod)
    target_link_libraries(bench_fracture PRIVATE fracture::cholmod)
  endif()
elseif(FRACTURE_REQUIRE_ALL_BACKENDS)
  message(FATAL_ERROR "bench_fracture needs voro++ (voro++-dev)")
endif()

# bench_hulls: collision_hull (Qhull) against the Bullet adapter's shrink_hull, on real pieces.
if(TARGET fracture::openvdb AND TARGET fracture::bullet)
  fracture_add_bench(bench_hulls bench_hulls.cpp)
  target_link_libraries(bench_hulls PRIVATE fracture::openvdb fracture::bullet)
  if(TARGET fracture::cholmod)
    target_link_libraries(bench_hulls PRIVATE fracture::cholmod)
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bench_hulls PRIVATE -Wall -Wextra)
  endif()
endif()

# bench_rain: a rain of breakable bodies on the real engines (drop_scene: Bullet and/or ODE).
if(TARGET drop_scene)
  find_package(CLI11 CONFIG REQUIRED)
  add_executable(bench_rain bench_rain.cpp)
  target_link_libraries(bench_rain PRIVATE drop_scene CLI11::CLI11)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bench_rain PRIVATE -Wall -Wextra)
  endif()
endif()

# bench_insert: creating debris bodies from ready hulls and from point clouds, in both adapters.
if(TARGET fracture::bullet AND TARGET fracture::ode)
  add_executable(bench_insert bench_insert.cpp)
  target_link_libraries(bench_insert PRIVATE fracture::bullet fracture::ode CLI11::CLI11)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bench_insert PRIVATE -Wall -Wextra)
  endif()
endif()

# Speed against accuracy, and where methods fail (with the soak): one directory each.
add_subdirectory(accuracy)
add_subdirectory(failures)

# bench_page_faults: first-touch page faults against touching mapped memory again (warm_up's why).
if(UNIX)
  fracture_add_bench(bench_page_faults bench_page_faults.cpp)
endif()

# bench_length: mesh independence of the strength's stress, E_S and the pieces with a material length.
if(TARGET fracture::openvdb)
  fracture_add_bench(bench_length bench_length.cpp)
  target_link_libraries(bench_length PRIVATE fracture::openvdb)
  if(TARGET fracture::cholmod)
    target_link_libraries(bench_length PRIVATE fracture::cholmod)
  endif()
endif()
