"""Whether two analyze JSON reports have the same M, Ds and beta (tests/urdf/urdf_import_test.sh):
the parameters' values agree numerically, and each entry, read by sympy with the report's own
symbols (report-format.md), is the same function of theta: their difference is simplified to zero
and also evaluated at sample angles with each report's parameter values."""
import json
import math
import sys

import sympy as sp


def matrices(path):
    report = json.load(open(path))
    names = (report["coordinates"]["s"] + report["coordinates"]["r"] + report["coordinates"]["velocities"]
             + list(report["parameters"]) + report["actuation"]["inputs"] + list(report["control"].get("gains", {}))
             + ["t"])
    syms = {n: sp.Symbol(n, real=True) for n in names}
    syms["pi"] = sp.pi
    read = {key: sp.Matrix([[sp.sympify(e, locals=syms) for e in row] for row in report["matrices"][key]])
            for key in ("M", "Ds", "beta")}
    values = {syms[p]: v for p, v in report["parameters"].items()}
    return report, read, values, syms


def main(reference_path, imported_path):
    ref, ref_m, ref_values, ref_syms = matrices(reference_path)
    imp, imp_m, imp_values, imp_syms = matrices(imported_path)
    problems = []
    for name in ("m", "Ic", "d", "c", "rw"):
        a, b = ref["parameters"][name], imp["parameters"][name]
        if not math.isclose(a, b, rel_tol=1e-9, abs_tol=1e-12):
            problems.append("parameter %s: %r (reference) != %r (imported)" % (name, a, b))
    theta = sp.Symbol("theta", real=True)
    for key in ("M", "Ds", "beta"):
        A = ref_m[key].subs({ref_syms["theta"]: theta})
        B = imp_m[key].subs({imp_syms["theta"]: theta})
        if A.shape != B.shape:
            problems.append("%s: shape %s != %s" % (key, A.shape, B.shape))
            continue
        # Symbolically: both reports use the same parameter names, so the entries must agree as expressions.
        B_as_A = B.subs({s: sp.Symbol(str(s), real=True) for s in B.free_symbols})
        A_real = A.subs({s: sp.Symbol(str(s), real=True) for s in A.free_symbols})
        if sp.simplify(A_real - B_as_A) != sp.zeros(*A.shape):
            problems.append("%s differs as expressions: %s vs %s" % (key, A, B))
        # Numerically, with each report's own parameter values.
        for angle in (0.0, 0.3, 1.1, 2.5, -2.0):
            a = A.subs(ref_values).subs({theta: angle}).evalf()
            b = B.subs(imp_values).subs({theta: angle}).evalf()
            if any(abs(float(x) - float(y)) > 1e-9 * (1 + abs(float(x))) for x, y in zip(a, b)):
                problems.append("%s at theta = %g: %s vs %s" % (key, angle, a, b))
    if problems:
        sys.exit("imported report differs from the reference:\n  " + "\n  ".join(problems))
    print("same M, Ds, beta: %s" % ", ".join("%s = %g" % (p, imp["parameters"][p]) for p in ("m", "Ic", "d", "c", "rw")))


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
