# fracture::ode: fracture::World on an ODE dWorldID + dSpaceID (double precision).
# The convex hull of each part comes from the core's adapter kit (Qhull, through fracture::fracture):
# no Bullet library is needed.
add_library(fracture_ode STATIC
  src/ode_world.cpp
  src/convex_polyhedron.cpp
  src/convex_contact.cpp)
add_library(fracture::ode ALIAS fracture_ode)
set_target_properties(fracture_ode PROPERTIES EXPORT_NAME ode POSITION_INDEPENDENT_CODE ON)
target_include_directories(fracture_ode PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fracture_ode PUBLIC fracture::fracture fracture_detail::ODE)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fracture_ode PRIVATE -Wall -Wextra)
endif()

list(APPEND FRACTURE_COMPONENTS ode)
set(FRACTURE_COMPONENTS ${FRACTURE_COMPONENTS} PARENT_SCOPE)
