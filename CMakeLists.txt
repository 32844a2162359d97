cmake_minimum_required(VERSION 3.18)
file(STRINGS include/fracture/version.hpp _fracture_version REGEX "FRACTURE_VERSION_STRING")
string(REGEX MATCH "[0-9]+\\.[0-9]+\\.[0-9]+" _fracture_version "${_fracture_version}")
project(fracture VERSION ${_fracture_version} LANGUAGES CXX
        DESCRIPTION "Header-only FEM-driven brittle fracture for game and simulation engines")

if(CMAKE_CURRENT_SOURCE_DIR STREQUAL CMAKE_SOURCE_DIR)
  set(FRACTURE_TOP_LEVEL ON)
else()
  set(FRACTURE_TOP_LEVEL OFF)
endif()

option(FRACTURE_BUILD_TESTS "Build the Catch2 test suite" ${FRACTURE_TOP_LEVEL})
option(FRACTURE_BUILD_EXAMPLES "Build fracture_tool and the examples" ${FRACTURE_TOP_LEVEL})
option(FRACTURE_BUILD_BENCH "Build the benchmark executables" OFF)
option(FRACTURE_WITH_CHOLMOD "Provide fracture::cholmod (SuiteSparse CHOLMOD, GPL parts)" ON)
option(FRACTURE_WITH_OPENVDB "Provide fracture::openvdb (surface -> tet mesher)" ON)
option(FRACTURE_WITH_BULLET "Build the Bullet adapter fracture::bullet" ON)
option(FRACTURE_BULLET_DOUBLE "Use Bullet's double-precision build (bullet-float64) instead of float" OFF)
option(FRACTURE_WITH_ODE "Build the ODE adapter fracture::ode" ON)
option(FRACTURE_REQUIRE_ALL_BACKENDS "A missing optional dependency is a configure error" OFF)
option(FRACTURE_INSTALL "Generate the install rules" ${FRACTURE_TOP_LEVEL})
option(FRACTURE_BUILD_FUZZERS "Build the libFuzzer targets in fuzz/ (needs Clang)" OFF)
# The headers instantiate the whole pipeline in every file that uses it, and parsing OpenVDB,
# Boost and Eigen alone takes ~25 s a file: the project's multi-file test executables and tools
# build as one file each (CMake unity build), so each pays that once.
option(FRACTURE_UNITY_BUILD "Build the project's own multi-file tests and tools as unity builds" ${FRACTURE_TOP_LEVEL})

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FractureDependencies)
include(FractureSanitize)   # FRACTURE_SANITIZE=ON|address,undefined|...: must precede every target

# --- core: header-only, C++17, Eigen + tinyobjloader ---------------------------------------
add_library(fracture INTERFACE)
add_library(fracture::fracture ALIAS fracture)
target_compile_features(fracture INTERFACE cxx_std_17)
target_include_directories(fracture INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fracture INTERFACE Eigen3::Eigen tinyobjloader::tinyobjloader)

# --- optional components --------------------------------------------------------------------
set(FRACTURE_COMPONENTS "")
if(FRACTURE_HAVE_CHOLMOD)
  add_library(fracture_cholmod INTERFACE)
  add_library(fracture::cholmod ALIAS fracture_cholmod)
  set_target_properties(fracture_cholmod PROPERTIES EXPORT_NAME cholmod)
  target_link_libraries(fracture_cholmod INTERFACE fracture fracture_detail::CHOLMOD)
  target_compile_definitions(fracture_cholmod INTERFACE FRACTURE_HAS_CHOLMOD=1)
  list(APPEND FRACTURE_COMPONENTS cholmod)
endif()
if(FRACTURE_HAVE_OPENVDB)
  add_library(fracture_openvdb INTERFACE)
  add_library(fracture::openvdb ALIAS fracture_openvdb)
  set_target_properties(fracture_openvdb PROPERTIES EXPORT_NAME openvdb)
  target_link_libraries(fracture_openvdb INTERFACE fracture OpenVDB::openvdb)
  target_compile_definitions(fracture_openvdb INTERFACE FRACTURE_HAS_OPENVDB=1)
  list(APPEND FRACTURE_COMPONENTS openvdb)
endif()
# Engine adapters: compiled libraries (fracture::bullet, fracture::ode), each in its directory.
add_subdirectory(adapters)

message(STATUS "fracture: components available: core ${FRACTURE_COMPONENTS}")

if(FRACTURE_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

if(FRACTURE_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(FRACTURE_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FRACTURE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(FRACTURE_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(FRACTURE_INSTALL)
  include(FractureInstall)
endif()
