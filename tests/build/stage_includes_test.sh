#!/usr/bin/env bash
# scripts/check_stage_includes.sh, which the build runs before compiling any stage library:
# generator/ as it is passes, and a tree with an include against the stage order (or GiNaC in
# spec/, Ipopt outside design/*.cpp, a folder that is no stage, a relative include) is rejected
# with file:line and the offending include.
#   stage_includes_test.sh SOURCE_DIR
set -euo pipefail
source_dir=$1
check=$source_dir/scripts/check_stage_includes.sh
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

bash "$check" "$source_dir/generator" || { echo "FAIL: generator/ itself is rejected"; failures=$((failures + 1)); }

# A tree of one file (plus whatever `setup` adds); expect rejection with `expected` in the output.
rejects() {  # name file content expected
  local tree=$work/$1
  mkdir -p "$tree/$(dirname "$2")"
  printf '%b' "$3" >"$tree/$2"
  local out status=0
  out=$(bash "$check" "$tree" 2>&1) || status=$?
  if [[ $status -ne 1 ]]; then
    echo "FAIL: $1: exit $status, expected 1"
    failures=$((failures + 1))
  elif [[ $out != *"$4"* ]]; then
    echo "FAIL: $1: output lacks '$4':"
    echo "$out"
    failures=$((failures + 1))
  else
    echo "ok: $1 rejected: ${out%%$'\n'*}"
  fi
}

accepts() {  # name file content
  local tree=$work/$1
  mkdir -p "$tree/$(dirname "$2")"
  printf '%b' "$3" >"$tree/$2"
  if bash "$check" "$tree" >"$work/$1.out" 2>&1; then
    echo "ok: $1 accepted"
  else
    echo "FAIL: $1 rejected:"
    cat "$work/$1.out"
    failures=$((failures + 1))
  fi
}

rejects against_flow spec/spec.hpp '#pragma once\n\n#include "model/model.hpp"\n' \
  'spec/spec.hpp:3: error: #include "model/model.hpp" goes against the pipeline: spec/ comes before model/'
rejects io_uses_a_stage io/budget.cpp '#include "io/budget.hpp"\n#include "spec/diagnostic.hpp"\n' \
  'io/budget.cpp:2: error: #include "spec/diagnostic.hpp" goes against the pipeline: io/ comes before spec/'
rejects report_uses_emit_not_sim report/r.cpp '#include "emit/output.hpp"\n#include "sim/plot.hpp"\n' \
  'report/r.cpp:2: error: #include "sim/plot.hpp"'
rejects ginac_in_spec spec/s.cpp '#include <ginac/ginac.h>\n' 'spec/s.cpp:1: error: #include <ginac/ginac.h>: spec/ does not use GiNaC'
rejects ipopt_in_report report/r.cpp '#include <IpTNLP.hpp>\n' 'report/r.cpp:1: error: #include <IpTNLP.hpp>: only design/*.cpp'
rejects ipopt_in_design_header design/nlp.hpp '#include <IpIpoptApplication.hpp>\n' 'design/nlp.hpp:1: error'
rejects nlopt_outside_optimiser tune/tune.cpp '#include <nlopt.hpp>\n' 'tune/tune.cpp:1: error: #include <nlopt.hpp>: only tune/optimiser.cpp'
rejects sim_uses_tune sim/x.cpp '#include "tune/tune.hpp"\n' 'sim/x.cpp:1: error: #include "tune/tune.hpp" goes against the pipeline: sim/ comes before tune/'
rejects unknown_folder extra/x.cpp '#include "io/text.hpp"\n' "extra/x.cpp:1: error: folder 'extra' is not a stage"
rejects relative_include sim/x.cpp '#include "../cli/pipeline.hpp"\n' 'sim/x.cpp:1: error: #include "../cli/pipeline.hpp": name a header'
rejects not_a_stage model/m.cpp '  #  include "support/model_lookup.hpp"\n' "model/m.cpp:1: error: #include \"support/model_lookup.hpp\": 'support' is not a stage"

accepts with_the_flow cli/main.cpp '#include "cli/commands.hpp"\n#include "sim/plot.hpp"\n#include "io/text.hpp"\n#include <ginac/ginac.h>\n'
accepts ipopt_in_design design/nlp.cpp '#include <IpTNLP.hpp>\n#include "analysis/gramian.hpp"\n'
accepts nlopt_in_optimiser tune/optimiser.cpp '#include <nlopt.hpp>\n#include "sim/simulator_build.hpp"\n'
accepts cln_allocator_in_io io/budget.cpp '#include <cln/malloc.h>\n'

if ((failures > 0)); then
  echo "$failures check(s) failed"
  exit 1
fi
