#!/usr/bin/env python3
"""Variance between and within worlds: how much of a flight metric's variation comes from the
world (world seed) and how much from the run seed flown in the same world.

    variance_components.py SWEEP_DIR [--reference Baseline] [--candidate NEO]
                           [--json OUT.json] [--md OUT.md]

Reads SWEEP_DIR/runs.jsonl (warmstart.flight/1 records of a sweep with several world seeds and
several run seeds per world, benchmarks/configs/variance-components.json). For each scene, and
for each planner's per-flight metrics and the paired candidate - reference differences (the
flights of one world seed and run seed), a one-way random-effects analysis of variance with the
world as the group (method of moments; unbalanced groups use n0):

    MSB = sum_w n_w (mean_w - mean)^2 / (g - 1),   MSW = sum_w sum_i (y_wi - mean_w)^2 / (N - g)
    within = MSW,   between = max(0, (MSB - MSW) / n0),   share within = within / (between + within)

Decision rule, fixed before the data were looked at: the within-world share is MATERIAL when,
averaged over the scenes, it is at least 20% for the paired difference of any claimed quantity
(iterations, replanning time, trajectory cost per flight). Then a world's single run seed does
not stand for the world, and the paper presets fly at least 3 run seeds per world.
"""

import argparse
import json
import math
import sys

MATERIAL_SHARE = 0.20
METRICS = [("iterations", "mean_iterations"), ("replanning time (ms)", "mean_replan_time_ms"),
           ("trajectory cost", "trajectory_cost"), ("success", "success")]
CLAIMED = ["iterations", "replanning time (ms)", "trajectory cost"]


def fail(message):
    print(f"variance_components: {message}", file=sys.stderr)
    sys.exit(2)


def load(directory):
    path = f"{directory}/runs.jsonl"
    try:
        with open(path) as f:
            lines = [line for line in f if line.strip()]
    except OSError as e:
        fail(f"{path}: cannot read ({e.strerror})")
    runs = []
    for number, line in enumerate(lines, 1):
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            fail(f"{path}:{number}: not a JSON object")
        if record.get("schema") != "warmstart.flight/1":
            fail(f"{path}:{number}: schema: expected \"warmstart.flight/1\"")
        runs.append(record)
    return path, runs


def value(record, key):
    if key == "success":
        return 1.0 if record.get("success") else 0.0
    v = record.get(key)
    return float(v) if isinstance(v, (int, float)) and math.isfinite(v) else None


def components(groups):
    """{'between', 'within', 'share_within', 'worlds', 'flights'} of {world: [values]}."""
    groups = {w: v for w, v in groups.items() if v}
    g = len(groups)
    n = sum(len(v) for v in groups.values())
    out = {"worlds": g, "flights": n, "between": None, "within": None, "share_within": None}
    if g < 2 or n <= g:
        return out
    grand = sum(sum(v) for v in groups.values()) / n
    msb = sum(len(v) * (sum(v) / len(v) - grand) ** 2 for v in groups.values()) / (g - 1)
    msw = sum(sum((x - sum(v) / len(v)) ** 2 for x in v) for v in groups.values()) / (n - g)
    n0 = (n - sum(len(v) ** 2 for v in groups.values()) / n) / (g - 1)
    between = max(0.0, (msb - msw) / n0)
    out.update(between=between, within=msw)
    total = between + msw
    out["share_within"] = msw / total if total > 0 else None
    return out


def analyse(runs, reference, candidate):
    scenes = []
    for r in runs:
        if r.get("scene") not in scenes:
            scenes.append(r.get("scene"))
    planners = []
    for r in runs:
        if r.get("planner") not in planners:
            planners.append(r.get("planner"))
    by_key = {(r.get("scene"), r.get("planner"), r.get("world_seed"), r.get("run_seed")): r
              for r in runs}
    rows = []
    for scene in scenes:
        for planner in planners:
            for name, key in METRICS:
                groups = {}
                for r in runs:
                    if r.get("scene") == scene and r.get("planner") == planner:
                        v = value(r, key)
                        if v is not None:
                            groups.setdefault(r.get("world_seed"), []).append(v)
                rows.append({"scene": scene, "quantity": f"{planner}: {name}", "metric": name,
                             "paired": False, **components(groups)})
        for name, key in METRICS:
            groups = {}
            for (s, p, world, run), r in by_key.items():
                if s != scene or p != candidate:
                    continue
                ref = by_key.get((s, reference, world, run))
                if ref is None:
                    continue
                a, b = value(r, key), value(ref, key)
                if a is not None and b is not None:
                    groups.setdefault(world, []).append(a - b)
            rows.append({"scene": scene, "quantity": f"{candidate} - {reference}: {name}",
                         "metric": name, "paired": True, **components(groups)})
    return scenes, rows


def verdict(rows):
    shares = {}
    for name in CLAIMED:
        values = [r["share_within"] for r in rows
                  if r["paired"] and r["metric"] == name and r["share_within"] is not None]
        shares[name] = sum(values) / len(values) if values else None
    material = [n for n, s in shares.items() if s is not None and s >= MATERIAL_SHARE]
    return shares, material


def fmt(x, digits=3):
    return "-" if x is None else f"{x:.{digits}g}"


def markdown(path, scenes, rows, shares, material, reference, candidate):
    out = ["# Variance between and within worlds", "",
           f"Generated by `scripts/variance_components.py` from `{path}`; do not edit by hand.", "",
           "| scene | quantity | worlds | flights | between-world variance | within-world "
           "variance | within share |", "|---|---|---:|---:|---:|---:|---:|"]
    for r in rows:
        share = "-" if r["share_within"] is None else f"{100 * r['share_within']:.0f}%"
        out.append(f"| {r['scene']} | {r['quantity']} | {r['worlds']} | {r['flights']} | "
                   f"{fmt(r['between'])} | {fmt(r['within'])} | {share} |")
    out += ["", "Within share, mean over the scenes, of the paired difference "
            f"({candidate} - {reference}, same world and run seed):"]
    for name, s in shares.items():
        out.append(f"- {name}: " + ("-" if s is None else f"{100 * s:.0f}%"))
    out += ["", ("**Material** (>= {:.0f}% for {}): a world's single run seed does not stand for "
                 "the world, so the paper presets fly 3 run seeds per world.").format(
                     100 * MATERIAL_SHARE, ", ".join(material)) if material else
            ("Not material (< {:.0f}% for every claimed quantity): the paper presets keep one "
             "run seed per world.").format(100 * MATERIAL_SHARE), "",
            "One-way random-effects analysis of variance per scene, the world seed as the group "
            "(method of moments, negative between-world estimates set to 0); the flight metrics "
            "are per-flight means per replan over all flights, failures included (success: 1 or "
            "0). The rule (material at a mean within share of at least "
            f"{100 * MATERIAL_SHARE:.0f}% for a claimed quantity's paired difference) was fixed "
            "before the study was flown.", ""]
    return "\n".join(out)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("directory")
    parser.add_argument("--reference", default="Baseline")
    parser.add_argument("--candidate", default="NEO")
    parser.add_argument("--json")
    parser.add_argument("--md")
    args = parser.parse_args()
    path, runs = load(args.directory)
    if not runs:
        fail(f"{path}: no runs recorded")
    scenes, rows = analyse(runs, args.reference, args.candidate)
    shares, material = verdict(rows)
    result = {"schema": "warmstart.variance-components/1", "source": path,
              "reference": args.reference, "candidate": args.candidate,
              "material_share": MATERIAL_SHARE, "rows": rows,
              "mean_within_share_of_paired": shares, "material": material}
    text = markdown(path, scenes, rows, shares, material, args.reference, args.candidate)
    if args.json:
        with open(args.json, "w") as f:
            json.dump(result, f, indent=2)
            f.write("\n")
    if args.md:
        with open(args.md, "w") as f:
            f.write(text)
    if not args.json and not args.md:
        print(text)


if __name__ == "__main__":
    main()
