# One static library per stage of the pipeline (docs/design.md), each linking only the stages
# before it that it uses:
#
#   io ◀── spec ◀── symbolic ◀── model ◀── analysis ◀──┬── design (Ipopt, privately)
#                                                       ├── emit ◀── sim (and io) ◀── tune (NLopt, privately)
#                                                       └── report (reads design's result types)
#
# io is the base every stage may use. spec has no GiNaC; design is the only stage that links
# Ipopt, and its headers do not include Ipopt's, so emit and report compile and link without it;
# likewise tune is the only stage with NLopt (tune/optimiser.cpp).
# A call against the flow fails at link time; an include against the flow fails the build through
# scripts/check_stage_includes.sh, which runs before any stage library is compiled.

# The include check: reruns when a source of generator/ or the script changes.
file(GLOB_RECURSE PCDGEN_GENERATOR_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.hpp ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
set(PCDGEN_INCLUDE_CHECK ${PROJECT_SOURCE_DIR}/scripts/check_stage_includes.sh)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/stage_includes.ok
  COMMAND bash ${PCDGEN_INCLUDE_CHECK} ${CMAKE_CURRENT_SOURCE_DIR}
  COMMAND ${CMAKE_COMMAND} -E touch ${CMAKE_CURRENT_BINARY_DIR}/stage_includes.ok
  DEPENDS ${PCDGEN_INCLUDE_CHECK} ${PCDGEN_GENERATOR_FILES}
  COMMENT "pcdgen: checking that generator/ includes follow the stage order"
  VERBATIM)
add_custom_target(pcdgen_stage_includes ALL DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/stage_includes.ok)

# pcdgen_stage(NAME sources... ) : a stage library, compiled only after the include check passed.
function(pcdgen_stage name)
  add_library(pcdgen_${name} STATIC ${ARGN})
  add_dependencies(pcdgen_${name} pcdgen_stage_includes)
  if(PCDGEN_FUZZ)  # coverage feedback for libFuzzer (tests/fuzz); the runtime links with any main()
    target_compile_options(pcdgen_${name} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(pcdgen_${name} INTERFACE -fsanitize=fuzzer-no-link)
  endif()
endfunction()

# io: files, processes, budgets, hashes, install paths, text helpers. Uses no stage.
pcdgen_stage(io
  io/atomic_file.cpp
  io/budget.cpp
  io/content_hash.cpp
  io/install_paths.cpp
  io/interrupt_guard.cpp
  io/output_directories.cpp
  io/output_target.cpp
  io/python_helper.cpp
  io/subprocess.cpp
  io/temporary_directory.cpp
  io/temporary_files.cpp
  io/text.cpp
)
# The runtime's dependency-free headers (pcdgen/settings.hpp, pcdgen/version.hpp,
# pcdgen/clearance.hpp: the settings structs, the runtime version, the obstacles' clearances) are
# the generator's too; scripts/check_stage_includes.sh
# allows no other runtime header.
target_include_directories(pcdgen_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/runtime)
# budget.cpp hooks CLN's allocator (the memory limit); nothing of io's interface is CLN's.
# content_hash.cpp: SHA-256 from OpenSSL's libcrypto (EVP), not a hash of our own.
target_link_libraries(pcdgen_io PUBLIC fmt::fmt PRIVATE PkgConfig::CLN OpenSSL::Crypto)
target_compile_definitions(pcdgen_io PUBLIC PCDGEN_VERSION="${PROJECT_VERSION}"
  PCDGEN_SOURCE_TEMPLATES="${PROJECT_SOURCE_DIR}/templates"
  PCDGEN_SOURCE_RUNTIME="${PROJECT_SOURCE_DIR}/runtime"
  PCDGEN_SOURCE_PYTHON="${PROJECT_SOURCE_DIR}/generator/python"
  PCDGEN_EIGEN_INCLUDE="${EIGEN3_INCLUDE_DIR}")

# spec: YAML → Spec with locations and limits. No GiNaC.
pcdgen_stage(spec
  spec/diagnostic.cpp
  spec/limits.cpp
  spec/obstacles_block.cpp
  spec/plant_block.cpp
  spec/spec_reader.cpp
  spec/control_block.cpp
  spec/yaml_reader.cpp
  spec/traction_block.cpp
  spec/units_block.cpp
)
target_link_libraries(pcdgen_spec PUBLIC pcdgen_io PRIVATE yaml-cpp)

# urdf: a differential-drive robot's URDF → spec text (urdfdom, TinyXML for locations). No GiNaC.
pcdgen_stage(urdf
  urdf/differential_drive_spec.cpp
  urdf/urdf_reader.cpp
)
target_link_libraries(pcdgen_urdf PUBLIC pcdgen_spec PRIVATE PkgConfig::URDFDOM PkgConfig::TINYXML)

pcdgen_stage(symbolic
  symbolic/canonical_order.cpp
  symbolic/expansion_estimate.cpp
  symbolic/expression_parser.cpp
  symbolic/interval.cpp
  symbolic/linear_algebra.cpp
  symbolic/real_algebra.cpp
  symbolic/simplify.cpp
  symbolic/trig_canonical.cpp
)
target_link_libraries(pcdgen_symbolic PUBLIC pcdgen_spec PkgConfig::GINAC)

pcdgen_stage(model
  model/build_agents.cpp
  model/build_angles.cpp
  model/build_control.cpp
  model/build_mechanics.cpp
  model/build_model.cpp
  model/build_names.cpp
  model/build_obstacles.cpp
  model/build_setup.cpp
  model/build_traction.cpp
  model/build_units.cpp
  model/model.cpp
  model/obstacles.cpp
)
target_link_libraries(pcdgen_model PUBLIC pcdgen_symbolic)

pcdgen_stage(analysis
  analysis/barrier_factor.cpp
  analysis/block_decomposition.cpp
  analysis/blocks.cpp
  analysis/claim.cpp
  analysis/compiled_expression.cpp
  analysis/control_terms.cpp
  analysis/controller_plan.cpp
  analysis/parameter_uncertainty.cpp
  analysis/controllability.cpp
  analysis/decomposition.cpp
  analysis/definiteness.cpp
  analysis/excitation.cpp
  analysis/front_half.cpp
  analysis/lemma1.cpp
  analysis/gramian.cpp
  analysis/navigation.cpp
  analysis/null_space_basis.cpp
  analysis/null_space_estimate.cpp
  analysis/numeric.cpp
  analysis/rank_certificate.cpp
  analysis/singular_script.cpp
  analysis/sample_period.cpp
  analysis/switching_thresholds.cpp
  analysis/transcendental_roots.cpp
  analysis/trig_polynomial.cpp
  analysis/witness.cpp
  analysis/zero_set.cpp
  analysis/zero_set_points.cpp
  analysis/zero_set_problem.cpp
  analysis/zero_set_transcendental.cpp
)
target_link_libraries(pcdgen_analysis PUBLIC pcdgen_model Eigen3::Eigen)

# design: the only stage with Ipopt (design/nlp.cpp), linked privately.
pcdgen_stage(design
  design/d_optimal.cpp
  design/design.cpp
  design/nlp.cpp
  design/profile_design.cpp
  design/separation.cpp
  design/sparse_assembly.cpp
  design/switching_design.cpp
)
target_link_libraries(pcdgen_design PUBLIC pcdgen_analysis PRIVATE PkgConfig::IPOPT)

pcdgen_stage(emit
  emit/allocation.cpp
  emit/cpp_printer.cpp
  emit/cse.cpp
  emit/function_body.cpp
  emit/agent_loop.cpp
  emit/agent_slots.cpp
  emit/indexed.cpp
  emit/edge_loop.cpp
  emit/output.cpp
  emit/header_view.cpp
  emit/obstacle_tables.cpp
  emit/stored_patterns.cpp
  emit/system_bodies.cpp
  emit/system_emitter.cpp
  emit/system_names.cpp
  emit/traction_terms.cpp
  emit/template_renderer.cpp
)
target_link_libraries(pcdgen_emit PUBLIC pcdgen_analysis)

# report: reads design's result types (design/design.hpp, plain structs) but calls no design
# code, so it links neither pcdgen_design nor Ipopt.
pcdgen_stage(report
  report/design_report.cpp
  report/expression_format.cpp
  report/json_report.cpp
  report/uncertainty_report.cpp
  report/markdown_report.cpp
  report/markdown_text.cpp
  report/obstacles_report.cpp
  report/zero_set_format.cpp
)
target_link_libraries(pcdgen_report PUBLIC pcdgen_analysis nlohmann_json::nlohmann_json PRIVATE yaml-cpp)

pcdgen_stage(sim
  sim/plot.cpp
  sim/progress.cpp
  sim/clearance.cpp
  sim/decimation.cpp
  sim/csv_schema.cpp
  sim/run_viewer.cpp
  sim/simulator_build.cpp
  sim/simulator_cache.cpp
)
target_link_libraries(pcdgen_sim PUBLIC pcdgen_emit pcdgen_io PRIVATE nlohmann_json::nlohmann_json)

# tune: `pcdgen tune`, gains optimised over the compiled simulator's rollouts; NLopt privately.
pcdgen_stage(tune
  tune/certification.cpp
  tune/dask_rollouts.cpp
  tune/objective.cpp
  tune/optimiser.cpp
  tune/rollouts.cpp
  tune/search_space.cpp
  tune/switching_sets.cpp
  tune/tune.cpp
  tune/tune_report.cpp
)
find_package(Threads REQUIRED)
target_link_libraries(pcdgen_tune PUBLIC pcdgen_sim pcdgen_analysis nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::NLOPT Threads::Threads yaml-cpp)

# Everything but the command line, for tests/, tests/fuzz/ and bench/.
add_library(pcdgen_core INTERFACE)
target_link_libraries(pcdgen_core INTERFACE pcdgen_io pcdgen_spec pcdgen_symbolic pcdgen_model pcdgen_analysis
  pcdgen_design pcdgen_emit pcdgen_report pcdgen_sim pcdgen_tune)

add_executable(pcdgen cli/main.cpp cli/analyze_command.cpp cli/analysis_reports.cpp cli/generate_command.cpp
  cli/simulate_command.cpp cli/simulation_text.cpp cli/design_command.cpp cli/robustness_command.cpp cli/tune_command.cpp
  cli/import_urdf_command.cpp cli/pipeline.cpp cli/mujoco_plant_source.cpp cli/clearance_command.cpp
  cli/budget_options.cpp cli/number_checks.cpp)
add_dependencies(pcdgen pcdgen_stage_includes)
target_link_libraries(pcdgen PRIVATE pcdgen_core pcdgen_urdf CLI11::CLI11)
# The binary sits at the top of the build tree, where the Makefile and tests expect it.
set_target_properties(pcdgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
