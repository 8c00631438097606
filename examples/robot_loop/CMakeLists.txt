# A robot-shaped use of the installed package: a plant process (the robot's driver, emulated) and
# a controller process (pcdgen::ControlLoop) that talk over UNIX datagram sockets (README.md).
cmake_minimum_required(VERSION 3.25)
project(pcdgen_robot_loop LANGUAGES CXX)

find_package(pcdgen 0.1 REQUIRED)

# The robot: the 3-robot experiment of Sec. V-D by default; any spec works (the programs use only
# pcdgen's Model interface). ROBOT_LOOP_SYSTEM must be the spec's `system:` key.
set(ROBOT_LOOP_SPEC "${CMAKE_CURRENT_SOURCE_DIR}/../../systems/wmr_experiment3.yaml" CACHE FILEPATH "the robot's spec")
set(ROBOT_LOOP_SYSTEM "wmr_experiment3" CACHE STRING "the spec's system name")

# CONTROLLER_ONLY: Eigen and the header-only runtime, as on the robot (no JSON library).
pcdgen_add_system(robot_model "${ROBOT_LOOP_SPEC}" SYSTEM "${ROBOT_LOOP_SYSTEM}" CONTROLLER_ONLY)

foreach(program controller plant)
  add_executable(robot_loop_${program} ${program}.cpp)
  target_link_libraries(robot_loop_${program} PRIVATE robot_model)
  target_compile_definitions(robot_loop_${program} PRIVATE
    "ROBOT_LOOP_HEADER=\"${ROBOT_LOOP_SYSTEM}/${ROBOT_LOOP_SYSTEM}.hpp\""
    "ROBOT_LOOP_MODEL=pcdgen_sys_${ROBOT_LOOP_SYSTEM}::Model")
  target_compile_options(robot_loop_${program} PRIVATE -Wall -Wextra -Wpedantic -Werror)
endforeach()

# The datagram checks alone: every malformed kind refused for its reason (run by the ctest).
add_executable(robot_loop_datagram_check datagram_check.cpp)
target_compile_features(robot_loop_datagram_check PRIVATE cxx_std_20)
target_compile_options(robot_loop_datagram_check PRIVATE -Wall -Wextra -Wpedantic -Werror)
