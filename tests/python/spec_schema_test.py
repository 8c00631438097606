"""docs/spec.schema.json, the spec format as a JSON Schema for editors (docs/spec-format.md,
"Editor support"), checked three ways:

1. every spec of systems/, examples/ and tests/ (not tests/bad_input) that the schema refuses is
   refused by the pcdgen command line too: the schema never flags a spec pcdgen accepts. The
   command line runs only on those few, so the test takes a second or two;
2. of tests/bad_input/specs, the schema refuses exactly the structural faults listed in
   STRUCTURAL (an unknown key, a missing required key, a wrong type, a bad name, a value out of
   its range); the others are faults of expressions, names across blocks or Sec. II, which only
   pcdgen can see;
3. the schema and the key tables of docs/spec-format.md list the same keys, both ways.

The specs are read as YAML 1.2 (the version editors' language servers use): `1e-3` is a number,
`yes` a string. Run as `python3 -m pytest tests/python/spec_schema_test.py` with PCDGEN (the command line) set
(ctest sets it and PCDGEN_SOURCE_DIR); without python3-jsonschema or PyYAML it skips.
"""

import json
import os
import re
import subprocess
import tempfile

import pytest

jsonschema = pytest.importorskip("jsonschema", reason="scripts/install-deps.sh installs python3-jsonschema")
yaml = pytest.importorskip("yaml", reason="scripts/install-deps.sh installs python3-yaml")

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]  # conftest.py sets it when the caller did not
SCHEMA = os.path.join(SOURCE, "docs", "spec.schema.json")
DOCUMENT = os.path.join(SOURCE, "docs", "spec-format.md")
BAD_INPUT = os.path.join(SOURCE, "tests", "bad_input", "specs")

# The bad-input specs whose fault the schema sees, each with it; every other one is caught only
# by pcdgen (expressions, limits, names across blocks, Sec. II), or is not YAML (NOT_YAML).
STRUCTURAL = {
    "actuator_current_limit_alone": "current_limit without stall_current (the DC-motor model)",
    "actuator_delay_not_integer": "delay 1.5 is not a whole number",
    "actuator_delay_too_long": "delay 65 is beyond 64",
    "actuator_negative_lag": "lag < 0",
    "actuator_negative_rotor_inertia": "rotor_inertia < 0",
    "actuator_gear_efficiency_above_one": "gear_efficiency > 1",
    "actuator_gear_efficiency_zero": "gear_efficiency <= 0",
    "actuator_gear_efficiency_not_a_number": "gear_efficiency: high",
    "actuator_gear_efficiency_alone": "gear_efficiency without stall_torque",
    "actuator_negative_torque_limit": "torque_limit <= 0",
    "actuator_no_load_speed_alone": "no_load_speed without stall_torque",
    "actuator_not_a_mapping": "an actuator is a mapping",
    "actuator_not_a_number": "lag: fast",
    "actuator_unknown_key": "unknown key torque_limt",
    "traction_mu_zero": "mu <= 0",
    "traction_command_margin_above_one": "command_margin > 1",
    "obstacles_unknown_key": "unknown key disks in control.obstacles",
    "units_bad_text": "a unit with ';'",
    "traction_unknown_key": "unknown key forse in a traction contact",
    "design_points_zero": "points: 0",
    "design_unknown_key": "unknown key pionts",
    "missing_coordinate_list": "coordinates without r",
    "missing_required_key": "no constraints",
    "name_with_newline": "a parameter name with a newline",
    "reserved_name_int": "a parameter named int",
    "reserved_name_sin": "a parameter named sin",
    "unknown_nested_key": "unknown key q in coordinates",
    "unknown_top_level_key": "unknown key desciption",
    "unsafe_name_double_underscore": "a name with __",
    "wrong_type_coordinates_scalar": "coordinates.s is a scalar",
    "wrong_type_parameter_map_value": "value: 0.2 kg",
    "wrong_type_parameter_value": "a parameter 'heavy'",
}
NOT_YAML = {"invalid_utf8": "a byte that is not UTF-8", "yaml_syntax_error": "an unclosed flow list"}

# Where the key tables of docs/spec-format.md sit in a spec: the heading a table is under, and
# the path its keys are relative to (`*`: any name of a map keyed by names).
SECTIONS = {
    "Top level": "",
    "`parameters`": "parameters.*",
    "`coordinates`": "coordinates",
    "`kinetic_energy` / `inertia_matrix`": "",
    "`potential_energy`": "",
    "`constraints`": "",
    "`actuation`": "actuation",
    "`actuation.actuators`": "actuation.actuators.*",
    "`bounds`": "bounds.*",
    "`agents`": "agents",
    "`control`": "control",
    "`control.potential.formation` (eq. (36))": "control.potential.formation",
    "`control.obstacles`": "control.obstacles",
    "`control.pbvc`": "control.pbvc",
    "`control.pbsc`": "control.pbsc",
    "`design`": "design",
    "`simulation`": "simulation",
    "`simulation.realism`": "simulation.realism",
    "`plant`": "plant",
    "`plant.joints`": "plant.joints.*",
    "`traction`": "traction",
    "`traction.contacts`": "traction.contacts.*",
}

class Yaml12Loader(yaml.SafeLoader):
    """PyYAML with the YAML 1.2 core schema's scalars instead of YAML 1.1's (no yes/no/on/off
    booleans, no sexagesimals or dates; 1e-3 is a float), as editors read a spec."""


Yaml12Loader.yaml_implicit_resolvers = {}
for tag, pattern, first in [
    ("null", r"^(?:~|null|Null|NULL|)$", "~nN"),
    ("bool", r"^(?:true|True|TRUE|false|False|FALSE)$", "tTfF"),
    ("int", r"^(?:[-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$", "-+0123456789"),
    ("float", r"^(?:[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?|[-+]?\.(?:inf|Inf|INF)"
              r"|\.(?:nan|NaN|NAN))$", "-+0123456789."),
]:
    Yaml12Loader.add_implicit_resolver("tag:yaml.org,2002:" + tag, re.compile(pattern), list(first))


def load_spec(path):
    with open(path, "rb") as f:
        return yaml.load(f.read().decode("utf-8"), Loader=Yaml12Loader)


def schema_errors(validator, path):
    """The schema's complaints about the spec at `path` (a list of strings; empty: valid)."""
    try:
        document = load_spec(path)
    except (UnicodeDecodeError, yaml.YAMLError) as e:
        return ["not YAML 1.2 text: %s" % str(e).splitlines()[0]]
    return ["%s: %s" % ("/".join(map(str, e.absolute_path)) or "(top)", e.message[:200])
            for e in validator.iter_errors(document)]


def specs_outside_bad_input():
    out = []
    for top in ("systems", "examples", "tests"):
        for folder, dirs, files in os.walk(os.path.join(SOURCE, top)):
            dirs[:] = sorted(d for d in dirs if os.path.join(folder, d) != BAD_INPUT)
            out += [os.path.join(folder, f) for f in sorted(files) if f.endswith((".yaml", ".yml"))]
    return out


@pytest.fixture(scope="module")
def schema():
    with open(SCHEMA, encoding="utf-8") as f:
        return json.load(f)


@pytest.fixture(scope="module")
def validator(schema):
    return jsonschema.Draft202012Validator(schema)


def test_the_schema_is_a_valid_2020_12_schema(schema):
    jsonschema.Draft202012Validator.check_schema(schema)


# --- 1. every spec the schema refuses is one that pcdgen refuses too (exit 1) ---------------------------


def test_specs_the_schema_refuses_pcdgen_refuses(validator, pcdgen_binary):
    specs = specs_outside_bad_input()
    assert len(specs) >= 30, "only %d specs found outside tests/bad_input (is PCDGEN_SOURCE_DIR right?)" % len(specs)
    refused = {p: e for p in specs if (e := schema_errors(validator, p))}
    wrong = []
    for path, errors in refused.items():
        with tempfile.TemporaryDirectory() as tmp:
            r = subprocess.run([pcdgen_binary, "analyze", path, "--no-design", "-q", "--json",
                                os.path.join(tmp, "r.json")], stdin=subprocess.DEVNULL, capture_output=True,
                               timeout=120)
        if r.returncode != 1:
            wrong.append("%s: the schema refuses it (%s) but pcdgen exits %d" % (path, errors[0], r.returncode))
    print("%d specs outside tests/bad_input: %d valid by the schema, %d refused by the schema and by pcdgen" %
          (len(specs), len(specs) - len(refused), len(refused)))
    assert not wrong, "\n".join(wrong)


# --- 2. of tests/bad_input/specs, the schema refuses exactly the structural faults ------------------------


@pytest.fixture(scope="module")
def bad_input_refused(validator):
    """The bad-input specs' names, and those the schema refuses."""
    names = sorted(f[:-5] for f in os.listdir(BAD_INPUT) if f.endswith(".yaml"))
    refused = set()
    for name in names:
        errors = schema_errors(validator, os.path.join(BAD_INPUT, name + ".yaml"))
        if errors:
            refused.add(name)
            print("  bad_input/%s: %s" % (name, errors[0]))
    print("tests/bad_input: %d specs, %d refused by the schema (%d structural, %d not YAML), %d left to pcdgen" %
          (len(names), len(refused), len(refused & set(STRUCTURAL)), len(refused & set(NOT_YAML)),
           len(names) - len(refused)))
    return names, refused


@pytest.mark.parametrize("name", sorted(set(STRUCTURAL) | set(NOT_YAML)))
def test_the_schema_refuses_the_structural_fault(bad_input_refused, name):
    names, refused = bad_input_refused
    assert name in names, "tests/bad_input/specs/%s.yaml is listed here but does not exist" % name
    assert name in refused, "the schema accepts tests/bad_input/specs/%s.yaml (%s)" % (
        name, STRUCTURAL.get(name) or NOT_YAML[name])


def test_the_schema_refuses_no_other_bad_input(bad_input_refused):
    _, refused = bad_input_refused
    others = sorted(refused - set(STRUCTURAL) - set(NOT_YAML))
    assert not others, ("the schema refuses tests/bad_input/specs/%s.yaml, which STRUCTURAL does not list: add them "
                        "with their fault if that is right" % ", ".join(others))


# --- edits of the vertical coin: what the schema must accept and refuse beyond the files ------------------


ACCEPT = {
    "coordinates.angles": lambda s: s["coordinates"].update(angles=["theta"]),
    "a number written as a string": lambda s: s["parameters"].update(m="2.5"),
    "inertia_matrix instead of kinetic_energy": lambda s: (
        s.pop("kinetic_energy"), s.update(inertia_matrix=[["m", 0, 0, 0], [0, "m", 0, 0], [0, 0, "J", 0],
                                                          [0, 0, 0, "Ih"]])),
    "settle: false and dq0 by coordinate": lambda s: (s["control"]["pbsc"].update(settle=False),
                                                      s["simulation"].update(dq0={"phi": 1, "x": "rho"})),
}
REFUSE = {
    "an angle listed twice": lambda s: s["coordinates"].update(angles=["theta", "theta"]),
    "both kinetic_energy and inertia_matrix": lambda s: s.update(inertia_matrix=[["m"]]),
    "neither kinetic_energy nor inertia_matrix": lambda s: s.pop("kinetic_energy"),
    "control.pbsc.delta_o (removed)": lambda s: s["control"]["pbsc"].update(delta_o=0.1),
    "settle: yes": lambda s: s["control"]["pbsc"].update(settle="yes"),
    "dq0: zeros": lambda s: s["simulation"].update(dq0="zeros"),
    "a bound of three values": lambda s: s["bounds"].update(theta=[0, 1, 2]),
    "realism.noise_s < 0": lambda s: s["simulation"].update(realism={"noise_s": -1}),
    "a gain override in the parameter form": lambda s: s["control"]["pbsc"].update(gains={"ks": {"value": 1}}),
    "a name ending in _": lambda s: s["actuation"].update(inputs=["u_roll_", "u_steer"]),
}


def edited_coin(change):
    spec = load_spec(os.path.join(SOURCE, "systems", "vertical_coin.yaml"))
    change(spec)
    return spec


@pytest.mark.parametrize("what", sorted(ACCEPT))
def test_the_schema_accepts_the_coin_edited(validator, what):
    errors = list(validator.iter_errors(edited_coin(ACCEPT[what])))
    assert not errors, "the schema refuses the coin with %s: %s" % (what, errors[0].message[:200])


@pytest.mark.parametrize("what", sorted(REFUSE))
def test_the_schema_refuses_the_coin_edited(validator, what):
    assert not validator.is_valid(edited_coin(REFUSE[what])), "the schema accepts the coin with %s" % what


# --- 3. the schema and the key tables of docs/spec-format.md list the same keys, both ways ----------------


def schema_keys(schema):
    """Every fixed key of the schema as a dotted path (`*`: any name of a map)."""
    defs = schema.get("$defs", {})
    keys = set()

    def walk(node, path, seen):
        if isinstance(node, list):
            for n in node:
                walk(n, path, seen)
            return
        if not isinstance(node, dict):
            return
        if "$ref" in node:
            name = node["$ref"].rsplit("/", 1)[-1]
            if (name, path) not in seen:
                walk(defs[name], path, seen | {(name, path)})
        for key, sub in node.get("properties", {}).items():
            keys.add(path + key)
            walk(sub, path + key + ".", seen)
        if isinstance(node.get("additionalProperties"), dict):
            walk(node["additionalProperties"], path + "*.", seen)
        for word in ("anyOf", "oneOf", "allOf", "items"):
            if word in node:
                walk(node[word], path, seen)

    walk(schema, "", frozenset())
    return keys


def cells(row):
    return [c.strip() for c in re.split(r"(?<!\\)\|", row.strip())[1:-1]]


def document_keys(text):
    """Every key of the key tables of spec-format.md (a table whose header starts with `key`) as a
    dotted path: its row's backticked names under the table's section (SECTIONS), and the keys of
    a mapping its type spells out (`{kappa: number, phi: number}`, `{formation: …}`); and the
    headings of key tables that SECTIONS does not place."""
    keys, unplaced, heading, in_table = set(), [], None, False
    for line in text.splitlines():
        m = re.match(r"^#{2,4} (.*)$", line)
        if m:
            heading = m.group(1).strip()
        if not line.startswith("|"):
            in_table = False
            continue
        row = cells(line)
        if not in_table:
            in_table = True
            is_key_table = row[0] == "key"
            if is_key_table and heading not in SECTIONS:
                unplaced.append(heading)
                is_key_table = False
            continue
        if not is_key_table or set(row[0]) <= set("-: "):
            continue
        parent = SECTIONS[heading]
        prefix = parent + "." if parent else ""
        for key in re.findall(r"`([^`]*)`", row[0]):
            keys.add(prefix + key)
            for mapping in re.findall(r"`\{([^}`]*)\}`", row[1]):
                for sub in mapping.split(","):
                    keys.add(prefix + key + "." + sub.split(":")[0].strip())
    return keys, unplaced


@pytest.fixture(scope="module")
def documented():
    with open(DOCUMENT, encoding="utf-8") as f:
        return document_keys(f.read())


def test_every_key_table_has_its_place(documented):
    _, unplaced = documented
    assert not unplaced, "docs/spec-format.md: the key tables under %r have no place in SECTIONS" % unplaced


def test_the_schema_walk_finds_the_keys(schema):
    in_schema = schema_keys(schema)
    assert len(in_schema) >= 60, "only %d keys found in the schema: the walk is broken" % len(in_schema)


def test_every_schema_key_is_documented(schema, documented):
    missing = sorted(schema_keys(schema) - documented[0])
    print("%d keys in the schema, %d in docs/spec-format.md" % (len(schema_keys(schema)), len(documented[0])))
    assert not missing, "docs/spec.schema.json has the keys %s, which the key tables of docs/spec-format.md do " \
        "not list" % missing


def test_every_documented_key_is_in_the_schema(schema, documented):
    missing = sorted(documented[0] - schema_keys(schema))
    assert not missing, "docs/spec-format.md lists the keys %s, which docs/spec.schema.json does not have" % missing
