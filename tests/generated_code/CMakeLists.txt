# Tests of the committed generated/ sources: up to date, correct, allocation-free, warning-free.
add_test(NAME generated_up_to_date
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/check_up_to_date.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR})

# Spec names that are macros, keywords or generated names compile (-Werror, c++20 and gnu++20),
# keep their spelling in the name arrays and simulate.
add_test(NAME hostile_names
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/hostile_names_test.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR}
          ${CMAKE_CXX_COMPILER} ${EIGEN3_INCLUDE_DIR})
set_tests_properties(hostile_names PROPERTIES TIMEOUT 600)

set(PCDGEN_STRICT_FLAGS -Wall -Wextra -Wpedantic -Werror)
# system_dynamics_test.cpp compiled against one generated header, found under `include_dir`.
function(generated_system_test target system include_dir prefix)
  add_executable(${target} system_dynamics_test.cpp ${ARGN})
  target_include_directories(${target} PRIVATE ${include_dir})
  target_link_libraries(${target} PRIVATE pcdgen::runtime GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    PCDGEN_SYSTEM_HEADER="${system}/${system}.hpp" PCDGEN_SYSTEM_NAMESPACE=pcdgen_sys_${system})
  target_compile_options(${target} PRIVATE ${PCDGEN_STRICT_FLAGS})
  gtest_discover_tests(${target} TEST_PREFIX "${prefix}." DISCOVERY_TIMEOUT 60)
endfunction()

# PCDGEN_ALL_GENERATED_CODE_TESTS=OFF (the sanitized CI build): the vertical coin, the runtime's
# actuator model and its fault reports only. The tests below compile Eigen-heavy generated code
# and take most of a full build; the generated code is the user's program, and its other tests run
# in the Release build.
set(generated_systems hopping_robot vertical_coin wmr wmr_formation4 wmr_experiment3)
if(NOT PCDGEN_ALL_GENERATED_CODE_TESTS)
  set(generated_systems vertical_coin)
endif()
foreach(system ${generated_systems})
  generated_system_test(generated_${system}_test ${system} ${PROJECT_SOURCE_DIR}/generated ${system})
endforeach()

if(PCDGEN_ALL_GENERATED_CODE_TESTS)
# The same tests on the runtime's general paths: the allocation factorised at run time (LU for a
# square SᵀB), the path systems take whose SᵀB does not split into small blocks, and v̇ solved by
# the runtime from the stored terms, the path of systems whose Hs or Hr is not diagonal; and the
# formation's bodies unrolled agent by agent instead of one agent's terms in a loop.
foreach(system vertical_coin wmr_formation4)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/factorised)
  add_custom_command(OUTPUT ${dir}/${system}/${system}.hpp
    COMMAND $<TARGET_FILE:pcdgen> generate ${PROJECT_SOURCE_DIR}/systems/${system}.yaml -o ${dir}
            --factorised-allocation --solved-dynamics --unrolled-agents --quiet
    DEPENDS pcdgen ${PROJECT_SOURCE_DIR}/systems/${system}.yaml ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache)
  generated_system_test(generated_${system}_factorised_test ${system} ${dir} ${system}_factorised
                        ${dir}/${system}/${system}.hpp)
endforeach()

add_executable(generated_allocation_test allocation_test.cpp)
target_include_directories(generated_allocation_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(generated_allocation_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(generated_allocation_test PRIVATE ${PCDGEN_STRICT_FLAGS})
gtest_discover_tests(generated_allocation_test DISCOVERY_TIMEOUT 60)

add_executable(paper_scenarios_test paper_scenarios_test.cpp theorem3_checks.hpp)
target_include_directories(paper_scenarios_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(paper_scenarios_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(paper_scenarios_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(paper_scenarios_test DISCOVERY_TIMEOUT 60)

endif()

# The runtime's actuator model on its own (runtime/pcdgen/actuators.hpp).
add_executable(actuators_test actuators_test.cpp)
target_link_libraries(actuators_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(actuators_test PRIVATE ${PCDGEN_STRICT_FLAGS})
gtest_discover_tests(actuators_test DISCOVERY_TIMEOUT 60)

# The runtime's products by pattern-stored matrices, against entry-by-entry and dense products.
add_executable(pattern_products_test pattern_products_test.cpp)
target_link_libraries(pattern_products_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(pattern_products_test PRIVATE ${PCDGEN_STRICT_FLAGS})
gtest_discover_tests(pattern_products_test DISCOVERY_TIMEOUT 60)

# The rotation of the angles' sin and cos to an RK4 stage (runtime/pcdgen/angles.hpp).
add_executable(angles_test angles_test.cpp)
target_link_libraries(angles_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(angles_test PRIVATE ${PCDGEN_STRICT_FLAGS})
gtest_discover_tests(angles_test DISCOVERY_TIMEOUT 60)

# The runtime's minimum-norm least squares and the supervisor's distances built on it.
add_executable(least_squares_test least_squares_test.cpp)
target_include_directories(least_squares_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(least_squares_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(least_squares_test PRIVATE ${PCDGEN_STRICT_FLAGS})
gtest_discover_tests(least_squares_test DISCOVERY_TIMEOUT 60)

# The deployable controller (runtime/pcdgen/controller.hpp): a user's loop against the simulator,
# the statuses of bad measurements.
add_executable(controller_test controller_test.cpp)
target_include_directories(controller_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(controller_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(controller_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(controller_test DISCOVERY_TIMEOUT 60)

# The controller alone: only Eigen and the generated header, -fno-exceptions -fno-rtti, no
# simulator, CSV or JSON header among what it includes (checked from the compiler's -H list).
add_test(NAME controller_freestanding
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/controller_freestanding_test.sh ${CMAKE_CXX_COMPILER}
          ${PROJECT_SOURCE_DIR} ${EIGEN3_INCLUDE_DIR})

# The simulator program (runtime/pcdgen/simulator_main.hpp): options, JSON, exit status.
add_executable(simulator_main_test simulator_main_test.cpp)
target_include_directories(simulator_main_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(simulator_main_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(simulator_main_test PRIVATE ${PCDGEN_STRICT_FLAGS})
gtest_discover_tests(simulator_main_test DISCOVERY_TIMEOUT 60)

if(PCDGEN_ALL_GENERATED_CODE_TESTS)
# The same tests on systems not in the paper (specs/invented/), generated at build time: the coin
# with an axle spring and a steering linkage mixes the given sin and cos of its angles with sines
# of other arguments (Model::angles).
foreach(system coin_linkage)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/invented)
  set(spec ${CMAKE_CURRENT_SOURCE_DIR}/specs/invented/${system}.yaml)
  add_custom_command(OUTPUT ${dir}/${system}/${system}.hpp
    COMMAND $<TARGET_FILE:pcdgen> generate ${spec} -o ${dir} --quiet
    DEPENDS pcdgen ${spec} ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache)
  generated_system_test(generated_${system}_test ${system} ${dir} ${system} ${dir}/${system}/${system}.hpp)
endforeach()

# A closed loop through tight actuators: the spec is generated at build time, like the factorised
# headers above.
set(actuated_dir ${CMAKE_CURRENT_BINARY_DIR}/actuated)
set(actuated_spec ${CMAKE_CURRENT_SOURCE_DIR}/specs/vertical_coin_actuated.yaml)
add_custom_command(OUTPUT ${actuated_dir}/vertical_coin_actuated/vertical_coin_actuated.hpp
  COMMAND $<TARGET_FILE:pcdgen> generate ${actuated_spec} -o ${actuated_dir} --quiet
  DEPENDS pcdgen ${actuated_spec} ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache)
add_executable(actuated_closed_loop_test actuated_closed_loop_test.cpp
               ${actuated_dir}/vertical_coin_actuated/vertical_coin_actuated.hpp)
target_include_directories(actuated_closed_loop_test PRIVATE ${actuated_dir})
target_link_libraries(actuated_closed_loop_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(actuated_closed_loop_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(actuated_closed_loop_test DISCOVERY_TIMEOUT 60)

# Each controller's own bs, kp, kd: two specs giving the same controllers, one through
# control.pbvc.gains, one through control.gains, generated at build time.
set(own_gains_dir ${CMAKE_CURRENT_BINARY_DIR}/own_gains)
set(own_gains_headers)
foreach(system coin_own_gains coin_shared_gains)
  set(spec ${CMAKE_CURRENT_SOURCE_DIR}/specs/own_gains/${system}.yaml)
  add_custom_command(OUTPUT ${own_gains_dir}/${system}/${system}.hpp
    COMMAND $<TARGET_FILE:pcdgen> generate ${spec} -o ${own_gains_dir} --quiet
    DEPENDS pcdgen ${spec} ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache)
  list(APPEND own_gains_headers ${own_gains_dir}/${system}/${system}.hpp)
endforeach()
add_executable(own_gains_test own_gains_test.cpp ${own_gains_headers})
target_include_directories(own_gains_test PRIVATE ${own_gains_dir})
target_link_libraries(own_gains_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(own_gains_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(own_gains_test DISCOVERY_TIMEOUT 60)

# The barrier factor's emitted derivatives against differences of the emitted ϕs: the coin with
# two posts from generated/, the 3-robot separation generated at build time (systems/obstacles/).
set(barrier_dir ${CMAKE_CURRENT_BINARY_DIR}/barrier)
set(barrier_spec ${PROJECT_SOURCE_DIR}/systems/obstacles/wmr_experiment3_separation.yaml)
add_custom_command(OUTPUT ${barrier_dir}/wmr_experiment3_separation/wmr_experiment3_separation.hpp
  COMMAND $<TARGET_FILE:pcdgen> generate ${barrier_spec} -o ${barrier_dir} --quiet
  DEPENDS pcdgen ${barrier_spec} ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache)
add_executable(barrier_factor_emitted_test barrier_factor_emitted_test.cpp
               ${barrier_dir}/wmr_experiment3_separation/wmr_experiment3_separation.hpp)
target_include_directories(barrier_factor_emitted_test PRIVATE ${barrier_dir} ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(barrier_factor_emitted_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(barrier_factor_emitted_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(barrier_factor_emitted_test DISCOVERY_TIMEOUT 60)

# A shape coordinate left free by the goal (control.free), generated at build time.
set(free_dir ${CMAKE_CURRENT_BINARY_DIR}/free)
set(free_spec ${CMAKE_CURRENT_SOURCE_DIR}/specs/free/coin_rotor.yaml)
add_custom_command(OUTPUT ${free_dir}/coin_rotor/coin_rotor.hpp
  COMMAND $<TARGET_FILE:pcdgen> generate ${free_spec} -o ${free_dir} --quiet
  DEPENDS pcdgen ${free_spec} ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache)
add_executable(free_shape_test free_shape_test.cpp ${free_dir}/coin_rotor/coin_rotor.hpp)
target_include_directories(free_shape_test PRIVATE ${free_dir})
target_link_libraries(free_shape_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(free_shape_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(free_shape_test DISCOVERY_TIMEOUT 60)

# The cancellation baseline of eq. (32): v̇ = w with exact parameters, not with wrong ones, and a
# closed loop of the coin (Sec. IV-D).
add_executable(cancellation_test cancellation_test.cpp)
target_include_directories(cancellation_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(cancellation_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(cancellation_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(cancellation_test DISCOVERY_TIMEOUT 60)

# The controllers of Sec. IV-D: the regressor of eq. (33), the adaptive law's Lyapunov function, the
# sliding-mode bound, convergence and refusal.
add_executable(robust_control_test robust_control_test.cpp)
target_include_directories(robust_control_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(robust_control_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(robust_control_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(robust_control_test DISCOVERY_TIMEOUT 60)

# The Monte Carlo study's statistics, initial-state draws and success rule.
add_executable(monte_carlo_test monte_carlo_test.cpp)
target_include_directories(monte_carlo_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(monte_carlo_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(monte_carlo_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(monte_carlo_test DISCOVERY_TIMEOUT 60)

# The obstacles' clearance geometry against closed forms, and the Monte Carlo's clear starts.
add_executable(clearance_test clearance_test.cpp)
target_include_directories(clearance_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(clearance_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(clearance_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(clearance_test DISCOVERY_TIMEOUT 60)

# The PBSC's obstacle rule: the exact segment clearance against sampling, and a constructed state
# of the coin with two posts where the farthest manifold's path runs through a post.
add_executable(switch_rule_test switch_rule_test.cpp)
target_include_directories(switch_rule_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(switch_rule_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(switch_rule_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(switch_rule_test DISCOVERY_TIMEOUT 60)

endif()

# Simulation faults (divergence, NaN in state or input, constraint drift) reported with time and
# state, and a CSV of finite rows only.
# Traction: Model::traction() against closed forms and a momentum rate, the simulator's report.
add_executable(traction_test traction_test.cpp)
target_include_directories(traction_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(traction_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(traction_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(traction_test DISCOVERY_TIMEOUT 60)

# The traction-limited command (runtime/pcdgen/traction_limit.hpp) against bisection on the scale.
add_executable(traction_limit_test traction_limit_test.cpp)
target_include_directories(traction_limit_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(traction_limit_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(traction_limit_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(traction_limit_test DISCOVERY_TIMEOUT 60)

add_executable(simulation_faults_test simulation_faults_test.cpp)
target_include_directories(simulation_faults_test PRIVATE ${PROJECT_SOURCE_DIR}/generated)
target_link_libraries(simulation_faults_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(simulation_faults_test PRIVATE ${PCDGEN_STRICT_FLAGS} -O2)
gtest_discover_tests(simulation_faults_test DISCOVERY_TIMEOUT 60)

if(PCDGEN_ALL_GENERATED_CODE_TESTS)
# A multi-agent system not in the paper, emitted with agent loops and unrolled (the same spec under
# another system name): every generated function agrees, and so do closed loops.
set(agent_loop_dir ${CMAKE_CURRENT_BINARY_DIR}/agent_loop)
set(agent_loop_spec ${CMAKE_CURRENT_SOURCE_DIR}/specs/agent_loop/coins3.yaml)
file(READ ${agent_loop_spec} agent_loop_text)
string(REPLACE "system: coins3" "system: coins3_unrolled" agent_loop_text "${agent_loop_text}")
file(WRITE ${agent_loop_dir}/coins3_unrolled.yaml "${agent_loop_text}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${agent_loop_spec})
add_custom_command(OUTPUT ${agent_loop_dir}/coins3/coins3.hpp ${agent_loop_dir}/coins3_unrolled/coins3_unrolled.hpp
  COMMAND $<TARGET_FILE:pcdgen> generate ${agent_loop_spec} -o ${agent_loop_dir} --quiet
  COMMAND $<TARGET_FILE:pcdgen> generate ${agent_loop_dir}/coins3_unrolled.yaml -o ${agent_loop_dir} --unrolled-agents --quiet
  DEPENDS pcdgen ${agent_loop_spec} ${PROJECT_SOURCE_DIR}/templates/system.hpp.mustache)
add_executable(agent_loop_equivalence_test agent_loop_equivalence_test.cpp
               ${agent_loop_dir}/coins3/coins3.hpp ${agent_loop_dir}/coins3_unrolled/coins3_unrolled.hpp)
target_include_directories(agent_loop_equivalence_test PRIVATE ${agent_loop_dir})
target_link_libraries(agent_loop_equivalence_test PRIVATE pcdgen::runtime GTest::gtest_main)
target_compile_options(agent_loop_equivalence_test PRIVATE ${PCDGEN_STRICT_FLAGS})
target_compile_definitions(agent_loop_equivalence_test PRIVATE
  PCDGEN_LOOP_HEADER="${agent_loop_dir}/coins3/coins3.hpp"
  PCDGEN_UNROLLED_HEADER="${agent_loop_dir}/coins3_unrolled/coins3_unrolled.hpp")
gtest_discover_tests(agent_loop_equivalence_test DISCOVERY_TIMEOUT 60)
endif()
