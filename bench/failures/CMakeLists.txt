# Where methods fail, and the soak (issues 7 and 8).
if(TARGET drop_scene)
  # bench_failures: CSVs of chart 4 (bench/plot_failures.py): rotation, refinement, dt.
  fracture_add_bench(bench_failures bench_failures.cpp)
  target_link_libraries(bench_failures PRIVATE drop_scene)
  target_include_directories(bench_failures PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(bench_failures PRIVATE FRACTURE_RESULTS_DIR="${PROJECT_SOURCE_DIR}/bench/results")

  # bench_soak: consecutive drops with recursive fracture; memory, NaN, thread-independent hash.
  # Not in CI (a 1000-drop run takes tens of minutes); --drops makes a CI-sized run possible.
  fracture_add_bench(bench_soak bench_soak.cpp)
  target_link_libraries(bench_soak PRIVATE drop_scene)
  find_package(Threads REQUIRED)
  target_link_libraries(bench_soak PRIVATE Threads::Threads)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bench_failures PRIVATE -Wall -Wextra)
    target_compile_options(bench_soak PRIVATE -Wall -Wextra)
  endif()
endif()
