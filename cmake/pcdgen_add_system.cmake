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
  # find_package(pcdgen) sets both; a project that add_subdirectory()s pcdgen gets them from the
  # generator target and the property pcdgen's own tree sets.
  set(executable "${PCDGEN_EXECUTABLE}")
  if(NOT executable AND TARGET pcdgen::pcdgen)
    set(executable "$<TARGET_FILE:pcdgen::pcdgen>")
  endif()
  set(template_dir "${PCDGEN_TEMPLATE_DIR}")
  if(NOT template_dir)
    get_property(template_dir GLOBAL PROPERTY PCDGEN_TEMPLATE_DIR)
  endif()
  if(NOT executable OR NOT template_dir)
    message(FATAL_ERROR "pcdgen_add_system: no pcdgen generator (find_package(pcdgen) or add_subdirectory(pcdgen) first)")
  endif()
  set(header "${ARG_OUTPUT_DIR}/${ARG_SYSTEM}/${ARG_SYSTEM}.hpp")
  file(GLOB templates "${template_dir}/*.mustache")
  add_custom_command(
    OUTPUT "${header}"
    COMMAND "${executable}" generate "${spec_abs}" -o "${ARG_OUTPUT_DIR}" --expect-system "${ARG_SYSTEM}" --quiet
    DEPENDS "${spec_abs}" "${executable}" ${templates}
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
