# fracture::ode: fracture::World on an ODE dWorldID + dSpaceID (double precision).
# The convex hull of each part comes from Bullet's btConvexHullComputer (LinearMath only, linked
# privately: ODE users get no Bullet headers). Only the hull's topology is used; the vertices are
# the caller's own double-precision points (original_vertex_index), so float LinearMath suffices.
find_path(FRACTURE_LINEARMATH_INCLUDE_DIR LinearMath/btConvexHullComputer.h PATH_SUFFIXES bullet)
find_library(FRACTURE_LINEARMATH_LIBRARY NAMES LinearMath)
if(NOT FRACTURE_LINEARMATH_INCLUDE_DIR OR NOT FRACTURE_LINEARMATH_LIBRARY)
  if(FRACTURE_REQUIRE_ALL_BACKENDS)
    message(FATAL_ERROR "fracture: the ODE adapter needs Bullet's LinearMath (libbullet-dev) for convex hulls")
  endif()
  message(STATUS "fracture: Bullet's LinearMath not found; fracture::ode not built")
  return()
endif()

add_library(fracture_ode STATIC
  src/ode_world.cpp
  src/convex_polyhedron.cpp
  src/convex_contact.cpp)
add_library(fracture::ode ALIAS fracture_ode)
set_target_properties(fracture_ode PROPERTIES EXPORT_NAME ode POSITION_INDEPENDENT_CODE ON)
target_include_directories(fracture_ode PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(fracture_ode PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../common)  # check_hull.hpp
target_include_directories(fracture_ode PRIVATE ${FRACTURE_LINEARMATH_INCLUDE_DIR})
target_link_libraries(fracture_ode PUBLIC fracture::fracture fracture_detail::ODE
  PRIVATE ${FRACTURE_LINEARMATH_LIBRARY})
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fracture_ode PRIVATE -Wall -Wextra)
endif()

list(APPEND FRACTURE_COMPONENTS ode)
set(FRACTURE_COMPONENTS ${FRACTURE_COMPONENTS} PARENT_SCOPE)
