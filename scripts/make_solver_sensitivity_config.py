#!/usr/bin/env python3
"""Writes benchmarks/configs/solver-sensitivity.json from scripts/solver_variants.py (the
solvers) and benchmarks/configs/paper-planning.json (the scenes, world seeds and retry protocol;
not its flight.profile: the study flies the default, ideal vehicle).

    scripts/make_solver_sensitivity_config.py [OUT]
"""
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from solver_variants import PLANNERS, VARIANTS  # noqa: E402

PLANNING = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "benchmarks", "configs",
                        "paper-planning.json")


def config():
    planners = []
    for solver, _, overrides in VARIANTS:
        for label, initializer in PLANNERS:
            entry = {"initializer": initializer, "label": f"{label}|{solver}"}
            if overrides:
                entry["overrides"] = overrides
            planners.append(entry)
    # The planning study's flights (benchmarks/configs/paper-planning.json, retry "paper"): its 9
    # scenes and 10 world seeds, one run seed, at most 5 problems a flight (90 source flights:
    # the clusters of the study's intervals, at least 40, none dominating). Its flight.profile is
    # not taken: the study stays on the default, ideal vehicle.
    with open(PLANNING) as f:
        planning = json.load(f)
    seeds = planning["world_seeds"]
    flight = {k: v for k, v in planning["flight"].items() if k != "profile"}
    return {
        "schema": "warmstart.sweep/1",
        "name": "solver-sensitivity",
        "experiment": "solves",
        "scenes": list(planning["scenes"]),
        "world_seeds": list(seeds),
        "runs_per_cell": 1,
        "flight": flight,
        "solves": {
            "source_planner": {"initializer": "uniform", "label": "Baseline"},
            "max_problems_per_flight": 5,
        },
        "planners": planners,
    }


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(
        here, "..", "benchmarks", "configs", "solver-sensitivity.json")
    with open(out, "w") as f:
        json.dump(config(), f, indent=2)
        f.write("\n")


if __name__ == "__main__":
    main()
