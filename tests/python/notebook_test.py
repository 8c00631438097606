"""The example notebook (examples/notebook/vertical_coin.ipynb) executed as a user would, by
`jupyter nbconvert --execute` on Debian's python3 kernel: every cell runs without an error, both
figures come out as PNGs, the study prints its four cells, and the notebook's PBVC stopping time
is the command line's for the same spec and settings (an independent run, through the CLI)."""

import json
import os
import re
import subprocess
import sys
import tempfile

SOURCE = os.environ["PCDGEN_SOURCE_DIR"]
PCDGEN = os.environ["PCDGEN"]
NOTEBOOK = os.path.join(SOURCE, "examples", "notebook", "vertical_coin.ipynb")


def main():
    try:
        import nbconvert  # noqa: F401  (Debian: python3-nbconvert, python3-ipykernel)
        import ipykernel  # noqa: F401
    except ImportError as e:
        print("skip: %s" % e)
        return 77
    work = tempfile.mkdtemp(prefix="pcdgen-notebook-test-")
    env = dict(os.environ, PCDGEN_CACHE_DIR=os.path.join(work, "cache"), PYDEVD_DISABLE_FILE_VALIDATION="1")
    r = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute", "--output-dir", work,
                        "--ExecutePreprocessor.timeout=600", NOTEBOOK],
                       cwd=os.path.dirname(NOTEBOOK), env=env, stdin=subprocess.DEVNULL, capture_output=True,
                       text=True, timeout=900)
    failures = []

    def check(condition, message):
        if not condition:
            failures.append(message)
            print("FAIL: " + message)

    check(r.returncode == 0, "nbconvert exit %d:\n%s" % (r.returncode, r.stderr[-3000:]))
    if r.returncode != 0:
        return 1
    with open(os.path.join(work, "vertical_coin.ipynb"), encoding="utf-8") as f:
        executed = json.load(f)
    outputs = [o for c in executed["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
    check(not [o for o in outputs if o["output_type"] == "error"], "a cell raised an error")
    text = "".join("".join(o.get("text", "")) for o in outputs if o["output_type"] == "stream")
    pngs = [o for o in outputs if "image/png" in o.get("data", {})]
    check(len(pngs) == 2, "%d PNG figures, not 2 (run.plot(), study.plot())" % len(pngs))

    cells = re.findall(r"^(pbvc|pbsc) (0\.0|0\.2) success rate (\S+)$", text, re.M)
    check(len(cells) == 4, "the study printed %d cells, not 4:\n%s" % (len(cells), text))
    for controller, error, rate in cells:
        check(rate != "None" and 0.0 <= float(rate) <= 1.0, "%s at %s: success rate %s" % (controller, error, rate))

    # The notebook's PBVC against the command line's, same spec, controller and t_final.
    m = re.search(r"^pbvc: t_stop = (\S+) s", text, re.M)
    check(m is not None, "no PBVC stopping time in:\n%s" % text)
    cli = subprocess.run([PCDGEN, "simulate", os.path.join(SOURCE, "systems", "vertical_coin.yaml"), "--controller",
                          "pbvc", "--t-final", "20", "--out", os.path.join(work, "cli"), "-q"],
                         env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=600)
    check(cli.returncode == 0, "pcdgen simulate: exit %d\n%s" % (cli.returncode, cli.stderr))
    if m and cli.returncode == 0:
        with open(os.path.join(work, "cli", "vertical_coin-pbvc.json"), encoding="utf-8") as f:
            t_stop = json.load(f)["t_stop"]
        check(float(m.group(1)) == float("%.3g" % t_stop),
              "the notebook's PBVC t_stop %s, the command line's %r" % (m.group(1), t_stop))
    print("notebook: %d failures" % len(failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
