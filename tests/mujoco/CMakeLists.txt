# The generated controllers against MuJoCo (runtime/pcdgen/mujoco_plant.hpp, docs/physics.md):
# each MJCF's mechanics against its spec, its free motion's slip, and the closed loops.
# Debian's mujocoConfig.cmake names a qhull include directory the package does not install, so the
# library and its header are found directly.
find_library(MUJOCO_LIBRARY mujoco REQUIRED)
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h REQUIRED)
function(mujoco_plant_test name)
  add_executable(${name} ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/generated ${MUJOCO_INCLUDE_DIR})
  target_link_libraries(${name} PRIVATE pcdgen::runtime ${MUJOCO_LIBRARY} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE PCDGEN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic -Werror)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()
mujoco_plant_test(mujoco_coin_test coin_plant_test.cpp)
mujoco_plant_test(mujoco_wmr_test wmr_plant_test.cpp)
mujoco_plant_test(mujoco_hopping_test hopping_plant_test.cpp)
mujoco_plant_test(mujoco_wmr_team_test wmr_team_plant_test.cpp)
mujoco_plant_test(mujoco_wmr_static_normals_test wmr_static_normals_test.cpp)

# pcdgen simulate --plant mujoco end to end (compiles one simulator into a private cache).
add_test(NAME simulate_mujoco_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/simulate_mujoco_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(simulate_mujoco_cli PROPERTIES TIMEOUT 600)

# The clearance columns and summary of a --plant mujoco run (the coin around its posts).
add_test(NAME obstacles_mujoco_cli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/obstacles_mujoco_cli_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})
set_tests_properties(obstacles_mujoco_cli PROPERTIES TIMEOUT 600)
