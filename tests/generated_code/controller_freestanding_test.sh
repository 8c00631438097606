#!/usr/bin/env bash
# pcdgen/controller.hpp as firmware would build it: -fno-exceptions -fno-rtti, warnings as errors,
# include paths for Eigen, the runtime and the generated header only. Among the headers the
# compiler opens (-H) there is no simulator, CSV, JSON or Python one; the program then runs.
set -euo pipefail
cxx=$1 top=$2 eigen=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$cxx" -std=c++20 -O2 -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror -H \
  -I "$top/runtime" -I "$top/generated" -isystem "$eigen" \
  "$top/tests/generated_code/controller_freestanding.cpp" -o "$work/firmware" 2> "$work/headers"
for forbidden in simulation.hpp simulator_main.hpp simulator_options.hpp csv_logger.hpp simulation_json.hpp \
  monte_carlo.hpp realism.hpp python_binding.hpp nlohmann pybind11 /random /iostream /fstream; do
  if grep -F -- "$forbidden" "$work/headers" | grep -vq "^Multiple include guards"; then
    echo "FAIL: the controller includes $forbidden:"
    grep -F -- "$forbidden" "$work/headers" | head -3
    exit 1
  fi
done
grep -q "pcdgen/controller.hpp" "$work/headers" || { echo "FAIL: no -H list"; exit 1; }
"$work/firmware" || { echo "FAIL: the firmware program exited $?"; exit 1; }
echo "controller freestanding: ok"
