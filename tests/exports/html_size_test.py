#!/usr/bin/env python3
"""`warmstart report --format html` stays small and keeps planners apart: a 6-flight sweep
(quick.json cut to 2 scenes x 1 world seed) is reported as is and with its records copied 40
times (new run keys and seeds: 240 flights), one record's path made dense. Checks: each page holds
exactly one copy of plotly.js; the page grows by at most BYTES_PER_FLIGHT per flight, so a
720-flight study stays under 30 MB; in the top views each planner has one colour, one dash
pattern of its own, one legend group and one legend entry per world seed; the dense path is
decimated (points at least 5 cm apart, at most 300).

  html_size_test.py --bin build/apps/warmstart --source . --work DIR
"""
import json
import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from export_test_support import cut_config, run, test_arguments, two_scenes_one_seed  # noqa: E402

# A flight adds its top-view path and local targets (~30 replanning starts each, two coordinates
# of <= 6 characters: ~0.4 kB per trace, plus ~0.3 kB of hover text and style) and one hover text
# (~0.3 kB) to each of the two box plots: ~2 kB. Measured: 2.6 kB per flight on the 810-flight
# paper planning sweep. The bound leaves room for longer flights.
BYTES_PER_FLIGHT = 4000
STUDY_FLIGHTS, STUDY_LIMIT_BYTES = 720, 30e6
COPIES = 40


def figures(page):
    """(data, layout) of every Plotly.newPlot call in the page."""
    decoder = json.JSONDecoder()
    out = []
    for m in re.finditer(r'Plotly\.newPlot\(\s*"[^"]*",\s*', page):
        data, end = decoder.raw_decode(page, m.end())
        layout, _ = decoder.raw_decode(page, page.index("{", end))
        out.append((data, layout))
    return out


def report(binary, directory, page):
    run(binary, "report", directory, "--format", "html", "-o", page)
    with open(page) as f:
        return f.read()


def main():
    args = test_arguments(__doc__)
    config_path = os.path.join(args.work, "small.json")
    config = cut_config(os.path.join(args.source, "benchmarks/configs/quick.json"), config_path,
                        "small", two_scenes_one_seed)
    sweep = os.path.join(args.work, "sweep")
    run(args.bin, "sweep", config_path, "--out", sweep, "--jobs", "2")
    with open(os.path.join(sweep, "runs.jsonl")) as f:
        records = [json.loads(line) for line in f if line.strip()]

    copies = os.path.join(args.work, "copies")
    os.makedirs(copies)
    with open(os.path.join(copies, "runs.jsonl"), "w") as f:
        for copy in range(COPIES):
            for i, r in enumerate(records):
                r = dict(r, key=f"{r['key']}-copy{copy}", run_seed=r["run_seed"] + 1000 * copy)
                if copy == 0 and i == 0:
                    # 2000 starts 1 cm apart along x: 20 m of path.
                    start = r["replan_log"][0]
                    r["replan_log"] = [dict(start, start=dict(start["start"],
                                            position=[0.01 * i, 0.5, 2.0]))
                                       for i in range(2000)]
                f.write(json.dumps(r) + "\n")

    failures = []
    small = report(args.bin, sweep, os.path.join(args.work, "small.html"))
    large = report(args.bin, copies, os.path.join(args.work, "copies.html"))
    for name, page in (("small", small), ("copies", large)):
        bundles = page.count("* plotly.js v")
        if bundles != 1:
            failures.append(f"{name}: {bundles} copies of plotly.js, expected 1")
    per_flight = (len(large) - len(small)) / (len(records) * (COPIES - 1))
    study = len(small) + per_flight * (STUDY_FLIGHTS - len(records))
    print(f"small: {len(small) / 1e6:.2f} MB for {len(records)} flights; copies: "
          f"{len(large) / 1e6:.2f} MB for {len(records) * COPIES}; {per_flight:.0f} B per flight; "
          f"{STUDY_FLIGHTS} flights: {study / 1e6:.1f} MB")
    if per_flight > BYTES_PER_FLIGHT:
        failures.append(f"{per_flight:.0f} bytes per flight, expected <= {BYTES_PER_FLIGHT}")
    if study > STUDY_LIMIT_BYTES:
        failures.append(f"a {STUDY_FLIGHTS}-flight study would be {study / 1e6:.1f} MB")

    planners = [p["label"] for p in config["planners"]]
    tops = [(d, l) for d, l in figures(large) if "top view" in json.dumps(l.get("title"))]
    if len(tops) != len(config["scenes"]):
        failures.append(f"{len(tops)} top views for {len(config['scenes'])} scenes")
    for data, _ in tops:
        paths = [t for t in data if t.get("mode") == "lines+markers"]
        style = {}
        for t in paths:
            style.setdefault(t["legendgroup"], set()).add(
                (t["line"]["color"], t["line"]["dash"]))
            if t["name"] != t["legendgroup"]:
                failures.append(f"path named {t['name']} in legend group {t['legendgroup']}")
        if sorted(style) != sorted(planners):
            failures.append(f"legend groups {sorted(style)}, planners {sorted(planners)}")
        if any(len(s) != 1 for s in style.values()):
            failures.append(f"a planner drawn in several styles: {style}")
        dashes = [next(iter(s))[1] for s in style.values()]
        if len(set(dashes)) != len(dashes):
            failures.append(f"planners share a dash pattern: {style}")
        entries = [t["legendgroup"] for t in data if t.get("showlegend", True)]
        if sorted(entries) != sorted(style):  # one world seed: one entry per planner
            failures.append(f"legend entries {sorted(entries)}")
        for t in data:
            if t.get("legendgroup") not in style and t.get("name") != "initial guess (trace)":
                failures.append(f"trace {t.get('name')} in no planner's legend group")
    dense = [t for data, _ in tops for t in data
             if t.get("mode") == "lines+markers" and t["y"] and set(t["y"]) == {0.5}]
    if len(dense) != 1:
        failures.append(f"{len(dense)} dense paths drawn, expected the one made dense")
    else:
        xs, ys = dense[0]["x"], dense[0]["y"]
        steps = [math.hypot(x1 - x0, y1 - y0) for x0, y0, x1, y1 in zip(xs, ys, xs[1:], ys[1:])]
        if len(xs) > 300 or min(steps) < 0.05 - 1e-9 or xs[0] != 0 or xs[-1] != 19.99:
            failures.append(f"dense path: {len(xs)} points, {xs[0]}..{xs[-1]}, "
                            f"steps >= {min(steps):.3f} m")
    if failures:
        print("\n".join(f"FAILED: {m}" for m in failures))
        sys.exit(1)
    print(f"html: one plotly.js per page, {len(planners)} planners in their own dash and legend "
          "group, dense path decimated")


if __name__ == "__main__":
    main()
