# fracture_tool: the command-line entry point (mesh, and later solve/impact/fracture).
find_package(CLI11 CONFIG REQUIRED)

if(TARGET fracture::openvdb)
  add_executable(fracture_tool
    fracture_tool/main.cpp
    fracture_tool/mesh_command.cpp
    fracture_tool/solve_command.cpp
    fracture_tool/impact_command.cpp
    fracture_tool/fracture_command.cpp)
  target_include_directories(fracture_tool PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(fracture_tool PROPERTIES UNITY_BUILD ${FRACTURE_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(fracture_tool PRIVATE fracture::openvdb CLI11::CLI11)
  fracture_use_compiled(fracture_tool PRIVATE)
  # The tool factors with CHOLMOD when it is available (its Supernodal module is GPL; the
  # library itself never requires it).
  if(TARGET fracture::cholmod)
    target_link_libraries(fracture_tool PRIVATE fracture::cholmod)
  endif()
  target_compile_definitions(fracture_tool PRIVATE FRACTURE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(fracture_tool PRIVATE -Wall -Wextra -Wpedantic)
  endif()
  if(FRACTURE_INSTALL)
    install(TARGETS fracture_tool RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
else()
  message(STATUS "fracture: fracture_tool needs OpenVDB; not built")
endif()

# drop_benchmark: the headless drop, the project's main job. Needs the mesher and an engine.
# The drop itself (drop_scene) is a library, so the conformance tests run the same drops.
if(TARGET fracture::openvdb AND (TARGET fracture::bullet OR TARGET fracture::ode))
  set(_drop_obj "${PROJECT_SOURCE_DIR}/assets/spot.obj")
  file(READ ${_drop_obj} DROP_EMBEDDED_OBJ)
  configure_file(drop_benchmark/embedded_mesh.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_mesh.cpp @ONLY)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_drop_obj})
  add_library(drop_scene STATIC
    drop_benchmark/drop.cpp drop_benchmark/sweep.cpp drop_benchmark/engine_scene.cpp ${CMAKE_CURRENT_BINARY_DIR}/embedded_mesh.cpp)
  target_include_directories(drop_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/drop_benchmark)
  set_target_properties(drop_scene PROPERTIES UNITY_BUILD ${FRACTURE_UNITY_BUILD} UNITY_BUILD_BATCH_SIZE 0)
  target_link_libraries(drop_scene PUBLIC fracture::openvdb)
  fracture_use_compiled(drop_scene PUBLIC)
  if(TARGET fracture::cholmod)
    target_link_libraries(drop_scene PUBLIC fracture::cholmod)
  endif()
  # Every engine adapter built in: drop_benchmark/engine_scene.cpp has one table entry per
  # DROP_HAS_<ENGINE> (docs/engine_contract.md).
  foreach(engine bullet ode)
    if(TARGET fracture::${engine})
      string(TOUPPER ${engine} _engine_upper)
      target_link_libraries(drop_scene PUBLIC fracture::${engine})
      target_compile_definitions(drop_scene PRIVATE DROP_HAS_${_engine_upper}=1)
    endif()
  endforeach()
  add_executable(drop_benchmark drop_benchmark/main.cpp)
  target_link_libraries(drop_benchmark PRIVATE drop_scene CLI11::CLI11)
  # --render: a software renderer writing PNG (stb_image_write from libstb-dev, zlib) and, with
  # tinygltf (libtinygltf-dev), the same scenes as .glb.
  find_path(DROP_STB_INCLUDE_DIR stb/stb_image_write.h)
  find_package(ZLIB QUIET)
  find_package(TinyGLTF CONFIG QUIET)
  if(DROP_STB_INCLUDE_DIR AND ZLIB_FOUND)
    target_sources(drop_benchmark PRIVATE drop_benchmark/render.cpp drop_benchmark/render_frames.cpp drop_benchmark/render_png.cpp)
    target_include_directories(drop_benchmark PRIVATE ${DROP_STB_INCLUDE_DIR})
    target_link_libraries(drop_benchmark PRIVATE ZLIB::ZLIB)
    target_compile_definitions(drop_benchmark PRIVATE DROP_HAS_RENDER=1)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      set_source_files_properties(drop_benchmark/render_png.cpp PROPERTIES COMPILE_OPTIONS "-w")  # stb's own warnings
    endif()
    if(TARGET TinyGLTF::TinyGLTF)
      target_sources(drop_benchmark PRIVATE drop_benchmark/render_gltf.cpp)
      target_link_libraries(drop_benchmark PRIVATE TinyGLTF::TinyGLTF)
      target_compile_definitions(drop_benchmark PRIVATE DROP_HAS_GLTF=1)
    elseif(FRACTURE_REQUIRE_ALL_BACKENDS)
      message(FATAL_ERROR "fracture: drop_benchmark --render needs tinygltf for its .glb (libtinygltf-dev)")
    else()
      message(STATUS "fracture: drop_benchmark --render writes no glTF (tinygltf not found: libtinygltf-dev)")
    endif()
  elseif(FRACTURE_REQUIRE_ALL_BACKENDS)
    message(FATAL_ERROR "fracture: drop_benchmark --render needs stb_image_write and zlib (libstb-dev, zlib1g-dev)")
  else()
    message(STATUS "fracture: drop_benchmark built without --render (needs libstb-dev and zlib1g-dev)")
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(drop_scene PRIVATE -Wall -Wextra)
    target_compile_options(drop_benchmark PRIVATE -Wall -Wextra)
  endif()
  if(FRACTURE_INSTALL)
    install(TARGETS drop_benchmark RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()

# hello_bullet: the shortest honest program that makes a Bullet world breakable (README).
if(TARGET fracture::openvdb AND TARGET fracture::bullet)
  add_executable(hello_bullet hello_bullet/main.cpp)
  target_link_libraries(hello_bullet PRIVATE fracture::bullet fracture::openvdb)
  fracture_use_compiled(hello_bullet PRIVATE)
  target_compile_definitions(hello_bullet PRIVATE FRACTURE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
endif()

# hello_ode: the same with the user's own ODE world and near callback (README).
if(TARGET fracture::openvdb AND TARGET fracture::ode)
  add_executable(hello_ode hello_ode/main.cpp)
  target_link_libraries(hello_ode PRIVATE fracture::ode fracture::openvdb)
  fracture_use_compiled(hello_ode PRIVATE)
  target_compile_definitions(hello_ode PRIVATE FRACTURE_ASSETS_DIR="${PROJECT_SOURCE_DIR}/assets")
endif()
