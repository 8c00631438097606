"""The example notebook (examples/notebook/vertical_coin.ipynb) executed as a user would, by
`jupyter nbconvert --execute` on Debian's python3 kernel: every cell runs without an error, both
figures come out as PNGs, the study prints its four cells, and the notebook's PBVC stopping time
is the command line's for the same spec and settings (an independent run, through the CLI)."""

import json
import os
import re
import subprocess
import sys

import pytest

pytest.importorskip("nbconvert", reason="Debian: python3-nbconvert")
pytest.importorskip("ipykernel", reason="Debian: python3-ipykernel")


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    return str(tmp_path_factory.mktemp("notebook"))


@pytest.fixture(scope="module")
def env(work):
    return dict(os.environ, PCDGEN_CACHE_DIR=os.path.join(work, "cache"), PYDEVD_DISABLE_FILE_VALIDATION="1")


@pytest.fixture(scope="module")
def executed(source_dir, work, env):
    """The notebook's code cells' outputs after nbconvert ran it, and their printed text."""
    notebook = os.path.join(source_dir, "examples", "notebook", "vertical_coin.ipynb")
    r = subprocess.run([sys.executable, "-m", "nbconvert", "--to", "notebook", "--execute", "--output-dir", work,
                        "--ExecutePreprocessor.timeout=600", notebook],
                       cwd=os.path.dirname(notebook), env=env, stdin=subprocess.DEVNULL, capture_output=True,
                       text=True, timeout=900)
    assert r.returncode == 0, "nbconvert exit %d:\n%s" % (r.returncode, r.stderr[-3000:])
    with open(os.path.join(work, "vertical_coin.ipynb"), encoding="utf-8") as f:
        cells = json.load(f)["cells"]
    outputs = [o for c in cells if c["cell_type"] == "code" for o in c["outputs"]]
    text = "".join("".join(o.get("text", "")) for o in outputs if o["output_type"] == "stream")
    return outputs, text


def test_no_cell_raised(executed):
    outputs, _ = executed
    assert not [o for o in outputs if o["output_type"] == "error"], "a cell raised an error"


def test_both_figures(executed):
    outputs, _ = executed
    pngs = [o for o in outputs if "image/png" in o.get("data", {})]
    assert len(pngs) == 2, "%d PNG figures, not 2 (run.plot(), study.plot())" % len(pngs)


def test_study_prints_four_cells(executed):
    _, text = executed
    cells = re.findall(r"^(pbvc|pbsc) (0\.0|0\.2) success rate (\S+)$", text, re.M)
    assert len(cells) == 4, "the study printed %d cells, not 4:\n%s" % (len(cells), text)
    for controller, error, rate in cells:
        assert rate != "None" and 0.0 <= float(rate) <= 1.0, "%s at %s: success rate %s" % (controller, error, rate)


def test_pbvc_time_is_the_command_lines(executed, source_dir, pcdgen_binary, work, env):
    """The notebook's PBVC against the command line's, same spec, controller and t_final."""
    _, text = executed
    m = re.search(r"^pbvc: t_stop = (\S+) s", text, re.M)
    assert m is not None, "no PBVC stopping time in:\n%s" % text
    cli = subprocess.run([pcdgen_binary, "simulate", os.path.join(source_dir, "systems", "vertical_coin.yaml"),
                          "--controller", "pbvc", "--t-final", "20", "--out", os.path.join(work, "cli"), "-q"],
                         env=env, stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=600)
    assert cli.returncode == 0, "pcdgen simulate: exit %d\n%s" % (cli.returncode, cli.stderr)
    with open(os.path.join(work, "cli", "vertical_coin-pbvc.json"), encoding="utf-8") as f:
        t_stop = json.load(f)["t_stop"]
    assert float(m.group(1)) == float("%.3g" % t_stop), \
        "the notebook's PBVC t_stop %s, the command line's %r" % (m.group(1), t_stop)
