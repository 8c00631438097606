"""The clearance of a simulate() run to the spec's control.obstacles (docs/obstacles.md), as
`pcdgen simulate` adds it: the run's t and q go, as a CSV, to `pcdgen clearance`, which computes it
with the command line's own function (generator/sim/clearance.hpp), and its columns come back as
arrays `clearance_<name>` and its summary block as summary["clearance"]. The spec is the bytes
compile() built the module from (a private copy under its name), not the file as it is now. A spec
without obstacles is asked once per module, then skipped."""

import json
import os
import shutil
import tempfile

from . import _cli


def add(module, run):
    """Adds the clearance arrays and summary["clearance"] to `run` (a dict) when the spec has obstacles."""
    if getattr(module, "_clearance_names", None) == [] or getattr(module, "_spec_bytes", None) is None:
        return run
    import numpy as np

    directory = tempfile.mkdtemp(prefix="pcdgen-clearance-")  # mode 0700
    try:
        spec = os.path.join(directory, module._spec_name)
        with open(spec, "wb") as f:
            f.write(module._spec_bytes)
        arguments = ["clearance", spec]
        if module._clearance_names is not None:  # known to have obstacles: the run's CSV at once
            csv = os.path.join(directory, "run.csv")
            with open(csv, "w") as f:
                f.write(",".join(["t"] + list(module.coordinate_names)) + "\n")
                for t, q in zip(run["t"], run["q"]):
                    f.write(",".join(repr(float(x)) for x in [t] + list(q)) + "\n")  # round-trip exact
            arguments += ["--csv", csv]
        try:
            answer = json.loads(_cli.run(arguments))
        except _cli.CliError as e:  # it names the private copy; the user's spec is the one compiled
            stderr = e.stderr.replace(spec, module._spec_file)
            raise _cli.CliError(e.argv, e.returncode, stderr) from None
    finally:
        shutil.rmtree(directory, ignore_errors=True)
    module._clearance_names = list(answer["names"])
    if module._clearance_names and "columns" not in answer:
        return add(module, run)  # the first run of a spec with obstacles: now with its CSV
    for name in module._clearance_names:
        run["clearance_" + name] = np.array(answer["columns"][name], dtype=float)
    if module._clearance_names:
        run["summary"]["clearance"] = answer["clearance"]
    return run
