# Speed against accuracy (issue 7): resolution x solve mode x backend, and the piece-count spread
# over seeds against resolution. Writes bench/results/accuracy*.csv (see bench/results/accuracy.md).
if(TARGET fracture::openvdb)
  fracture_add_bench(bench_accuracy bench_accuracy.cpp)
  target_link_libraries(bench_accuracy PRIVATE fracture::openvdb)
  if(TARGET fracture::cholmod)
    target_link_libraries(bench_accuracy PRIVATE fracture::cholmod)
  endif()
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bench_accuracy PRIVATE -Wall -Wextra)
  endif()
  # Next to the other benchmarks: build/bench/bench_accuracy.
  set_target_properties(bench_accuracy PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bench)
endif()
