#!/usr/bin/env python3
"""Fits the px4-iris vehicle's free knobs to the paper's tracking errors on poles only.

The free knobs (docs/sim.md, "Calibration"): the actuator delay px4.actuator_delay_s (the lag of
the attitude and rate loops' effect), the estimator noise (flight.gm_position_sigma_m and
flight.gm_velocity_sigma_mps, scaled together by one factor) and flight.tick_drift. Every other
parameter comes from a public source and is not fitted.

The fit flies the paper's tracking protocol (NEO, 0.8 s injected delay, with and without the
foreseeing horizon) on poles under flight.profile = paper-faithful for every point of a grid, and
keeps the point whose four mean RMSEs (position and velocity, dTf = 0 and 1 s) are closest to the
paper's Table tracking_err in the sum of squared log ratios. Forest and bricks are not flown
here: they are the validation (reports/paper/calibration.md).

  scripts/calibrate_px4_iris.py [--bin build/apps/warmstart] [--out out/calibration]
      [--jobs 2] [--seeds 1-10] --json FILE --md FILE
"""
import argparse
import itertools
import json
import math
import os
import subprocess
import sys

# The paper's Table tracking_err, scene 1 (poles): (position RMSE m, velocity RMSE m/s).
PAPER_POLES = {"without": (0.23, 0.21), "with": (0.13, 0.08)}
# The grid. Noise scale k: sigma_p = 0.01 k m, sigma_v = 0.02 k m/s (the defaults at k = 1).
ACTUATOR_DELAYS_S = [0.0, 0.03, 0.06]
NOISE_SCALES = [1.0, 3.0, 6.0]
TICK_DRIFTS = [0.0, 0.05]
INJECTED_DELAY_S = 0.8


def parse_seeds(text):
    lo, _, hi = text.partition("-")
    return list(range(int(lo), int(hi or lo) + 1))


def grid():
    for delay, scale, drift in itertools.product(ACTUATOR_DELAYS_S, NOISE_SCALES, TICK_DRIFTS):
        yield {"actuator_delay_s": delay, "noise_scale": scale, "tick_drift": drift}


def label(index, foresight_s):
    return f"c{index} dTf={foresight_s:g}"


def sweep_config(points, seeds):
    planners = []
    for i, p in enumerate(points):
        for foresight in (0.0, 1.0):
            planners.append({
                "initializer": "neural",
                "label": label(i, foresight),
                "overrides": {
                    "flight": {
                        "foresight_s": foresight,
                        "injected_delay_s": INJECTED_DELAY_S,
                        "gm_position_sigma_m": 0.01 * p["noise_scale"],
                        "gm_velocity_sigma_mps": 0.02 * p["noise_scale"],
                        "tick_drift": p["tick_drift"],
                    },
                    "px4": {"actuator_delay_s": p["actuator_delay_s"]},
                },
            })
    return {"schema": "warmstart.sweep/1", "name": "px4-iris-calibration",
            "experiment": "latency", "scenes": ["poles"], "world_seeds": seeds,
            "runs_per_cell": 1, "flight": {"profile": "paper-faithful", "retry": "paper"},
            "planners": planners}


def mean(values):
    return sum(values) / len(values) if values else float("nan")


def evaluate(points, runs):
    by_label = {}
    for r in runs:
        by_label.setdefault(r.get("planner"), []).append(r)
    results = []
    for i, p in enumerate(points):
        measured = {}
        for key, foresight in (("without", 0.0), ("with", 1.0)):
            flights = by_label.get(label(i, foresight), [])
            measured[key] = (
                mean([f["tracking_rmse_position_m"] for f in flights if "tracking_rmse_position_m" in f]),
                mean([f["tracking_rmse_velocity_mps"] for f in flights if "tracking_rmse_velocity_mps" in f]),
                sum(1 for f in flights if f.get("success")), len(flights))
        error = 0.0
        for key in ("without", "with"):
            for j in (0, 1):
                error += math.log(measured[key][j] / PAPER_POLES[key][j]) ** 2
        results.append({**p, "gm_position_sigma_m": 0.01 * p["noise_scale"],
                        "gm_velocity_sigma_mps": 0.02 * p["noise_scale"],
                        "position_rmse_without_m": measured["without"][0],
                        "velocity_rmse_without_mps": measured["without"][1],
                        "position_rmse_with_m": measured["with"][0],
                        "velocity_rmse_with_mps": measured["with"][1],
                        "successes": measured["without"][2] + measured["with"][2],
                        "flights": measured["without"][3] + measured["with"][3],
                        "sum_squared_log_ratio": error})
    return results


def markdown(results, best, seeds):
    lines = [
        "# px4-iris calibration on poles (scripts/calibrate_px4_iris.py)", "",
        f"Poles, world seeds {seeds[0]}-{seeds[-1]}, NEO, injected delay {INJECTED_DELAY_S} s, "
        "flight.profile paper-faithful; the paper's poles: position / velocity RMSE "
        f"{PAPER_POLES['without'][0]} / {PAPER_POLES['without'][1]} without and "
        f"{PAPER_POLES['with'][0]} / {PAPER_POLES['with'][1]} with the foreseeing horizon. "
        "Objective: the sum of squared log ratios of the four. Sorted by it; the first row is "
        "kept.", "",
        "| actuator delay (s) | sigma_p (m) | sigma_v (m/s) | tick drift | pos. RMSE dTf=0 | "
        "vel. RMSE dTf=0 | pos. RMSE dTf=1 | vel. RMSE dTf=1 | successes | objective |",
        "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|"]
    for r in sorted(results, key=lambda r: r["sum_squared_log_ratio"]):
        lines.append(
            f"| {r['actuator_delay_s']:g} | {r['gm_position_sigma_m']:g} | "
            f"{r['gm_velocity_sigma_mps']:g} | {r['tick_drift']:g} | "
            f"{r['position_rmse_without_m']:.3f} | {r['velocity_rmse_without_mps']:.3f} | "
            f"{r['position_rmse_with_m']:.3f} | {r['velocity_rmse_with_mps']:.3f} | "
            f"{r['successes']}/{r['flights']} | {r['sum_squared_log_ratio']:.3f} |")
    lines += ["", "Kept: px4.actuator_delay_s = {actuator_delay_s:g}, flight.gm_position_sigma_m = "
              "{gm_position_sigma_m:g}, flight.gm_velocity_sigma_mps = {gm_velocity_sigma_mps:g}, "
              "flight.tick_drift = {tick_drift:g}.".format(**best), ""]
    return "\n".join(lines)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--bin", default="build/apps/warmstart")
    parser.add_argument("--out", default="out/calibration")
    parser.add_argument("--jobs", default="2")
    parser.add_argument("--seeds", default="1-10")
    parser.add_argument("--json", required=True)
    parser.add_argument("--md", required=True)
    args = parser.parse_args()
    if not os.access(args.bin, os.X_OK):
        sys.exit(f"calibrate_px4_iris: {args.bin}: not an executable (build it first)")
    seeds = parse_seeds(args.seeds)
    points = list(grid())
    os.makedirs(args.out, exist_ok=True)
    config_path = os.path.join(args.out, "calibration-sweep.json")
    with open(config_path, "w") as f:
        json.dump(sweep_config(points, seeds), f, indent=2)
    runs_dir = os.path.join(args.out, "runs")
    subprocess.run([args.bin, "sweep", config_path, "--out", runs_dir, "--jobs", args.jobs,
                    "--resume"], check=True)
    with open(os.path.join(runs_dir, "runs.jsonl")) as f:
        runs = [json.loads(line) for line in f if line.strip()]
    results = evaluate(points, runs)
    best = min(results, key=lambda r: r["sum_squared_log_ratio"])
    with open(args.json, "w") as f:
        json.dump({"schema": "warmstart.px4-iris-calibration/1", "scene": "poles",
                   "world_seeds": seeds, "paper_poles": PAPER_POLES,
                   "injected_delay_s": INJECTED_DELAY_S, "grid": {
                       "actuator_delay_s": ACTUATOR_DELAYS_S, "noise_scale": NOISE_SCALES,
                       "tick_drift": TICK_DRIFTS},
                   "results": results, "kept": best}, f, indent=2)
        f.write("\n")
    with open(args.md, "w") as f:
        f.write(markdown(results, best, seeds))
    print(markdown(results, best, seeds))


if __name__ == "__main__":
    main()
