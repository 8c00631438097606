#!/usr/bin/env python3
"""tune_summary.py LOG OUT.json 'COMMAND': the part of a `pcdgen tune --log` that docs/results.md's
table shows (scripts/results_table.py), kept beside the committed tuned settings: the command
that tuned them, the limits it applied, the spec's and the tuned setting's figures on the
optimisation and on the fresh sample, and the tuned candidate's certification (stop level, and
for PBSC δm, εv, εv*'). The full log holds every candidate's runs and is not kept."""
import json
import sys


def main(log_path, out_path, command):
    log = json.load(open(log_path))
    best = log["candidates"][log["best"]]
    # A tuned gain at an end of its box: the box, not a constraint, stopped the search there.
    at_bound = [k["name"] for k, v in zip(log["coordinates"], best["values"])
                if min(abs(v - k["lower"]), abs(v - k["upper"])) <= 1e-6 * max(abs(k["lower"]), abs(k["upper"]))]
    summary = {
        "system": log["system"], "controller": log["controller"], "command": command,
        "quantile": log["quantile"], "runs": log["runs"], "validation_runs": log["validation_runs"],
        "limits": log["limits"], "optimisation": log["optimisation"], "validation": log["validation"],
        "tuned": {"values": dict(zip([k["name"] for k in log["coordinates"]], best["values"])),
                  "boxes": {k["name"]: [k["lower"], k["upper"]] for k in log["coordinates"]}, "at_bound": at_bound,
                  "certification": best["certification"], "constraints": best["constraints"]},
    }
    with open(out_path, "w") as f:
        json.dump(summary, f, indent=1, sort_keys=True)
        f.write("\n")


if __name__ == "__main__":
    main(*sys.argv[1:4])
