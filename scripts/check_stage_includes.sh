#!/usr/bin/env bash
# The generator's stages run one way (docs/design.md): a file may include headers of its own
# stage and of the stages before it, never of a later one. The stage libraries (generator/
# CMakeLists.txt) catch a call against the flow only when it links, and not at all when the
# called code is inline in a header; this check catches the include itself. It runs before the
# stage libraries are compiled, so a build with an include against the flow fails.
#
#   bash scripts/check_stage_includes.sh GENERATOR_DIR
#
# Exit 0 when every include of GENERATOR_DIR/<stage>/* keeps to the order; otherwise one line
# per offence, "file:line: error: ...", and exit 1. Also enforced, because system headers are on
# every include path so the libraries' link lists cannot stop them:
#   - spec/, urdf/ and io/ use no GiNaC (io/budget.cpp may hook CLN's allocator: <cln/malloc.h>);
#   - Ipopt's headers appear only in design/*.cpp, so design's headers (used by report/) and
#     every other stage compile without Ipopt;
#   - NLopt's header appears only in tune/optimiser.cpp (pcdgen_tune links it privately);
#   - quoted includes name "stage/file" (no relative paths that would hide the stage);
#   - of the runtime, only its dependency-free "pcdgen/settings.hpp", "pcdgen/version.hpp" and
#     "pcdgen/clearance.hpp".
set -euo pipefail

if [[ $# -ne 1 || ! -d $1 ]]; then
  echo "usage: $0 GENERATOR_DIR" >&2
  exit 2
fi
root=${1%/}

# The pipeline's order; io is the base every stage may use and uses none of them.
stages=(io spec urdf symbolic model analysis design emit report sim tune cli)
declare -A rank
for i in "${!stages[@]}"; do rank[${stages[$i]}]=$i; done

failures=0
fail() {  # file line message
  echo "$1:$2: error: $3"
  failures=$((failures + 1))
}

while IFS= read -r -d '' file; do
  relative=${file#"$root"/}
  stage=${relative%%/*}
  if [[ $relative != */* ]]; then
    continue  # CMakeLists.txt and other files beside the stage folders
  fi
  if [[ -z ${rank[$stage]+set} ]]; then
    fail "$file" 1 "folder '$stage' is not a stage of scripts/check_stage_includes.sh (add it to the order there and in docs/design.md)"
    continue
  fi
  line_number=0
  while IFS= read -r line || [[ -n $line ]]; do
    line_number=$((line_number + 1))
    [[ $line =~ ^[[:space:]]*#[[:space:]]*include[[:space:]]*([\"\<])([^\"\>]*)[\"\>] ]] || continue
    kind=${BASH_REMATCH[1]}
    header=${BASH_REMATCH[2]}
    if [[ $kind == '"' && $header == pcdgen/* ]]; then
      # The runtime's settings structs, version and clearance geometry are the generator's too;
      # the rest of the runtime (Eigen, fixed sizes) is the generated code's, never the generator's.
      case $header in
        pcdgen/settings.hpp | pcdgen/version.hpp | pcdgen/clearance.hpp) ;;
        *) fail "$file" "$line_number" "#include \"$header\": of the runtime, the generator uses only pcdgen/settings.hpp, pcdgen/version.hpp and pcdgen/clearance.hpp" ;;
      esac
      continue
    fi
    if [[ $kind == '"' ]]; then
      if [[ ! $header =~ ^([a-z_]+)/[^/]+$ ]]; then
        fail "$file" "$line_number" "#include \"$header\": name a header as \"stage/file\" (generator/ is the include root)"
        continue
      fi
      target=${BASH_REMATCH[1]}
      if [[ -z ${rank[$target]+set} ]]; then
        fail "$file" "$line_number" "#include \"$header\": '$target' is not a stage"
      elif ((rank[$target] > rank[$stage])); then
        fail "$file" "$line_number" "#include \"$header\" goes against the pipeline: $stage/ comes before $target/ (order: ${stages[*]})"
      fi
    else
      case $header in
        ginac/*)
          if [[ $stage == spec || $stage == urdf || $stage == io ]]; then
            fail "$file" "$line_number" "#include <$header>: $stage/ does not use GiNaC"
          fi
          ;;
        cln/*)
          if [[ $stage == spec || $stage == urdf || ($stage == io && $header != cln/malloc.h) ]]; then
            fail "$file" "$line_number" "#include <$header>: $stage/ does not use CLN"
          fi
          ;;
        nlopt.h | nlopt.hpp)
          if [[ $relative != tune/optimiser.cpp ]]; then
            fail "$file" "$line_number" "#include <$header>: only tune/optimiser.cpp may use NLopt (pcdgen_tune links it privately)"
          fi
          ;;
        Ip*.hpp | coin/* | coin-or/*)
          if [[ $stage != design || $file != *.cpp ]]; then
            fail "$file" "$line_number" "#include <$header>: only design/*.cpp may use Ipopt (pcdgen_design links it privately)"
          fi
          ;;
      esac
    fi
  done <"$file"
done < <(find "$root" -type f \( -name '*.hpp' -o -name '*.cpp' -o -name '*.h' \) -print0 | sort -z)

if ((failures > 0)); then
  echo "check_stage_includes: $failures include(s) against the stage order of docs/design.md" >&2
  exit 1
fi
