# FRACTURE_SANITIZE: build everything of this project (library users, tests, examples, benchmarks,
# adapters) with the given sanitizers. ON means address,undefined. Any undefined behaviour aborts
# (-fno-sanitize-recover), so a finding fails its test instead of scrolling past in a log.
#   cmake -B build-asan -DFRACTURE_SANITIZE=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo
# Third-party libraries (Bullet, ODE, OpenVDB, CHOLMOD) come from Debian uninstrumented; their
# calls are still checked by ASan's interceptors (malloc/free, memcpy, ...).
set(FRACTURE_SANITIZE "" CACHE STRING
  "Sanitizers for every target of this project: OFF, ON (= address,undefined) or a -fsanitize= list")
if(FRACTURE_SANITIZE)
  if(FRACTURE_SANITIZE STREQUAL "ON" OR FRACTURE_SANITIZE STREQUAL "1" OR FRACTURE_SANITIZE STREQUAL "TRUE")
    set(_fracture_sanitizers "address,undefined")
  else()
    set(_fracture_sanitizers "${FRACTURE_SANITIZE}")
  endif()
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    message(FATAL_ERROR "fracture: FRACTURE_SANITIZE needs GCC or Clang (have ${CMAKE_CXX_COMPILER_ID})")
  endif()
  set(_fracture_sanitize_flags -fsanitize=${_fracture_sanitizers} -fno-omit-frame-pointer)
  if(_fracture_sanitizers MATCHES "undefined")
    list(APPEND _fracture_sanitize_flags -fno-sanitize-recover=undefined)
  endif()
  # Directory-wide from the top CMakeLists.txt: every target defined after this line.
  add_compile_options(${_fracture_sanitize_flags})
  add_link_options(-fsanitize=${_fracture_sanitizers})
  message(STATUS "fracture: sanitizers: ${_fracture_sanitizers}")
endif()
