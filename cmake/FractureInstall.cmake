# Install rules: headers, one export set per component, config + version files, so that
#   find_package(fracture CONFIG REQUIRED [COMPONENTS cholmod openvdb bullet ode])
# gives fracture::fracture and the requested components.
include(CMakePackageConfigHelpers)
set(FRACTURE_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/fracture")

install(DIRECTORY include/fracture DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS fracture EXPORT fracture-targets)
install(EXPORT fracture-targets NAMESPACE fracture:: DESTINATION ${FRACTURE_CMAKE_DIR})
foreach(component IN LISTS FRACTURE_COMPONENTS)
  if(EXISTS "${PROJECT_SOURCE_DIR}/adapters/${component}/include")  # a compiled adapter: its headers too
    install(DIRECTORY adapters/${component}/include/fracture DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
  install(TARGETS fracture_${component} EXPORT fracture-${component}-targets)
  install(EXPORT fracture-${component}-targets NAMESPACE fracture:: DESTINATION ${FRACTURE_CMAKE_DIR})
endforeach()

configure_package_config_file(cmake/fracture-config.cmake.in
  "${CMAKE_CURRENT_BINARY_DIR}/fracture-config.cmake" INSTALL_DESTINATION ${FRACTURE_CMAKE_DIR})
write_basic_package_version_file("${CMAKE_CURRENT_BINARY_DIR}/fracture-config-version.cmake"
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES
  "${CMAKE_CURRENT_BINARY_DIR}/fracture-config.cmake"
  "${CMAKE_CURRENT_BINARY_DIR}/fracture-config-version.cmake"
  cmake/FractureFindCHOLMOD.cmake cmake/FractureFindOpenVDB.cmake cmake/FractureFindEngines.cmake
  DESTINATION ${FRACTURE_CMAKE_DIR})
