# pcdgen_core: spec reading, symbolic model, analysis and reports (everything but the CLI).
add_library(pcdgen_core STATIC
  spec/diagnostic.cpp
  spec/spec_reader.cpp
  symbolic/expression_parser.cpp
  symbolic/simplify.cpp
  symbolic/linear_algebra.cpp
  model/model.cpp
  model/build_model.cpp
)
target_include_directories(pcdgen_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(pcdgen_core PUBLIC PkgConfig::GINAC yaml-cpp fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
target_compile_definitions(pcdgen_core PUBLIC PCDGEN_VERSION="${PROJECT_VERSION}")
