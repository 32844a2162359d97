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
# ... and they link fracture::compiled, which compiles the double pipeline once for all of them.
option(FRACTURE_COMPILED "Build fracture::compiled (the double pipeline compiled once) and link the project's tests and tools to it" ${FRACTURE_TOP_LEVEL})

list(APPEND CMAKE_MODULE_PATH "${CMAKE_CURRENT_SOURCE_DIR}/cmake")
include(FractureDependencies)
include(FractureSanitize)   # FRACTURE_SANITIZE=ON|address,undefined|...: must precede every target

# --- core: header-only, C++17, Eigen + tinyobjloader + Qhull (libqhull_r) -------------------
add_library(fracture INTERFACE)
add_library(fracture::fracture ALIAS fracture)
target_compile_features(fracture INTERFACE cxx_std_17)
target_include_directories(fracture INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(fracture INTERFACE Eigen3::Eigen tinyobjloader::tinyobjloader Qhull::qhull_r)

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
# fracture::compiled: the double pipeline compiled once (include/fracture/detail/compiled_lib.hpp)
# instead of in every file that includes it. It builds with every component this build has, and
# passes them on, so FRACTURE_HAS_CHOLMOD is the same in the library and in its users' files.
if(FRACTURE_COMPILED)
  add_library(fracture_compiled STATIC src/compiled_mesh.cpp src/compiled_fem.cpp src/compiled_fracture.cpp src/compiled_system.cpp)
  add_library(fracture::compiled ALIAS fracture_compiled)
  set_target_properties(fracture_compiled PROPERTIES EXPORT_NAME compiled)
  target_link_libraries(fracture_compiled PUBLIC fracture)
  target_compile_definitions(fracture_compiled PUBLIC FRACTURE_COMPILED_LIB=1)
  set(FRACTURE_COMPILED_WITH "")  # its components, which an installed fracture::compiled needs too
  foreach(component cholmod openvdb)
    if(TARGET fracture_${component})
      target_link_libraries(fracture_compiled PUBLIC fracture_${component})
      list(APPEND FRACTURE_COMPILED_WITH ${component})
    endif()
  endforeach()
  if(TARGET fracture_openvdb)
    target_sources(fracture_compiled PRIVATE src/compiled_openvdb.cpp)
  endif()
  list(APPEND FRACTURE_COMPONENTS compiled)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(fracture_compiled PRIVATE -Wall -Wextra -Wpedantic)
  endif()
endif()
# The project's own tests, tools and benchmarks link fracture::compiled when it is built.
function(fracture_use_compiled target)
  if(TARGET fracture_compiled)
    target_link_libraries(${target} ${ARGN} fracture_compiled)
  endif()
endfunction()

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
