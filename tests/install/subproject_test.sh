#!/usr/bin/env bash
# pcdgen as a subproject (add_subdirectory): configures tests/install/subproject, whose CMake
# checks that pcdgen leaves the parent's options, standard and tests alone, then reads the
# compile commands: the parent's own program is compiled with the parent's flags only, a program
# of a generated system with the runtime's C++20 and EIGEN_STACK_ALLOCATION_LIMIT=0. Configure
# only (no compilation): seconds.
set -euo pipefail
source=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
cmake -S "$source/tests/install/subproject" -B "$work/build" -DPCDGEN_SOURCE_DIR="$source" -DPCDGEN_WERROR=ON \
  -DCMAKE_EXPORT_COMPILE_COMMANDS=ON > "$work/configure.log" 2>&1 || { cat "$work/configure.log"; fail "configure"; }
python3 - "$work/build/compile_commands.json" << 'PY' || fail "compile commands"
import json, sys
commands = {}
for entry in json.load(open(sys.argv[1])):
    if entry["file"].endswith("parent_only.cpp"):
        commands["parent_controller" if "parent_controller.dir" in entry["command"] else "parent_only"] = entry["command"]
own, uses = commands["parent_only"], commands["parent_controller"]
def check(ok, what):
    if not ok:
        sys.exit("subproject: %s" % what)
# C++17 may need no -std at all (GCC 12's default is gnu++17): the C++20 check below is what counts.
check("-DPARENT_FLAG" in own, "the parent's flags are lost: " + own)
for flag in ("-Wpedantic", "-Werror", "-Wall", "EIGEN_STACK_ALLOCATION_LIMIT", "c++20", "gnu++20"):
    check(flag not in own, "pcdgen's %s reached the parent's own program: %s" % (flag, own))
check("-DEIGEN_STACK_ALLOCATION_LIMIT=0" in uses and ("std=c++20" in uses or "std=gnu++20" in uses),
      "a program of a generated system lacks the runtime's interface: " + uses)
check("-DPARENT_FLAG" in uses, "the parent's flag is lost on its controller program: " + uses)
PY
echo "subproject: ok"
