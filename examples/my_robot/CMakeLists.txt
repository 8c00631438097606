# A user's project: find the installed pcdgen, generate the robot's controller at build time,
# and link it like any library.
cmake_minimum_required(VERSION 3.25)
project(my_robot_controller LANGUAGES CXX)

find_package(pcdgen 0.1 REQUIRED)

pcdgen_add_system(my_robot_model ${CMAKE_CURRENT_SOURCE_DIR}/my_robot.yaml)

add_executable(my_robot_controller main.cpp)
target_link_libraries(my_robot_controller PRIVATE my_robot_model)
target_compile_options(my_robot_controller PRIVATE -Wall -Wextra -Wpedantic -Werror)
