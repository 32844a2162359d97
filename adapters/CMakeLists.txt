# Each adapter directory defines fracture_<engine> (alias fracture::<engine>, EXPORT_NAME
# <engine>) and appends <engine> to FRACTURE_COMPONENTS in the parent scope.
if(FRACTURE_HAVE_BULLET AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/bullet/CMakeLists.txt)
  add_subdirectory(bullet)
endif()
if(FRACTURE_HAVE_ODE AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ode/CMakeLists.txt)
  add_subdirectory(ode)
endif()
set(FRACTURE_COMPONENTS ${FRACTURE_COMPONENTS} PARENT_SCOPE)
