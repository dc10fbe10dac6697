#!/usr/bin/env python3
"""Tests scripts/scene_difficulty.py against a fake `warmstart` (a stub that writes canned worlds
for `world generate`, prints canned `world stats --json` and a `world list`): the per-seed
measures of worlds with known geometry (gaps between discs, boxes and a tree's section at the
flight plane, the straight segment's blockers and clearance, the corridor's free fraction), their
aggregation over seeds (mean, min, max), the comparison with a reference file and the sentence
it gives, --measure, and the errors (missing binary, bad --seeds, a failing command).

  scene_difficulty_test.py [--source REPO] [--work DIR]
"""
import argparse
import json
import math
import os
import shutil
import stat
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_test import FAILURES, check, close  # noqa: E402


# Seed 1: two cylinders r 0.5 at (10, 0) (on the straight segment) and (10, 3): gap 2.0.
# Seed 2: two 1x1 boxes at (10, 2) and (13, 2) (gap 2.0, segment clearance 1.5) and a tree at
# (25, -4), 5 m tall, crown r 1.0 from 1.75 m: at 2 m its section has r = 1 - 0.25 / 3.25.
# The stats are canned: free fraction 0.99 (seed 1) and 0.98 (seed 2) over bounds of 34 x 15 m.
STUB = r'''
import json, os, sys
a = sys.argv[1:]
if os.environ.get("FAKE_FAIL") and a[:2] == ["world", "generate"]:
    print("error: boom", file=sys.stderr)
    sys.exit(2)
if a[:2] == ["world", "list"]:
    print("poles     scene 1: a fake description")
    print("random-9  another one")
    sys.exit(0)
if a[:2] == ["world", "generate"]:
    seed = int(a[a.index("--seed") + 1])
    cyl = lambda x, y: {"type": "cylinder", "center": [x, y, 2.5], "radius": 0.5, "height": 5.0}
    box = lambda x, y: {"type": "box", "center": [x, y, 2.0], "size": [1.0, 1.0, 4.0], "yaw": 0.0}
    tree = {"type": "tree", "base": [25.0, -4.0, 0.0], "trunk_radius": 0.2, "height": 5.0,
            "crown_radius": 1.0}
    obstacles = [cyl(10.0, 0.0), cyl(10.0, 3.0)] if seed == 1 else [box(10.0, 2.0),
                                                                     box(13.0, 2.0), tree]
    world = {"name": f"fake-{seed}", "start": [0.0, 0.0, 2.0], "goal": [30.0, 0.0, 2.0],
             "bounds": {"min": [-2.0, -7.0, 0.0], "max": [32.0, 8.0, 8.0]},
             "obstacles": obstacles}
    with open(a[a.index("-o") + 1], "w") as f:
        json.dump(world, f)
    sys.exit(0)
if a[:3] == ["world", "stats", "--json"]:
    with open(a[3]) as f:
        w = json.load(f)
    types = {}
    for o in w["obstacles"]:
        types[o["type"]] = types.get(o["type"], 0) + 1
    ff = 0.99 if w["name"].endswith("-1") else 0.98
    print(json.dumps({"schema": "warmstart.world-stats/1", "file": a[3], "name": w["name"],
                      "obstacle_count": len(w["obstacles"]), "obstacles_by_type": types,
                      "bounds": w["bounds"], "obstacle_extent": None,
                      "flight_plane": {"z_m": 2.0, "grid_step_m": 0.1, "grid_cells": [340, 150],
                                       "samples": 51000, "free_samples": int(51000 * ff),
                                       "free_fraction": ff},
                      "warnings": []}))
    sys.exit(0)
print("stub: unexpected arguments " + " ".join(a), file=sys.stderr)
sys.exit(2)
'''


def write_stub(work):
    path = os.path.join(work, "fake-warmstart")
    with open(path, "w") as f:
        f.write(f"#!{sys.executable}\n{STUB}")
    os.chmod(path, os.stat(path).st_mode | stat.S_IXUSR | stat.S_IXGRP | stat.S_IXOTH)
    return path


def write_reference(work):
    path = os.path.join(work, "reference.json")
    with open(path, "w") as f:
        json.dump({"schema": "warmstart.reference-world-stats/1", "source": {"repo": "fake"},
                   "worlds": {"poles": {"file": "worlds/poles.world", "commit": "c0ffee",
                                        "measures": {"obstacle_count": 5, "min_gap_m": 1.0,
                                                     "line_blockers": 3, "centre_nn_min_m": 3.0}}}},
                  f)
    return path


def run(script, *args, env=None):
    return subprocess.run([sys.executable, script] + list(args), capture_output=True, text=True,
                          env=env)


def check_main(script, stub, reference, work):
    js, md = os.path.join(work, "out.json"), os.path.join(work, "out.md")
    r = run(script, "--bin", stub, "--seeds", "1-2", "--scenes", "poles", "--reference",
            reference, "--out-json", js, "--out-md", md)
    check(r.returncode == 0, f"main: exited {r.returncode}: {r.stderr[-1500:]}")
    if r.returncode != 0:
        return
    with open(js) as f:
        result = json.load(f)
    check(result["schema"] == "warmstart.scene-difficulty/1", "main: schema")
    check(result["seeds"] == [1, 2], f"main: seeds {result['seeds']}")
    s = result["scenes"]["poles"]
    check(s["project_description"] == "scene 1: a fake description",
          f"main: description {s['project_description']!r}")
    one, two = s["ours"]["per_seed"]
    crown = 1.0 - 0.25 / 3.25
    # Seed 1: two discs.
    check(one["obstacle_count"] == 2 and close(one["min_gap_m"], 2.0) and
          close(one["mean_nn_gap_m"], 2.0), f"seed 1 gaps: {one}")
    check(one["line_blockers"] == 1 and one["line_near"] == 1 and
          close(one["line_clearance_m"], 0.0), f"seed 1 segment: {one}")
    check(close(one["window_free_fraction"], 1 - 2 * math.pi * 0.25 / 300, tol=5e-4),
          f"seed 1 corridor free fraction {one['window_free_fraction']}")
    check(close(one["centre_nn_min_m"], 3.0) and close(one["occupied_area_m2"], 510 * 0.01),
          f"seed 1 centres/area: {one}")
    # Seed 2: two boxes and a tree.
    nearest_tree = math.hypot(25.0 - 13.5, -4.0 - 1.5) - crown  # to the corner (13.5, 1.5)
    check(two["obstacles_at_altitude"] == 3 and close(two["min_gap_m"], 2.0) and
          close(two["mean_nn_gap_m"], (2.0 + 2.0 + nearest_tree) / 3),
          f"seed 2 gaps: {two}, expected mean {(4.0 + nearest_tree) / 3}")
    check(close(two["min_footprint_gap_m"], 2.0) and two["narrow_pairs"] == 0,
          f"seed 2 footprints: {two}")
    check(two["line_blockers"] == 0 and two["line_near"] == 0 and
          close(two["line_clearance_m"], 1.5), f"seed 2 segment: {two}")
    # Boxes on the 0.1 m grid: 100 cell centres each; the tree's disc by area.
    check(close(two["window_free_fraction"],
                1 - (200 + 100 * math.pi * crown ** 2) / 30000, tol=5e-4),
          f"seed 2 corridor free fraction {two['window_free_fraction']}")
    check(two["window_obstacles"] == 3 and close(two["density_per_100m2"], 1.0),
          f"seed 2 density: {two}")
    check(close(two["horizontal_size_min_m"], 1.0) and close(two["horizontal_size_max_m"], 2.0),
          f"seed 2 sizes: {two}")

    a = s["ours"]["aggregate"]
    check(a["obstacle_count"] == {"mean": 2.5, "min": 2, "max": 3, "n": 2},
          f"aggregate count {a['obstacle_count']}")
    check(close(a["occupied_area_m2"]["mean"], 510 * 0.015) and
          close(a["occupied_area_m2"]["max"], 510 * 0.02), f"aggregate area {a['occupied_area_m2']}")
    check(close(a["line_blockers"]["mean"], 0.5) and close(a["line_clearance_m"]["max"], 1.5),
          "aggregate segment")
    check(a["obstacles_by_type_mean"] == {"box": 1.0, "cylinder": 1.0, "tree": 0.5},
          f"aggregate types {a['obstacles_by_type_mean']}")

    c = s["comparison"]
    check(c["obstacle_count"]["paper_vs_our_seeds"] == "above" and
          c["obstacle_count"]["verdict"] == "paper harder" and
          c["obstacle_count"]["seeds_as_hard"] == 0, f"compare count {c['obstacle_count']}")
    check(c["min_gap_m"]["verdict"] == "paper harder", f"compare gap {c['min_gap_m']}")
    check(c["centre_nn_min_m"]["verdict"] == "in range" and
          c["centre_nn_min_m"]["seeds_as_hard"] == 2, f"compare centres {c['centre_nn_min_m']}")
    check(set(c) == {"obstacle_count", "min_gap_m", "line_blockers", "centre_nn_min_m"},
          f"compared measures {sorted(c)}")
    text = s["what_differs"]
    check("harder than every one of our seeds on: obstacles 5 vs ours 2.50 [2, 3]" in text and
          "minimum gap between obstacles at 2 m 1.00 vs ours 2.00 [2.00, 2.00]" in text and
          "easier than every seed" not in text, f"what differs: {text}")
    with open(md) as f:
        m = f.read()
    check("| poles | 2.50 / 5 |" in m, "Markdown: no summary row for poles")
    check(text in m and "`worlds/poles.world` @c0ffee" in m, "Markdown: no sentence/reference")


def check_measure(script, stub, work):
    world = os.path.join(work, "one.json")
    subprocess.run([stub, "world", "generate", "--scene", "x", "--seed", "1", "-o", world],
                   check=True)
    r = run(script, "--bin", stub, "--measure", world)
    check(r.returncode == 0, f"measure: exited {r.returncode}: {r.stderr[-800:]}")
    if r.returncode == 0:
        out = json.loads(r.stdout)
        m = out["worlds"][0]["measures"]
        check(out["worlds"][0]["file"] == "one.json" and close(m["min_gap_m"], 2.0) and
              m["line_blockers"] == 1, f"measure: {out}")


def check_errors(script, stub, reference, work):
    r = run(script, "--bin", os.path.join(work, "no-such-binary"), "--reference", reference)
    lines = r.stderr.strip().splitlines()
    check(r.returncode == 2 and len(lines) == 1 and "not found" in lines[0] and
          "no-such-binary" in lines[0], f"missing binary: {r.returncode} {r.stderr!r}")
    r = run(script, "--bin", stub, "--seeds", "3-1", "--reference", reference)
    check(r.returncode == 2 and "--seeds" in r.stderr, f"bad seeds: {r.returncode} {r.stderr!r}")
    r = run(script, "--bin", stub, "--reference", os.path.join(work, "none.json"))
    check(r.returncode == 2 and "none.json" in r.stderr, f"no reference: {r.stderr!r}")
    env = dict(os.environ, FAKE_FAIL="1")
    r = run(script, "--bin", stub, "--seeds", "1", "--scenes", "poles", "--reference", reference,
            "--out-json", os.path.join(work, "fail.json"), env=env)
    check(r.returncode == 1 and "boom" in r.stderr and "world generate" in r.stderr,
          f"failing command: {r.returncode} {r.stderr!r}")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", default=os.path.dirname(os.path.dirname(os.path.dirname(
        os.path.abspath(__file__)))))
    ap.add_argument("--work")
    args = ap.parse_args()
    script = os.path.join(args.source, "scripts", "scene_difficulty.py")
    work = args.work or tempfile.mkdtemp(prefix="scene-difficulty-test-")
    if os.path.isdir(work):
        shutil.rmtree(work)
    os.makedirs(work)
    stub = write_stub(work)
    reference = write_reference(work)
    check_main(script, stub, reference, work)
    check_measure(script, stub, work)
    check_errors(script, stub, reference, work)
    for f in FAILURES:
        print("FAIL:", f)
    print(f"{len(FAILURES)} failure(s)")
    return 1 if FAILURES else 0


if __name__ == "__main__":
    sys.exit(main())
