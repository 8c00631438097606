#!/usr/bin/env bash
# `pcdgen import-urdf` (docs/urdf.md): systems/urdf/wmr.urdf passes check_urdf; its imported spec
# analyses to the same M, Ds and β as systems/wmr.yaml (compared as expressions and numbers by
# same_matrices.py); hostile inputs (malformed XML, a missing joint, a joint of the wrong type, a
# name that is no identifier, a .xacro, wheels that are not a differential drive) are located
# errors with exit 1 and no output file.
set -uo pipefail
source "$(dirname "$0")/../cli/common.sh"
urdf="$top/systems/urdf/wmr.urdf"
wheels=left_wheel_joint,right_wheel_joint
if command -v check_urdf > /dev/null; then
  check_urdf "$urdf" > "$work/check.log" 2>&1 || fail "check_urdf refuses $urdf: $(cat "$work/check.log")"
else
  echo "note: check_urdf (liburdfdom-tools) is not installed: not run"
fi

"$pcdgen" import-urdf "$urdf" --wheels "$wheels" --caster caster_joint -o "$work/new/wmr_imported.yaml" 2> "$work/import.err" ||
  fail "import failed: $(cat "$work/import.err")"
grep -q "PLACEHOLDER GOAL" "$work/new/wmr_imported.yaml" || fail "no placeholder goal in the imported spec"
"$pcdgen" analyze "$top/systems/wmr.yaml" --no-design --json "$work/reference.json" -q || fail "analyze wmr.yaml"
"$pcdgen" analyze "$work/new/wmr_imported.yaml" --no-design --json "$work/imported.json" -q || fail "analyze the imported spec"
python3 "$top/tests/urdf/same_matrices.py" "$work/reference.json" "$work/imported.json" || fail "M, Ds, beta differ"
# The spec an editor sees: valid against docs/spec.schema.json (when python3-jsonschema is there).
if python3 -c 'import jsonschema, yaml' 2> /dev/null; then
  python3 - "$top/docs/spec.schema.json" "$work/new/wmr_imported.yaml" << 'PY' || fail "the imported spec does not match the schema"
import json, sys
import jsonschema, yaml
jsonschema.validate(yaml.safe_load(open(sys.argv[2])), json.load(open(sys.argv[1])))
PY
fi
# `-` is standard output, with the same bytes.
"$pcdgen" import-urdf "$urdf" --wheels "$wheels" --caster caster_joint -o - > "$work/stdout.yaml" || fail "-o -"
cmp -s "$work/stdout.yaml" "$work/new/wmr_imported.yaml" || fail "-o - differs from the file"

# A wheel joint with its axis reversed: the importer flips that input's sign, so the wheel torque
# still drives forward; the dynamics are unchanged.
sed 's|<axis xyz="0 1 0"/>|<axis xyz="0 -1 0"/>|' "$urdf" | awk 'BEGIN{n=0} /<axis xyz="0 -1 0"\/>/{n++; if(n==2){sub("0 -1 0","0 1 0")}} {print}' > "$work/flipped.urdf"
"$pcdgen" import-urdf "$work/flipped.urdf" --wheels "$wheels" --caster caster_joint -o "$work/flipped.yaml" -q || fail "flipped axis"
grep -q "x: cos(theta)\*(u_right + (-u_left))/rw" "$work/flipped.yaml" || fail "the reversed left axis is not taken: $(grep 'x:' "$work/flipped.yaml")"

# Hostile inputs: exit 1, a located message, no output.
expect_error() {  # FILE PATTERN ARGS...: the import of FILE fails with PATTERN at a location
  local file=$1 pattern=$2
  shift 2
  rm -f "$work/out.yaml"
  "$pcdgen" import-urdf "$file" "$@" -o "$work/out.yaml" > /dev/null 2> "$work/err"
  local code=$?
  [ "$code" -eq 1 ] || fail "exit $code (expected 1) for $file $*: $(cat "$work/err")"
  grep -qE -- "$pattern" "$work/err" || fail "message for $file lacks '$pattern': $(cat "$work/err")"
  [ ! -e "$work/out.yaml" ] || fail "an output was written for $file"
}
head -c 1200 "$urdf" > "$work/truncated.urdf"
expect_error "$work/truncated.urdf" "truncated.urdf:[0-9]+:[0-9]+: error: malformed XML" --wheels "$wheels"
printf '<robot name="wmr"><link name="a"></robot>\n' > "$work/mismatched.urdf"
expect_error "$work/mismatched.urdf" "mismatched.urdf:1:[0-9]+: error: malformed XML" --wheels "$wheels"
expect_error "$urdf" "wmr.urdf:[0-9]+:[0-9]+: error: no joint 'front_wheel_joint' \(the left wheel\)" --wheels front_wheel_joint,right_wheel_joint
line=$(grep -n '<joint name="caster_joint"' "$urdf" | cut -d: -f1)
expect_error "$urdf" "wmr.urdf:$line:[0-9]+: error: joint 'caster_joint' is continuous and moves" --wheels "$wheels"
sed 's|<joint name="right_wheel_joint" type="continuous">|<joint name="right_wheel_joint" type="prismatic"><limit lower="0" upper="1" effort="1" velocity="1"/>|' "$urdf" > "$work/prismatic.urdf"
line=$(grep -n '<joint name="right_wheel_joint"' "$work/prismatic.urdf" | cut -d: -f1)
expect_error "$work/prismatic.urdf" "prismatic.urdf:$line:[0-9]+: error: joint 'right_wheel_joint' \(the right wheel\) is prismatic" --wheels "$wheels" --caster caster_joint
sed 's|left_wheel_joint|left-wheel|g' "$urdf" > "$work/dash.urdf"
line=$(grep -n '<joint name="left-wheel"' "$work/dash.urdf" | cut -d: -f1)
expect_error "$work/dash.urdf" "dash.urdf:$line:[0-9]+: error: joint 'left-wheel' \(the left wheel\):" --wheels left-wheel,right_wheel_joint --caster caster_joint
sed 's|<robot name="wmr">|<robot name="my robot">|' "$urdf" > "$work/robotname.urdf"
expect_error "$work/robotname.urdf" "robotname.urdf: error: the system name 'my robot' \(the URDF robot's name\).*--system" --wheels "$wheels" --caster caster_joint
"$pcdgen" import-urdf "$work/robotname.urdf" --wheels "$wheels" --caster caster_joint --system wmr2 -o "$work/named.yaml" -q ||
  fail "--system does not replace a robot name that is no identifier"
grep -q "^system: wmr2$" "$work/named.yaml" || fail "--system not used"
cp "$urdf" "$work/robot.urdf.xacro"
expect_error "$work/robot.urdf.xacro" "robot.urdf.xacro: error: a xacro file: expand it" --wheels "$wheels"
expect_error "$urdf" "error: --wheels names two joints" --wheels left_wheel_joint
sed 's|<origin xyz="0 -0.1 0.0325" rpy="0 0 0"/>|<origin xyz="0.05 -0.1 0.0325" rpy="0 0 0"/>|' "$urdf" > "$work/staggered.urdf"
expect_error "$work/staggered.urdf" "staggered.urdf:[0-9]+:[0-9]+: error: the wheels are not side by side" --wheels "$wheels" --caster caster_joint
expect_error "$urdf" "wmr.urdf:[0-9]+:[0-9]+: error: the left wheel 'right_wheel_joint' lies at y = -0.1 m" --wheels right_wheel_joint,left_wheel_joint --caster caster_joint
sed 's|<cylinder radius="0.0325" length="0.02"/>|<box size="0.065 0.02 0.065"/>|' "$urdf" > "$work/nocylinder.urdf"
expect_error "$work/nocylinder.urdf" "nocylinder.urdf:[0-9]+:[0-9]+: error: wheel link 'left_wheel' has no collision cylinder" --wheels "$wheels" --caster caster_joint
printf '<robot name="wmr"><link name="a"/><joint name="j" type="continuous"><parent link="a"/><child link="missing"/></joint></robot>\n' > "$work/invalid.urdf"
expect_error "$work/invalid.urdf" "invalid.urdf:1:1: error: not a valid URDF" --wheels "$wheels"
expect_error "$work/absent.urdf" "absent.urdf: error: cannot open the URDF file" --wheels "$wheels"
expect_error /dev/zero "/dev/zero: error: (the URDF file is larger|not a URDF)" --wheels "$wheels"
echo "urdf import: all checks passed"
