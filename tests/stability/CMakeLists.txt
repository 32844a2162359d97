# The stability suite (issue 8): for each place where a naive method fails, a test asserting the
# naive method's failure and the library's correct behaviour. Each file stays well under a
# minute in Release.

# FEM stage: large rotations, inverted tets, point loads, volumetric locking.
fracture_add_test_executable(fracture_tests_stability_fem test_fem_stability.cpp)
target_link_libraries(fracture_tests_stability_fem PRIVATE fracture::fracture)
target_include_directories(fracture_tests_stability_fem PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
if(TARGET fracture::cholmod)
  target_link_libraries(fracture_tests_stability_fem PRIVATE fracture::cholmod)
endif()

# Fracture core on a real mesh: contact time against dt, slivers, tiny debris, the points budget.
if(TARGET fracture::openvdb)
  fracture_add_test_executable(fracture_tests_stability_fracture test_fracture_stability.cpp)
  target_link_libraries(fracture_tests_stability_fracture PRIVATE fracture::openvdb)
  if(TARGET fracture::cholmod)
    target_link_libraries(fracture_tests_stability_fracture PRIVATE fracture::cholmod)
  endif()
endif()

# In the engines (drop_scene: every engine built in): contact time against dt, budgets, stacks.
if(TARGET drop_scene)
  fracture_add_test_executable(fracture_tests_stability_engine test_engine_stability.cpp)
  target_link_libraries(fracture_tests_stability_engine PRIVATE drop_scene)
endif()
