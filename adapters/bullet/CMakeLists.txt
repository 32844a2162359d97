# fracture::bullet: fracture::World on a btDiscreteDynamicsWorld (Bullet 3, float or double).
add_library(fracture_bullet STATIC
  src/bullet_world.cpp
  src/convex_shape.cpp
)
add_library(fracture::bullet ALIAS fracture_bullet)
set_target_properties(fracture_bullet PROPERTIES EXPORT_NAME bullet)
target_include_directories(fracture_bullet PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fracture_bullet PUBLIC fracture::fracture fracture_detail::Bullet)
target_compile_features(fracture_bullet PUBLIC cxx_std_17)

# Every translation unit that sees a Bullet header must agree on btScalar. bullet-float64's
# pkg-config cflags carry -DBT_USE_DOUBLE_PRECISION; add it PUBLIC if that ever stops being so.
# The private byte count lets bullet_world.cpp check what it was compiled with.
if(FRACTURE_BULLET_DOUBLE)
  get_target_property(_fracture_bt_options PkgConfig::FRACTURE_PC_BULLET INTERFACE_COMPILE_OPTIONS)
  get_target_property(_fracture_bt_defs PkgConfig::FRACTURE_PC_BULLET INTERFACE_COMPILE_DEFINITIONS)
  if(NOT "${_fracture_bt_options};${_fracture_bt_defs}" MATCHES "BT_USE_DOUBLE_PRECISION")
    target_compile_definitions(fracture_bullet PUBLIC BT_USE_DOUBLE_PRECISION)
  endif()
  target_compile_definitions(fracture_bullet PRIVATE FRACTURE_BULLET_SCALAR_BYTES=8)
else()
  target_compile_definitions(fracture_bullet PRIVATE FRACTURE_BULLET_SCALAR_BYTES=4)
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(fracture_bullet PRIVATE -Wall -Wextra)
endif()

list(APPEND FRACTURE_COMPONENTS bullet)
set(FRACTURE_COMPONENTS ${FRACTURE_COMPONENTS} PARENT_SCOPE)
