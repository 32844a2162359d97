# libFuzzer targets (FRACTURE_BUILD_FUZZERS=ON; Clang only): one per reader and one for the
# partition + split + pieces pipeline. scripts/fuzz.sh configures build-fuzz and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "fracture: FRACTURE_BUILD_FUZZERS needs Clang (libFuzzer); configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(FRACTURE_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer
    CACHE STRING "Compile and link flags of the fuzz targets")
set(FRACTURE_FUZZ_TARGETS fuzz_obj fuzz_vtk fuzz_gmsh fuzz_tetgen fuzz_read_tet_mesh fuzz_pieces)
foreach(target IN LISTS FRACTURE_FUZZ_TARGETS)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE fracture::fracture)
  target_compile_options(${target} PRIVATE ${FRACTURE_FUZZ_FLAGS} -g)
  target_link_options(${target} PRIVATE ${FRACTURE_FUZZ_FLAGS})
endforeach()
# tinyobjloader's parser compiled into the OBJ target, instrumented (Debian's shared library is not,
# so libFuzzer would see no coverage inside it). The executable's copy takes precedence.
target_compile_definitions(fuzz_obj PRIVATE TINYOBJLOADER_IMPLEMENTATION)
