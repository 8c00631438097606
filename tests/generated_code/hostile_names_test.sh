#!/usr/bin/env bash
# Spec names that are macros, keywords, standard-library or generated names must give a header
# that compiles warning-free in both dialects and behaves as the spec says.
#
# Usage: hostile_names_test.sh PCDGEN SOURCE_DIR CXX EIGEN_INCLUDE_DIR
#
# 1. Generates specs/names/*.yaml (hostile parameters, gains, coordinates and inputs) and
#    specs/names/Model.yaml again under each hostile system name below.
# 2. Compiles hostile_names_check.cpp, which includes every header after a broad set of C, C++
#    and POSIX headers, with -Wall -Wextra -Wpedantic -Werror under -std=c++20 and -std=gnu++20
#    (which predefines `linux` and `unix`), and runs it: the spec spellings survive in the name
#    arrays and accessors, the parameter and gain values reach the generated functions.
# 3. Asserts that no macro seen by that translation unit starts with a mangling prefix of
#    generator/emit/mangle.hpp, so the scheme stays collision-free as headers change.
# 4. Runs `pcdgen simulate` on one hostile spec, end to end through the simulator's own main:
#    the closed loop must lower ϕs and keep the constraint.
set -euo pipefail
pcdgen=$1
src=$2
cxx=$3
eigen=$4
specs="$src/tests/generated_code/specs/names"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

# System names beyond those of specs/names/*.yaml (pcdgen, std, Model): the generated types, the
# runtime's aliases, macros of the C library and of gnu++20, and the old namespace.
systems=(Params Gains Kinematics DynamicTerms Patterns PatternMatrix ConstraintMatrix ActuationMatrix PotentialHessian
  state_terms stage_terms diagonal_dynamics Mat Vec Entry Actuator PCDGEN_RUNTIME_VERSION EOF errno M_PI NDEBUG
  linux unix Eigen main stdout pcdgen_systems pcdgen_sys_std)

mkdir -p "$tmp/specs" "$tmp/gen"
cp "$specs"/*.yaml "$tmp/specs/"
for s in "${systems[@]}"; do
  sed "s/^system: Model\$/system: $s/" "$specs/Model.yaml" >"$tmp/specs/$s.yaml"
  grep -q "^system: $s\$" "$tmp/specs/$s.yaml" || fail "could not rename the system of Model.yaml to $s"
done

all=()
for spec in "$tmp"/specs/*.yaml; do
  name=$(basename "$spec" .yaml)
  "$pcdgen" generate "$spec" -o "$tmp/gen" --quiet || fail "pcdgen generate failed for the system name '$name'"
  [[ -f "$tmp/gen/$name/$name.hpp" ]] || fail "no header $name/$name.hpp"
  all+=("$name")
done
echo "generated ${#all[@]} hostile specs"

# The headers for hostile_names_check.cpp, and one Model::name check per renamed system.
{
  for name in "${all[@]}"; do echo "#include \"$name/$name.hpp\""; done
  echo "void check_renamed_systems() {"
  for s in "${systems[@]}"; do
    echo "  expect(pcdgen_sys_$s::Model::name == std::string_view(\"$s\"), \"$s\", \"Model::name\");"
  done
  echo "}"
} >"$tmp/gen/hostile_systems.inc"
check="$src/tests/generated_code/hostile_names_check.cpp"

flags=(-Wall -Wextra -Wpedantic -Werror -I "$src/runtime" -I "$tmp/gen" -isystem "$eigen")
for std in c++20 gnu++20; do
  # Built and run once; in the other dialect only compiled (its macros are what differs).
  if [[ $std == c++20 ]]; then output=(-o "$tmp/check"); else output=(-fsyntax-only); fi
  "$cxx" -std=$std "${flags[@]}" "$check" "${output[@]}" 2>"$tmp/compile_$std.log" || {
    head -c 6000 "$tmp/compile_$std.log" >&2
    fail "the hostile headers do not compile with -std=$std -Werror"
  }
  if [[ $std == c++20 ]]; then "$tmp/check" || fail "a hostile system misbehaves"; fi

  # No macro the translation unit sees may start with a mangling prefix (emit/mangle.hpp), nor be
  # a name the generator gives its own locals (t0, t1, ..., rhs0, ...).
  "$cxx" -std=$std "${flags[@]}" -dM -E "$check" >"$tmp/macros_$std.txt"
  [[ $(wc -l <"$tmp/macros_$std.txt") -gt 1000 ]] || fail "the macro listing looks empty (-std=$std)"
  if grep -E '^#define (p_|g_|q_|dq_|pcdgen_sys_|(t|rhs)[0-9]+\b)' "$tmp/macros_$std.txt"; then
    fail "a macro above starts with a mangling prefix (-std=$std)"
  fi
done
grep -q '^#define linux 1' "$tmp/macros_gnu++20.txt" || fail "gnu++20 no longer defines linux: the test lost its point"

# End to end: the simulator's own main, compiled by pcdgen (at -O0 for speed: the compiler takes
# the last -O), on the hostile parameters and gains.
printf '#!/usr/bin/env bash\nexec %q "$@" -O0\n' "$cxx" >"$tmp/cxx_O0"
chmod +x "$tmp/cxx_O0"
CXX="$tmp/cxx_O0" PCDGEN_CACHE_DIR="$tmp/cache" "$pcdgen" simulate "$specs/pcdgen.yaml" --controller pbvc --t-final 0.2 \
  --no-plot --out "$tmp/out" --quiet >"$tmp/simulate.log" 2>&1 || {
  cat "$tmp/simulate.log" >&2
  fail "pcdgen simulate failed on the hostile spec pcdgen.yaml"
}
json="$tmp/out/pcdgen-pbvc.json"
grep -q '"system": "pcdgen"' "$json" || fail "the simulator's JSON does not name the system pcdgen"
# From rest at ϕs(q0) = 11.25 the passive loop can only lower ϕs; the constraint holds throughout.
awk -F': *|,' '/"phi_s_final"/ { p = $2 } /"max_constraint_residual"/ { c = $2 }
  END { exit !(p > 0 && p < 11.25 && c < 1e-6) }' "$json" || {
  cat "$json" >&2
  fail "the simulated closed loop on pcdgen.yaml did not lower phi_s or broke the constraint"
}
echo "PASS: ${#all[@]} hostile specs compile (c++20, gnu++20, -Werror), behave, and simulate"
