# pcdgen_add_system(<target> <spec.yaml> [SYSTEM <name>] [OUTPUT_DIR <dir>] [CONTROLLER_ONLY])
#
# Runs `pcdgen generate` at build time (again whenever the spec, the generator or the templates
# change) and creates an INTERFACE library <target> whose include path holds <name>/<name>.hpp
# and the pcdgen runtime. <name> defaults to the spec's file name without extension and must
# match the spec's `system:` key (the generator checks). CONTROLLER_ONLY links pcdgen::controller
# (Eigen alone: for firmware) instead of pcdgen::runtime (which adds the simulator's JSON).
function(pcdgen_add_system target spec)
  cmake_parse_arguments(ARG "CONTROLLER_ONLY" "SYSTEM;OUTPUT_DIR" "" ${ARGN})
  get_filename_component(spec_abs "${spec}" ABSOLUTE)
  if(NOT ARG_SYSTEM)
    get_filename_component(ARG_SYSTEM "${spec}" NAME_WE)
  endif()
  if(NOT ARG_OUTPUT_DIR)
    set(ARG_OUTPUT_DIR "${CMAKE_CURRENT_BINARY_DIR}/pcdgen_${target}")
  endif()
  if(NOT PCDGEN_EXECUTABLE)
    message(FATAL_ERROR "pcdgen_add_system: PCDGEN_EXECUTABLE is not set (find_package(pcdgen) sets it)")
  endif()
  set(header "${ARG_OUTPUT_DIR}/${ARG_SYSTEM}/${ARG_SYSTEM}.hpp")
  file(GLOB templates "${PCDGEN_TEMPLATE_DIR}/*.mustache")
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${PCDGEN_EXECUTABLE}" generate "${spec_abs}" -o "${ARG_OUTPUT_DIR}" --expect-system "${ARG_SYSTEM}" --quiet
    DEPENDS "${spec_abs}" "${PCDGEN_EXECUTABLE}" ${templates}
    COMMENT "pcdgen: generating ${ARG_SYSTEM} from ${spec}"
    VERBATIM)
  add_custom_target(${target}_generate DEPENDS "${header}")
  add_library(${target} INTERFACE)
  add_dependencies(${target} ${target}_generate)
  target_include_directories(${target} INTERFACE "${ARG_OUTPUT_DIR}")
  if(ARG_CONTROLLER_ONLY)
    target_link_libraries(${target} INTERFACE pcdgen::controller)
  else()
    target_link_libraries(${target} INTERFACE pcdgen::runtime)
  endif()
  target_compile_features(${target} INTERFACE cxx_std_20)
endfunction()
