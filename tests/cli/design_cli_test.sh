#!/usr/bin/env bash
# `pcdgen design` through the real command line: the report, JSON and spec fragment, a quiet
# Ipopt, a fragment that reads back as a valid spec, and refusals without partial output.
set -euo pipefail
source "$(dirname "$0")/common.sh"

"$pcdgen" design "$top/systems/vertical_coin.yaml" --fragment "$work/frag.yaml" --json "$work/d.json" \
  > "$work/out.md" 2> "$work/err.txt" || fail "design failed: $(cat "$work/err.txt")"
grep -q "## Suggested design" "$work/out.md" || fail "no report on stdout"
grep -qi "ipopt version\|EXIT:" "$work/out.md" "$work/err.txt" && fail "Ipopt printed although not asked to"
# The JSON is the object `analyze --json` embeds as controllability.design, whose keys
# tests/report/report_format_keys_test.cpp checks against docs/report-format.md.
"$pcdgen" analyze "$top/systems/vertical_coin.yaml" -q --json "$work/analysis.json" || fail "analyze failed"
python3 - "$work/d.json" "$work/analysis.json" <<'EOF' || fail "design --json is not analyze's controllability.design"
import json, sys
design, analysis = (json.load(open(f)) for f in sys.argv[1:])
sys.exit(design != analysis["controllability"]["design"])
EOF
grep -q "^    switching:" "$work/frag.yaml" || fail "fragment lacks control.pbsc.switching: $(cat "$work/frag.yaml")"
[ "$(grep -c '^      - {theta: ' "$work/frag.yaml")" -eq 3 ] || fail "fragment should hold three switching headings"

# --write-spec: the spec with the design put in is accepted and has the design's margin (the
# equilateral design's λ_min is ks² · 3/2 with the ks the coin's PBSC uses, its per-controller one
# where the spec has it; the written values keep 10 digits).
"$pcdgen" design "$top/systems/vertical_coin.yaml" --no-separation --write-spec "$work/designed.yaml" -q
grep -q "control.pbsc.switching: D-optimal" "$work/designed.yaml" || fail "no header in the written spec"
"$pcdgen" analyze "$work/designed.yaml" --no-design -q --json "$work/a.json" || fail "written spec rejected"
python3 - "$top/systems/vertical_coin.yaml" "$work/a.json" <<'EOF' || fail "written spec's margin is not the design's ks² · 3/2"
import json, sys, yaml
control = yaml.safe_load(open(sys.argv[1]))["control"]
ks = (control.get("pbsc", {}).get("gains") or {}).get("ks", control["gains"]["ks"])
def find(j):
    if isinstance(j, dict):
        if "switching_set" in j and "margin" in j["switching_set"]:
            return j["switching_set"]["margin"]
        for v in j.values():
            m = find(v)
            if m is not None:
                return m
    return None
margin = find(json.load(open(sys.argv[2])))
assert abs(margin - 1.5 * ks * ks) <= 1e-6 * 1.5 * ks * ks, (margin, 1.5 * ks * ks)
EOF

# --verbose-ipopt shows the solver's log.
"$pcdgen" design "$top/systems/hopping_robot.yaml" --no-separation --starts 1 --verbose-ipopt > "$work/v.txt" 2>&1
grep -q "EXIT:" "$work/v.txt" || fail "--verbose-ipopt printed no Ipopt log"

# Ipopt stopped before converging anywhere: exit 4, a clear message, no output files.
set +e
"$pcdgen" design "$top/systems/vertical_coin.yaml" --max-iterations 1 --json "$work/y.json" 2> "$work/err4.txt" > /dev/null
code=$?
set -e
[ "$code" -eq 4 ] || fail "unconverged design: exit $code, expected 4 ($(cat "$work/err4.txt"))"
grep -q "vertical_coin.yaml: error: no design: Ipopt did not converge from any of 8 starts (did not converge within the iteration limit)" \
  "$work/err4.txt" || fail "message: $(cat "$work/err4.txt")"
[ -e "$work/y.json" ] && fail "output written although no design was found"

# No control block: a located error, exit 1, no output files.
sed '/^control:/,$d' "$top/systems/vertical_coin.yaml" > "$work/no_control.yaml"
set +e
"$pcdgen" design "$work/no_control.yaml" --json "$work/x.json" --fragment "$work/x.yaml" 2> "$work/err2.txt"
code=$?
set -e
[ "$code" -eq 1 ] || fail "no control block: exit $code, expected 1"
grep -q "no_control.yaml:1:1: error: the spec has no 'control' block" "$work/err2.txt" || fail "message: $(cat "$work/err2.txt")"
[ -e "$work/x.json" ] || [ -e "$work/x.yaml" ] && fail "partial output left behind"

# A shape coordinate without bounds that is not an angle: nothing to design within. The leg's
# inertia gets an offset, ml (l² + 1), so that Hs stays positive definite for every l: the
# hopping robot's own Hs vanishes at l = 0, which an unbounded l reaches, and generate refuses that.
sed -e '/^bounds:/,/^  l:/d' -e 's/ml\*l^2/ml*(l^2 + 1)/g' "$top/systems/hopping_robot.yaml" |
  sed 's/switching: .*/switching: [{l: 0.5}, {l: 1.5}]/' > "$work/unbounded.yaml"
set +e
"$pcdgen" design "$work/unbounded.yaml" --no-separation 2> "$work/err3.txt" > /dev/null
code=$?
set -e
[ "$code" -eq 1 ] || fail "unbounded shape: exit $code, expected 1 ($(cat "$work/err3.txt"))"
grep -q "'l' has no bounds to design within" "$work/err3.txt" || fail "message: $(cat "$work/err3.txt")"
echo "design CLI: all checks passed"
