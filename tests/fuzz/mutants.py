#!/usr/bin/env python3
"""Deterministic mutants of spec files, for the mutation corpus (tests/fuzz/README in docs/testing.md).

Every mutant is a pure function of (seed, source file name, source text, index): the random
generator of mutant i of file F is random.Random(f"{seed}:{F}:{i}") (string seeds are hashed with
SHA-512, the same on every Python 3), so a failing mutant is reproduced by its name alone.

A mutant is 1 to 3 stacked operators, each a textual change that an attacker or a typing accident
could make: byte flips, line deletions/duplications/swaps, numbers replaced by extremes, keys
renamed, values changed in type (scalar, list, map), truncation, expression edits, indentation,
YAML features (anchors, tags, documents, duplicate keys), encodings. Operators that would only
turn the spec into a valid but legitimately slow one (more agents, larger exponents of a real
power) are not used: the corpus asserts that each spec finishes within seconds.
"""
import argparse
import os
import random
import re
import sys

# Numbers that break readers: zero, signs, the double range's ends, IEEE specials as YAML and as
# text, exponents beyond any double, integers beyond 64 bits, a subnormal, hex and octal forms, and
# a million (as an exponent or an agent count it must meet a resource bound, not run for minutes).
EXTREME_NUMBERS = [
    "0", "-1", "1", "-0", "0.0", "1e308", "-1e308", "1e309", "1e-320", "1e-400", "nan", ".nan",
    ".NaN", "inf", ".inf", "-.inf", "1e999999999", "99999999999999999999999999", "0x10", "0o17",
    "1_000", "2.5", "1e", "1.2.3", "--1", "+1", "1/0", "0/0", "1e-9", "123456789.123456789", "1000000",
]

# Keys of the spec format (generator/spec/spec_reader.cpp) plus near misses and junk.
KEYS = [
    "system", "description", "parameters", "coordinates", "kinetic_energy", "inertia_matrix",
    "potential_energy", "constraints", "actuation", "inputs", "tau", "actuators", "bounds", "control",
    "target", "potential", "gains", "pbvc", "pbsc", "profile", "switching", "stop", "kappa", "phi",
    "eps_r", "simulation", "q0", "dq0", "t_final", "dt", "agents", "count", "value", "unit", "s", "r",
    "realism", "design", "formation", "graph", "offsets", "position", "gain", "torque_limit",
    "systen", "Parameters", "coordinate", "kinetic-energy", "", "<<", "\"quoted key\"", "t", "pi", "sin",
]

# Values that change the YAML type of a node, or are YAML's own specials.
TYPE_VALUES = [
    "[]", "{}", "~", "null", "\"\"", "''", "true", "false", "[1, 2]", "{a: 1}", "[[1]]", "[{}]",
    "{value: {value: 1}}", "!!binary aGVsbG8=", "!!str 1", "!!int x", "!!float nan", "|\n  x", ">\n  y",
    "*undefined_alias", "&anchor 1", "? complex key\n: value", "[x, y, z, w, v]",
]

# Expression edits: operators, functions and tokens the parser must reject or handle.
EXPRESSION_INSERTS = [
    "+", "-", "*", "/", "^", "**", "(", ")", "()", "/0", "^-1", "^0.5", "^(1/3)", "*0", "0*", "/(x-x)",
    " sqrt(-1) ", " log(0) ", " exp(1000) ", " sinh(", " abs(", " undefined_name ", " θ ", " 1e308 ",
    " nan ", " pi ", " t ", ",", ";", "'", "\"", "\\", "%", "!", "&", "|", " 0^0 ", "^^", "..", "1..2",
    "sin(sin(sin(sin(x))))", " dtheta ", " ddx ", "\t",
    # Resource bounds and hidden zeros: huge powers, a zero denominator in disguise.
    "^30", "^1000000", "^(10^9)", "^9^9^9", "/(sin(theta)^2 + cos(theta)^2 - 1)",
]

INTERESTING_BYTES = b":[]{}-#'\"\t\x00\xff^()*/\n,&*!|>%@`\\ \xce\xb8\r"

NUMBER = re.compile(r"(?<![A-Za-z_0-9.])[-+]?\d+(?:\.\d*)?(?:[eE][-+]?\d+)?(?![A-Za-z_0-9])")
KEY = re.compile(r"^(\s*(?:- )?)([A-Za-z_][A-Za-z_0-9]*)(:)", re.M)
INLINE_KEY = re.compile(r"([{,]\s*)([A-Za-z_][A-Za-z_0-9]*)(:)")
SCALAR_VALUE = re.compile(r"^(\s*(?:- )?[A-Za-z_][A-Za-z_0-9]*:[ \t]+)([^#\n]+?)([ \t]*(?:#.*)?)$", re.M)


def lines_of(text):
    return text.split("\n")


def op_byte_flip(rng, data):
    if not data:
        return data, "flip-empty"
    b = bytearray(data)
    i = rng.randrange(len(b))
    if rng.random() < 0.5:
        b[i] ^= 1 << rng.randrange(8)
    else:
        b[i] = INTERESTING_BYTES[rng.randrange(len(INTERESTING_BYTES))]
    return bytes(b), "flip"


def op_line_delete(rng, data):
    ls = data.split(b"\n")
    del ls[rng.randrange(len(ls))]
    return b"\n".join(ls), "del"


def op_line_duplicate(rng, data):
    ls = data.split(b"\n")
    i = rng.randrange(len(ls))
    ls.insert(i, ls[i])
    return b"\n".join(ls), "dup"


def op_line_swap(rng, data):
    ls = data.split(b"\n")
    if len(ls) < 2:
        return data, "swap-none"
    i = rng.randrange(len(ls) - 1)
    ls[i], ls[i + 1] = ls[i + 1], ls[i]
    return b"\n".join(ls), "swap"


def op_truncate(rng, data):
    return data[: rng.randrange(len(data) + 1)], "trunc"


def op_indent(rng, data):
    ls = data.split(b"\n")
    i = rng.randrange(len(ls))
    if ls[i].startswith(b"  ") and rng.random() < 0.5:
        ls[i] = ls[i][2:]
    else:
        ls[i] = (b"\t" if rng.random() < 0.2 else b" " * rng.choice([1, 2, 3, 8])) + ls[i]
    return b"\n".join(ls), "indent"


def _replace_match(rng, data, pattern, group, choices, tag):
    text = data.decode("utf-8", "surrogateescape")
    matches = list(pattern.finditer(text))
    if not matches:
        return data, tag + "-none"
    m = rng.choice(matches)
    new = rng.choice(choices)
    text = text[: m.start(group)] + new + text[m.end(group) :]
    return text.encode("utf-8", "surrogateescape"), tag


def op_number(rng, data):
    return _replace_match(rng, data, NUMBER, 0, EXTREME_NUMBERS, "num")


def op_key_rename(rng, data):
    pattern = KEY if rng.random() < 0.7 else INLINE_KEY
    return _replace_match(rng, data, pattern, 2, KEYS, "key")


def op_type_change(rng, data):
    text = data.decode("utf-8", "surrogateescape")
    ls = text.split("\n")
    # Either a scalar value becomes another type, or a key with a nested block loses the block.
    keyed = [i for i, l in enumerate(ls) if KEY.match(l)]
    if not keyed:
        return data, "type-none"
    i = rng.choice(keyed)
    m = KEY.match(ls[i])
    rest = ls[i][m.end() :]
    indent = len(ls[i]) - len(ls[i].lstrip())
    if rest.strip() == "" or rest.strip().startswith("#"):
        j = i + 1
        while j < len(ls) and (ls[j].strip() == "" or len(ls[j]) - len(ls[j].lstrip()) > indent):
            j += 1
        ls[i] = ls[i][: m.end()] + " " + rng.choice(["1", "x", "[a, b]", "{}", "~", "[]"])
        del ls[i + 1 : j]
        return "\n".join(ls).encode("utf-8", "surrogateescape"), "type-block"
    value = rest.split("#")[0].strip()
    choice = rng.random()
    if choice < 0.3:
        new = "[" + value + "]"
    elif choice < 0.55:
        new = "{k: " + value + "}"
    elif choice < 0.65 and value.startswith("[") and value.endswith("]"):
        new = value[1:-1]
    elif choice < 0.75 and value.startswith("{") and value.endswith("}"):
        new = value[1:-1]
    else:
        new = rng.choice(TYPE_VALUES).replace("\n", "\n" + " " * (indent + 2))
    ls[i] = ls[i][: m.end()] + " " + new
    return "\n".join(ls).encode("utf-8", "surrogateescape"), "type"


# Where expressions are: a block value (`key: expr`), a list item (`- expr`) or a flow-map value
# (`{theta: w*t, ...}`): spans of text with no YAML punctuation, holding an operator or a name.
EXPRESSION_SPAN = re.compile(r"(?:(?<=: )|(?<=- )|(?<=\[)|(?<=, ))([A-Za-z0-9_.+\-*/^() ]*[A-Za-z*/^+()][A-Za-z0-9_.+\-*/^() ]*)"
                             r"(?=\s*(?:$|[,}\]#]))", re.M)
IDENTIFIER = re.compile(r"[A-Za-z_][A-Za-z_0-9]*")


def yaml_quoted(text):
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'


def edit_expression(rng, expr, names):
    """One edit of an expression text: an insertion, a renamed symbol, a dropped parenthesis, or
    deep nesting / a long chain (the parser's bounds)."""
    pos = rng.randrange(len(expr) + 1)
    action = rng.random()
    if action < 0.4:
        return expr[:pos] + rng.choice(EXPRESSION_INSERTS) + expr[pos:]
    idents = list(IDENTIFIER.finditer(expr))
    if action < 0.75 and idents:
        m = rng.choice(idents)
        # Mostly another name of this spec (a coordinate where a parameter was, a velocity where a
        # coordinate was: the model's checks), sometimes a name of nothing.
        pool = names if names and rng.random() < 0.7 else [
            "q", "dq", "ddtheta", "sinh", "x1", "pi", "t", "e", "E", "I", "int", "NaN", "Infinity", "x" * 300,
            m.group(0) + "_", "d" + m.group(0), "dd" + m.group(0)]
        return expr[: m.start()] + rng.choice(pool) + expr[m.end() :]
    parens = [k for k, c in enumerate(expr) if c in "()"]
    if action < 0.85 and parens:
        k = rng.choice(parens)
        return expr[:k] + expr[k + 1 :]
    depth = rng.choice([50, 1000, 10000])
    return expr[:pos] + ("(" * depth + "1" + ")" * depth if rng.random() < 0.5 else "+1" * depth) + expr[pos:]


def is_expression(text, m):
    """Not in a comment, and an operator or a single name (not the words of a description)."""
    span = m.group(1).strip()
    line_start = text.rfind("\n", 0, m.start(1)) + 1
    if not span or "#" in text[line_start : m.start(1)]:
        return False
    return any(c in span for c in "*/^+()") or IDENTIFIER.fullmatch(span) is not None


def op_expression(rng, data):
    text = data.decode("utf-8", "surrogateescape")
    spans = [m for m in EXPRESSION_SPAN.finditer(text) if is_expression(text, m)]
    if not spans:
        return data, "expr-none"
    m = rng.choice(spans)
    names = sorted(set(IDENTIFIER.findall(" ".join(x.group(1) for x in spans))))
    expr = edit_expression(rng, m.group(1).strip(), names)
    # Mostly quoted, so the edit reaches the expression parser rather than YAML's.
    new = yaml_quoted(expr) if rng.random() < 0.8 else expr
    return (text[: m.start(1)] + new + text[m.end(1) :]).encode("utf-8", "surrogateescape"), "expr"


FLOW_LIST = re.compile(r"\[([^\[\]\n]*)\]")


def op_list_edit(rng, data):
    """A flow list loses, repeats or gains an element: lengths that disagree (coordinates, agents'
    values, offsets, bounds), repeated names, empty lists."""
    text = data.decode("utf-8", "surrogateescape")
    lists = list(FLOW_LIST.finditer(text))
    if not lists:
        return data, "list-none"
    m = rng.choice(lists)
    items = [i.strip() for i in m.group(1).split(",")] if m.group(1).strip() else []
    action = rng.random()
    if action < 0.35 and items:
        del items[rng.randrange(len(items))]
    elif action < 0.65 and items:
        items.insert(rng.randrange(len(items) + 1), rng.choice(items))
    elif action < 0.8 and len(items) > 1:
        rng.shuffle(items)
    else:
        items.append(rng.choice(["0", "x", "theta", "[]", "{}", "1e308", "-1", "t"]))
    return (text[: m.start(1)] + ", ".join(items) + text[m.end(1) :]).encode("utf-8", "surrogateescape"), "list"


def op_yaml_feature(rng, data):
    text = data.decode("utf-8", "surrogateescape")
    choice = rng.randrange(9)
    if choice == 0:
        return ("---\n" + text + "\n---\n" + text).encode("utf-8", "surrogateescape"), "yaml-docs"
    if choice == 1:
        return ("\ufeff" + text).encode("utf-8", "surrogateescape"), "yaml-bom"
    if choice == 2:
        return text.replace("\n", "\r\n").encode("utf-8", "surrogateescape"), "yaml-crlf"
    if choice == 3:
        # An alias bomb: nine levels of nine aliases (a billion leaves if expanded naively).
        bomb = ["bomb0: &b0 [x, x, x, x, x, x, x, x, x]"]
        for k in range(1, 9):
            bomb.append(f"bomb{k}: &b{k} [" + ", ".join([f"*b{k - 1}"] * 9) + "]")
        bomb.append("description: *b8")
        return (text + "\n" + "\n".join(bomb) + "\n").encode("utf-8", "surrogateescape"), "yaml-bomb"
    ls = text.split("\n")
    keyed = [i for i, l in enumerate(ls) if KEY.match(l)]
    if choice == 4 and keyed:  # a duplicate key
        i = rng.choice(keyed)
        ls.insert(i + 1, ls[i])
        return "\n".join(ls).encode("utf-8", "surrogateescape"), "yaml-dupkey"
    if choice == 5:  # an alias to an anchor defined elsewhere
        values = [i for i, l in enumerate(ls) if SCALAR_VALUE.match(l)]
        if len(values) >= 2:
            a, b = rng.sample(values, 2)
            ma = SCALAR_VALUE.match(ls[a])
            mb = SCALAR_VALUE.match(ls[b])
            ls[a] = ma.group(1) + "&anc " + ma.group(2) + ma.group(3)
            ls[b] = mb.group(1) + "*anc" + mb.group(3)
            return "\n".join(ls).encode("utf-8", "surrogateescape"), "yaml-alias"
    if choice == 6:
        return (text + "\n" + rng.choice(["%YAML 1.2", "...", "!!map", "[", "{", "'", "- x", "? x", "@x",
                                           "\0", "key: [unterminated", "x: \"\\u0000\""]) + "\n").encode(
            "utf-8", "surrogateescape"), "yaml-tail"
    if choice == 7:
        values = [i for i, l in enumerate(ls) if SCALAR_VALUE.match(l)]
        if values:
            i = rng.choice(values)
            m = SCALAR_VALUE.match(ls[i])
            ls[i] = m.group(1) + rng.choice(["!!str ", "!!float ", "!!int ", "!custom ", "!!seq ", "!!null "]) + \
                m.group(2) + m.group(3)
            return "\n".join(ls).encode("utf-8", "surrogateescape"), "yaml-tag"
    # Non-UTF-8 or unusual Unicode in a value: Latin-1 bytes, an overlong form, a lone surrogate, RTL.
    values = [i for i, l in enumerate(ls) if SCALAR_VALUE.match(l)]
    if not values:
        return data, "yaml-none"
    i = rng.choice(values)
    m = SCALAR_VALUE.match(ls[i])
    junk = rng.choice(["\udcc3\udca9", "\udcc0\udc80", "\udced\udca0\udc80", "\u202e", "\u00e9", "\u0000",
                       "\U0001F600", "\u200b"])
    ls[i] = m.group(1) + m.group(2) + junk + m.group(3)
    return "\n".join(ls).encode("utf-8", "surrogateescape"), "yaml-text"


OPERATORS = [
    (op_byte_flip, 3), (op_line_delete, 3), (op_line_duplicate, 2), (op_line_swap, 1), (op_truncate, 2),
    (op_indent, 1), (op_number, 4), (op_key_rename, 3), (op_type_change, 3), (op_expression, 8),
    (op_list_edit, 3), (op_yaml_feature, 2),
]


def mutate(seed, name, data, index):
    rng = random.Random(f"{seed}:{name}:{index}")
    ops = []
    for _ in range(rng.choice([1, 1, 1, 2, 2, 3])):
        op = rng.choices([o for o, _ in OPERATORS], weights=[w for _, w in OPERATORS])[0]
        data, tag = op(rng, data)
        ops.append(tag)
    return data, "+".join(ops)


def spec_files(arguments):
    """The files named, with each directory named replaced by its *.yaml files (sorted)."""
    files = []
    for a in arguments:
        if os.path.isdir(a):
            files += sorted(os.path.join(a, f) for f in os.listdir(a) if f.endswith(".yaml"))
        else:
            files.append(a)
    return files


def corpus(seed, sources, per_source):
    """[(mutant name, bytes)] in a fixed order: per source file (sorted), per index."""
    out = []
    for path in sorted(sources, key=os.path.basename):
        base = os.path.splitext(os.path.basename(path))[0]
        with open(path, "rb") as f:
            original = f.read()
        for i in range(per_source):
            data, tags = mutate(seed, base, original, i)
            out.append((f"{base}-{i:03d}", data, tags))
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--seed", default="pcdgen-mutants-1")
    parser.add_argument("--per-source", type=int, default=110)
    parser.add_argument("--out", required=True, help="directory to write NAME.yaml files into")
    parser.add_argument("sources", nargs="+")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    for name, data, tags in corpus(args.seed, spec_files(args.sources), args.per_source):
        with open(os.path.join(args.out, name + ".yaml"), "wb") as f:
            f.write(data)
        print(name, tags)


if __name__ == "__main__":
    sys.exit(main())
