# pcdgen_core: spec reading, symbolic model, analysis and reports (everything but the CLI).
add_library(pcdgen_core STATIC
  spec/diagnostic.cpp
  spec/spec_reader.cpp
  spec/limits.cpp
  io/budget.cpp
  symbolic/expression_parser.cpp
  symbolic/expansion_estimate.cpp
  symbolic/simplify.cpp
  symbolic/linear_algebra.cpp
  analysis/trig_polynomial.cpp
  symbolic/real_algebra.cpp
  symbolic/canonical_order.cpp
  io/subprocess.cpp
  io/interrupt_guard.cpp
  io/temporary_directory.cpp
  analysis/zero_set.cpp
  analysis/zero_set_problem.cpp
  analysis/zero_set_points.cpp
  analysis/singular_script.cpp
  model/model.cpp
  model/build_model.cpp
  model/build_names.cpp
  model/build_mechanics.cpp
  model/build_agents.cpp
  model/build_control.cpp
  model/build_setup.cpp
  analysis/blocks.cpp
  analysis/numeric.cpp
  analysis/decomposition.cpp
  analysis/null_space_basis.cpp
  report/expression_format.cpp
  report/json_report.cpp
  report/markdown_report.cpp
  report/zero_set_format.cpp
  io/atomic_file.cpp
  io/output_target.cpp
  io/temporary_files.cpp
  io/content_hash.cpp
  io/install_paths.cpp
  io/text.cpp
  analysis/control_terms.cpp
  analysis/switching_thresholds.cpp
  analysis/controllability.cpp
  analysis/rank_certificate.cpp
  analysis/witness.cpp
  analysis/excitation.cpp
  analysis/gramian.cpp
  analysis/compiled_expression.cpp
  design/nlp.cpp
  design/d_optimal.cpp
  design/switching_design.cpp
  design/profile_design.cpp
  design/separation.cpp
  design/design.cpp
  report/design_report.cpp
  emit/cse.cpp
  emit/cpp_printer.cpp
  emit/function_body.cpp
  emit/allocation.cpp
  emit/output.cpp
  emit/template_renderer.cpp
  emit/system_emitter.cpp
  sim/simulator_cache.cpp
  sim/simulator_build.cpp
  sim/plot.cpp
)
target_include_directories(pcdgen_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
if(PCDGEN_FUZZ)  # coverage feedback for libFuzzer (tests/fuzz); the runtime links with any main()
  target_compile_options(pcdgen_core PRIVATE -fsanitize=fuzzer-no-link)
  target_link_options(pcdgen_core INTERFACE -fsanitize=fuzzer-no-link)
endif()
target_link_libraries(pcdgen_core PUBLIC PkgConfig::GINAC PkgConfig::IPOPT yaml-cpp fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_definitions(pcdgen_core PUBLIC PCDGEN_VERSION="${PROJECT_VERSION}"
  PCDGEN_SOURCE_TEMPLATES="${PROJECT_SOURCE_DIR}/templates"
  PCDGEN_SOURCE_RUNTIME="${PROJECT_SOURCE_DIR}/runtime"
  PCDGEN_EIGEN_INCLUDE="${EIGEN3_INCLUDE_DIR}")

add_executable(pcdgen cli/main.cpp cli/analyze_command.cpp cli/generate_command.cpp cli/simulate_command.cpp
  cli/design_command.cpp cli/pipeline.cpp cli/budget_options.cpp)
target_link_libraries(pcdgen PRIVATE pcdgen_core CLI11::CLI11)
# The binary sits at the top of the build tree, where the Makefile and tests expect it.
set_target_properties(pcdgen PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
