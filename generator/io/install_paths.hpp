#pragma once
// Where pcdgen finds its own files: an environment override, then the install tree next to the
// executable (<prefix>/bin/pcdgen -> <prefix>/share/pcdgen, <prefix>/include), then the source
// tree it was built from.
#include <string>

namespace pcdgen {

std::string template_directory();  // $PCDGEN_TEMPLATE_DIR
std::string runtime_directory();   // $PCDGEN_RUNTIME_DIR: the folder that holds pcdgen/runtime.hpp
std::string eigen_include_directory();
// $PCDGEN_PYTHON_DIR: the folder that holds the Python package pcdgen/ (`pcdgen robustness`).
std::string python_package_directory();

}  // namespace pcdgen
