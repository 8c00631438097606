cmake_minimum_required(VERSION 3.25)
project(pcdgen VERSION 0.1.0 LANGUAGES CXX)

# A project that add_subdirectory()s pcdgen keeps its own language standard, build type, warnings,
# tests and install rules: pcdgen's targets carry what they need (cxx_std_20, the runtime's
# EIGEN_STACK_ALLOCATION_LIMIT) as target properties, and the rest is set only when pcdgen is the
# top-level project (tests/install/subproject checks this).
if(PROJECT_IS_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 20)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE)
    set(CMAKE_BUILD_TYPE Release)
  endif()
endif()
option(PCDGEN_INSTALL "install rules for pcdgen (generator, runtime, templates, CMake package)" ${PROJECT_IS_TOP_LEVEL})

find_package(PkgConfig REQUIRED)
pkg_check_modules(GINAC REQUIRED IMPORTED_TARGET ginac)
pkg_check_modules(CLN REQUIRED IMPORTED_TARGET cln)  # io/budget.cpp: CLN's allocator hook
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(NLOPT REQUIRED IMPORTED_TARGET nlopt_cxx)  # tune/optimiser.cpp only
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)  # urdf/: `pcdgen import-urdf`
pkg_check_modules(TINYXML REQUIRED IMPORTED_TARGET tinyxml)  # urdf/: where a URDF element or XML error is
find_package(yaml-cpp REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)  # io/content_hash.cpp: SHA-256 (libcrypto EVP)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# pcdgen's own warnings (directory options of this tree only, never a parent project's).
if(PROJECT_IS_TOP_LEVEL)
  add_compile_options(-Wall -Wextra -Wpedantic)
endif()
# Warnings as errors for the generator, its tests and the benchmarks, as the generated code's tests
# always have (tests/generated_code); on in CI (.ci/run: make test WERROR=ON).
option(PCDGEN_WERROR "treat compiler warnings as errors" OFF)
if(PCDGEN_WERROR)
  add_compile_options(-Werror)
endif()
# GCC 12 reports -Wrestrict false positives inside libstdc++ string concatenation (GCC PR 105329).
if(PROJECT_IS_TOP_LEVEL AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()

# Unity builds: each target's sources are compiled in batches of 8, which halves the build (4m56
# -> 2m48 for pcdgen_core on 2 cores): most of its time is the same Eigen, GiNaC and fmt templates
# instantiated again in every file. PCDGEN_UNITY=OFF compiles file by file, which is how a missing
# include or a name two files both define is found (docs/testing.md).
option(PCDGEN_UNITY "compile each target's sources in batches (faster builds)" ON)
if(PCDGEN_UNITY)
  set(CMAKE_UNITY_BUILD ON)
  set(CMAKE_UNITY_BUILD_BATCH_SIZE 8)
endif()

# Sanitized build (docs/testing.md): everything, the tests and the code they compile included,
# under ASan + UBSan, any UB fatal. Use a build directory of its own (build-asan).
option(PCDGEN_SANITIZE "build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(PCDGEN_ALL_GENERATED_CODE_TESTS "build every test that compiles generated code (tests/generated_code)" ON)
if(PCDGEN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
# libFuzzer targets (tests/fuzz): clang only; pcdgen_core is built with coverage instrumentation.
option(PCDGEN_FUZZ "build the libFuzzer targets of tests/fuzz (needs clang)" OFF)
if(PCDGEN_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "PCDGEN_FUZZ needs clang (-DCMAKE_CXX_COMPILER=clang++), not ${CMAKE_CXX_COMPILER_ID}")
endif()

add_subdirectory(generator)

# The runtime that generated code compiles against (header only). pcdgen::controller is what a
# robot's own loop needs (pcdgen/controller.hpp: Eigen and the generated header, no JSON, no I/O);
# pcdgen::runtime adds the simulator's program and its JSON.
# Both are exported (pcdgen::controller, pcdgen::runtime; the generator as pcdgen::pcdgen, an
# imported executable like protobuf::protoc). EIGEN_STACK_ALLOCATION_LIMIT=0 is an interface
# definition: stacked systems have fixed-size matrices above Eigen's 128 KiB stack-object check,
# and a define in a header works only if that header comes before every Eigen include.
add_library(pcdgen_controller INTERFACE)
add_library(pcdgen::controller ALIAS pcdgen_controller)
set_target_properties(pcdgen_controller PROPERTIES EXPORT_NAME controller)
target_include_directories(pcdgen_controller INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/runtime> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(pcdgen_controller INTERFACE Eigen3::Eigen)
target_compile_features(pcdgen_controller INTERFACE cxx_std_20)
target_compile_definitions(pcdgen_controller INTERFACE EIGEN_STACK_ALLOCATION_LIMIT=0)
add_library(pcdgen_runtime INTERFACE)
add_library(pcdgen::runtime ALIAS pcdgen_runtime)
set_target_properties(pcdgen_runtime PROPERTIES EXPORT_NAME runtime)
target_link_libraries(pcdgen_runtime INTERFACE pcdgen_controller nlohmann_json::nlohmann_json)  # JSON: simulator_main.hpp
add_executable(pcdgen::pcdgen ALIAS pcdgen)

# In-tree use of pcdgen_add_system() (the installed package sets these from its own tree).
set(PCDGEN_EXECUTABLE $<TARGET_FILE:pcdgen>)
set(PCDGEN_TEMPLATE_DIR ${PROJECT_SOURCE_DIR}/templates)
set_property(GLOBAL PROPERTY PCDGEN_TEMPLATE_DIR ${PROJECT_SOURCE_DIR}/templates)  # for a parent project
include(cmake/pcdgen_add_system.cmake)

# generated/: the committed sources for systems/. `make regenerate` rewrites them (pcdgen's own
# tree only: a parent project's `regenerate` target is its own).
if(PROJECT_IS_TOP_LEVEL)
  add_custom_target(regenerate
    COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_SOURCE_DIR}/generated
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/regenerate.sh $<TARGET_FILE:pcdgen> ${PROJECT_SOURCE_DIR}
    DEPENDS pcdgen
    COMMENT "pcdgen: regenerating generated/ from systems/")
endif()

# make install: generator, runtime headers, templates, CMake package with exported targets.
if(PCDGEN_INSTALL)
set(PCDGEN_INSTALL_TEMPLATEDIR ${CMAKE_INSTALL_DATADIR}/pcdgen/templates)
set_target_properties(pcdgen PROPERTIES EXPORT_NAME pcdgen)
install(TARGETS pcdgen pcdgen_controller pcdgen_runtime EXPORT pcdgenTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT pcdgenTargets NAMESPACE pcdgen:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcdgen)
install(DIRECTORY runtime/pcdgen DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES runtime/LICENSE DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/pcdgen)
install(DIRECTORY templates/ DESTINATION ${PCDGEN_INSTALL_TEMPLATEDIR})
# The licence split (LICENSE): the generator GPL-3.0-or-later (COPYING), runtime and templates MIT.
install(FILES LICENSE COPYING CITATION.cff DESTINATION ${CMAKE_INSTALL_DOCDIR})
# The Python package (docs/python.md), where `pcdgen robustness` looks for it (io/install_paths.cpp).
install(DIRECTORY generator/python/pcdgen DESTINATION ${CMAKE_INSTALL_DATADIR}/pcdgen/python
  PATTERN __pycache__ EXCLUDE)
configure_package_config_file(cmake/pcdgenConfig.cmake.in ${PROJECT_BINARY_DIR}/pcdgenConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcdgen
  PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_INCLUDEDIR PCDGEN_INSTALL_TEMPLATEDIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/pcdgenConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${PROJECT_BINARY_DIR}/pcdgenConfig.cmake ${PROJECT_BINARY_DIR}/pcdgenConfigVersion.cmake
  cmake/pcdgen_add_system.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pcdgen)
endif()

# Tests and benchmarks of pcdgen itself: only when it is the top-level project.
if(PROJECT_IS_TOP_LEVEL)
  include(CTest)
  if(BUILD_TESTING)
    find_package(GTest REQUIRED)
    add_subdirectory(tests)
  endif()
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
