#!/usr/bin/env python3
"""How hard are this project's scenes, geometrically, next to the paper's?

For each of the paper's nine scenes (poles, forest, bricks, random-4 ... random-9) and each world
seed, generates the world (`warmstart world generate`), reads `warmstart world stats --json`
(obstacle count, types, bounds, free fraction of the flight plane over the bounds) and measures
from the world JSON, at the flight altitude (the start's z, 2 m), what the stats do not report:
the free fraction of a fixed corridor around the straight start-goal line, obstacle density,
the gaps between obstacles, centre spacing and how many obstacles block or crowd the straight
start-goal segment. Aggregates per scene (mean, min, max over the seeds) and sets beside them:

  * what the paper says about the scenes (Sec. "Simulation Scenario and Task Settings" and
    Table obs_setting of /work/shared/paper/neo-planner.tex);
  * the reference implementation's random-world generator settings (Amos-Chen98/neo-planner:
    generator_config.yaml, Worlds_description.md, generate_worlds.py), as data with file and
    commit;
  * the same measures taken once from the reference repository's own world files
    (benchmarks/paper/reference-world-stats.json, made with --measure; see that file).

Nothing here tunes a generator; it only measures.

  scene_difficulty.py [--bin PATH] [--seeds 1-20] [--scenes a,b,...]
                      [--reference FILE] [--out-md FILE] [--out-json FILE]
  scene_difficulty.py --measure WORLD [WORLD ...] [--bin PATH]
      prints the measures of the given world files (warmstart.world/1 JSON, or .world/.sdf,
      which are imported with `world import-sdf` first) as JSON: what the reference file holds.

Exit status: 0 done; 1 a warmstart command failed; 2 bad input (missing binary, bad --seeds,
unreadable reference file).
"""
import argparse
import json
import math
import os
import shlex
import subprocess
import sys
import tempfile
import time

SCHEMA = "warmstart.scene-difficulty/1"
MEASURES_SCHEMA = "warmstart.world-difficulty-measures/1"
REPO_ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DEFAULT_REFERENCE = os.path.join(REPO_ROOT, "benchmarks", "paper", "reference-world-stats.json")

PAPER_SCENES = ["poles", "forest", "bricks", "random-4", "random-5", "random-6", "random-7",
                "random-8", "random-9"]

# The corridor in which the flight-plane free fraction and the density are measured: start to
# goal in x, the paper's random-scene region in y (the same window for every world, so that the
# numbers compare whatever the world's bounds).
WINDOW = (0.0, 30.0, -5.0, 5.0)  # x_min, x_max, y_min, y_max (m)
WINDOW_STEP_M = 0.1
NEAR_LINE_M = 1.0  # "crowding the straight line": section within this distance of the segment
NARROW_GAP_M = 1.0  # a "narrow passage": two sections closer than this at the flight plane

# ---------------------------------------------------------------------------------------------
# What the paper says (data; /work/shared/paper/neo-planner.tex, sha256 below).
PAPER_TEXT_SOURCE = {
    "file": "/work/shared/paper/neo-planner.tex",
    "sha256": "067c6d14545754dd613787dc1994fbadccd8ef30e7175ea176931fa129cc755c",
}
PAPER_COMMON = {
    "flight": "fixed altitude 2 m, start (0, 0), target (30, 0) (line 312)",
    "simulator": "Gazebo with PX4 SITL, onboard depth camera, no prior map (lines 292, 317)",
}
PAPER_CLASSIC_TEXT = ("Scenes 1 to 3, named Poles, Forest and Bricks, feature distinct obstacle "
                      "types (line 292); the text gives no count, size or spacing for them")
PAPER_RANDOM_TEXT = ("randomly generated, obstacles similar to those in Poles, centres in the "
                     "rectangle (3, -5)-(27, 5) m, minimum spacing 1.8 m, widths from Table "
                     "obs_setting (lines 292, 298-308)")
PAPER_SCENE_TEXT = {
    "poles": {"scene_id": 1, "name": "Poles", "text": PAPER_CLASSIC_TEXT},
    "forest": {"scene_id": 2, "name": "Forest", "text": PAPER_CLASSIC_TEXT},
    "bricks": {"scene_id": 3, "name": "Bricks", "text": PAPER_CLASSIC_TEXT},
}
for _name, _id, _count, _lo, _hi, _line in (("random-4", 4, 14, 0.8, 1.0, 303),
                                            ("random-5", 5, 15, 0.5, 1.0, 304),
                                            ("random-6", 6, 16, 0.5, 0.8, 305),
                                            ("random-7", 7, 18, 0.5, 0.8, 306),
                                            ("random-8", 8, 20, 0.5, 0.8, 307),
                                            ("random-9", 9, 24, 0.5, 0.6, 308)):
    PAPER_SCENE_TEXT[_name] = {
        "scene_id": _id, "name": f"Scene {_id}", "text": PAPER_RANDOM_TEXT,
        "obstacle_count": _count, "width_range_m": [_lo, _hi],
        "region_m": {"x": [3, 27], "y": [-5, 5]}, "min_spacing_m": 1.8,
        "table_line": _line}

# ---------------------------------------------------------------------------------------------
# The reference implementation's random-world generator (data, read from the files named; the
# repository is GPL-3.0: settings and behaviour are recorded here, no code is copied).
REFERENCE_REPO = {
    "repo": "github.com/Amos-Chen98/neo-planner",
    "snapshot_commit": "6791b26419fdde1e0866a045baeeba54683c3bc6",
}
REFERENCE_GENERATOR = {
    "generator_config": {
        "file": "src/simulator/scripts/generator_config.yaml",
        "commit": "6d255b836732c5bc35f59e6f45aa803014f8316b",
        "note": "the values last committed; they are not those of the paper's six random "
                "worlds (Worlds_description.md lists those)",
        "new_model_num": [10, 10, 10, 10, 10, 15, 15, 15, 15, 15, 20, 20, 20, 20, 20],
        "model_pose_x_m": [3, 27], "model_pose_y_m": [-5, 5],
        "model_size_x_m": [0.5, 1.5], "model_size_y_m": [0.5, 1.5],
        "model_size_z_m": [3, 6],
        "x_clearance_m": 1.8, "y_clearance_m": 1.8,
    },
    "rule": {
        "file": "src/simulator/scripts/generate_worlds.py",
        "commit": "84cc7b420c3f370b75846ab2f6acfb6dc1c495d2",
        "behaviour": "boxes only (cloned from the box model of poles.world), no yaw; size x, y "
                     "and z drawn independently and uniformly (rectangular footprints); centre "
                     "uniform in the region; a centre is redrawn while the box overlaps an "
                     "earlier one in both x and y after each is grown by the clearance, i.e. "
                     "two boxes must be 1.8 m apart along x or along y; no clearance from "
                     "start or goal",
    },
    "worlds_description": {
        "file": "src/simulator/worlds/Worlds_description.md",
        "commit": "97cc832240c1cd84a20cd1ad729e074e34d78c51",
        # rand_world_n: model_size_range (m) ; every world: x 3..27, y -5..5, clearance 1.8 m
        "size_range_m": {"10": [1.3, 1.5], "12": [1.0, 1.3], "14": [0.8, 1.0],
                         "15": [0.5, 1.0], "16": [0.5, 0.8], "18": [0.5, 0.8],
                         "20": [0.5, 0.8], "24": [0.5, 0.6]},
        "pose_x_m": [3, 27], "pose_y_m": [-5, 5], "clearance_m": 1.8,
    },
}
# Our scene -> the reference world file the paper's scene corresponds to. Scenes 4-9: matched by
# obstacle count and width range (paper Table obs_setting = Worlds_description.md rows 14-24);
# the paper itself names no files.
REFERENCE_WORLD_OF = {
    "poles": "poles", "forest": "forest", "bricks": "bricks",
    "random-4": "rand_world_14", "random-5": "rand_world_15", "random-6": "rand_world_16",
    "random-7": "rand_world_18", "random-8": "rand_world_20", "random-9": "rand_world_24",
}

# ---------------------------------------------------------------------------------------------
# The measures. `harder` is the direction that makes a scene harder for a planner that starts
# from the straight line (+1: larger is harder, -1: smaller is harder, 0: not a difficulty
# measure by itself).
MEASURES = [
    ("obstacle_count", "obstacles", "", +1, "world stats"),
    ("obstacles_at_altitude", "obstacles reaching the flight plane", "", +1, "world JSON"),
    ("window_obstacles", "obstacle centres in the corridor", "", +1, "world JSON"),
    ("density_per_100m2", "density (centres per 100 m^2 of corridor)", "", +1, "world JSON"),
    ("window_free_fraction", "free fraction of the corridor at 2 m", "", -1, "world JSON"),
    ("occupied_area_m2", "occupied area at 2 m (whole world)", "m^2", +1, "world stats"),
    ("free_fraction_bounds", "free fraction over the world's bounds", "", 0, "world stats"),
    ("bounds_area_m2", "bounds area (x-y)", "m^2", 0, "world stats"),
    ("min_gap_m", "minimum gap between obstacles at 2 m", "m", -1, "world JSON"),
    ("mean_nn_gap_m", "mean nearest-neighbour gap at 2 m", "m", -1, "world JSON"),
    ("narrow_pairs", f"pairs of obstacles less than {NARROW_GAP_M:g} m apart at 2 m", "", +1,
     "world JSON"),
    ("min_footprint_gap_m", "minimum gap between footprints", "m", -1, "world JSON"),
    ("centre_nn_min_m", "minimum centre spacing", "m", -1, "world JSON"),
    ("centre_nn_mean_m", "mean nearest-neighbour centre spacing", "m", -1, "world JSON"),
    ("line_blockers", "obstacles on the straight start-goal segment", "", +1, "world JSON"),
    ("line_near", f"obstacles within {NEAR_LINE_M:g} m of that segment (those on it included)",
     "", +1, "world JSON"),
    ("line_clearance_m", "clearance of that segment (0: blocked)", "m", -1, "world JSON"),
    ("horizontal_size_min_m", "smallest horizontal obstacle size", "m", 0, "world JSON"),
    ("horizontal_size_max_m", "largest horizontal obstacle size", "m", 0, "world JSON"),
]
MEASURE_KEYS = [m[0] for m in MEASURES]


class InputError(Exception):
    pass


class CommandError(Exception):
    pass


# ---------------------------------------------------------------------------------------------
# 2-D geometry. A shape is ("disc", cx, cy, r) or ("poly", [(x, y), ...]) (convex, CCW).


def _rect(cx, cy, sx, sy, yaw):
    c, s = math.cos(yaw), math.sin(yaw)
    pts = []
    for ux, uy in ((-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)):
        x, y = ux * sx, uy * sy
        pts.append((cx + c * x - s * y, cy + s * x + c * y))
    return ("poly", pts)


def _upright(o):
    return abs(o.get("roll", 0.0)) < 1e-12 and abs(o.get("pitch", 0.0)) < 1e-12


def section(o, z):
    """The obstacle's horizontal section at altitude z (a shape, None when it does not reach z),
    or, with z None, its footprint (vertical projection). Raises InputError for shapes this
    script does not measure (tilted boxes and cylinders, meshes)."""
    t = o.get("type")
    if t in ("box", "cylinder") and not _upright(o):
        raise InputError(f"tilted {t} not measured")
    if t == "box":
        cx, cy, cz = o["center"]
        sx, sy, sz = o["size"]
        if z is not None and not (cz - 0.5 * sz <= z <= cz + 0.5 * sz):
            return None
        return _rect(cx, cy, sx, sy, o.get("yaw", 0.0))
    if t == "cylinder":
        cx, cy, cz = o["center"]
        h = o["height"]
        if z is not None and not (cz - 0.5 * h <= z <= cz + 0.5 * h):
            return None
        return ("disc", cx, cy, o["radius"])
    if t == "tree":
        bx, by, bz = o["base"]
        h, rt, rc = o["height"], o["trunk_radius"], o["crown_radius"]
        if z is None:
            return ("disc", bx, by, max(rt, rc))
        r = 0.0
        if bz <= z <= bz + h:
            r = rt
            zc = bz + 0.35 * h
            if z >= zc:
                r = max(r, rc * (1.0 - (z - zc) / (bz + h - zc)))
        return ("disc", bx, by, r) if r > 0 else None
    if t == "sphere":
        cx, cy, cz = o["center"]
        r = o["radius"]
        if z is None:
            return ("disc", cx, cy, r)
        if abs(z - cz) > r:
            return None
        return ("disc", cx, cy, math.sqrt(max(0.0, r * r - (z - cz) ** 2)))
    raise InputError(f"obstacle type {t!r} not measured")


def reference_point(o):
    return (o["base"] if o.get("type") == "tree" else o.get("center", o.get("position")))[:2]


def horizontal_sizes(o):
    t = o.get("type")
    if t == "box":
        return list(o["size"][:2])
    if t in ("cylinder", "sphere"):
        return [2 * o["radius"]]
    if t == "tree":
        return [2 * max(o["trunk_radius"], o["crown_radius"])]
    return []


def _pt_seg(p, a, b):
    ax, ay = a
    dx, dy = b[0] - ax, b[1] - ay
    L = dx * dx + dy * dy
    t = 0.0 if L == 0 else max(0.0, min(1.0, ((p[0] - ax) * dx + (p[1] - ay) * dy) / L))
    return math.hypot(p[0] - (ax + t * dx), p[1] - (ay + t * dy))


def _inside_poly(p, poly):
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        if (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) < 0:
            return False
    return True


def _pt_poly(p, poly):
    if _inside_poly(p, poly):
        return 0.0
    n = len(poly)
    return min(_pt_seg(p, poly[i], poly[(i + 1) % n]) for i in range(n))


def _polys_overlap(P, Q):
    for poly in (P, Q):
        n = len(poly)
        for i in range(n):
            a, b = poly[i], poly[(i + 1) % n]
            nx, ny = b[1] - a[1], a[0] - b[0]
            p = [nx * x + ny * y for x, y in P]
            q = [nx * x + ny * y for x, y in Q]
            if max(p) < min(q) or max(q) < min(p):
                return False
    return True


def _segs_cross(a, b, c, d):
    def orient(p, q, r):
        return (q[0] - p[0]) * (r[1] - p[1]) - (q[1] - p[1]) * (r[0] - p[0])
    o1, o2, o3, o4 = orient(a, b, c), orient(a, b, d), orient(c, d, a), orient(c, d, b)
    return o1 * o2 <= 0 and o3 * o4 <= 0


def gap(A, B):
    """Distance between two shapes' boundaries; 0 when they touch or overlap."""
    if A[0] == "disc" and B[0] == "disc":
        return max(0.0, math.hypot(A[1] - B[1], A[2] - B[2]) - A[3] - B[3])
    if A[0] == "disc":
        A, B = B, A
    if B[0] == "disc":
        return max(0.0, _pt_poly((B[1], B[2]), A[1]) - B[3])
    P, Q = A[1], B[1]
    if _polys_overlap(P, Q):
        return 0.0
    return max(0.0, min(min(_pt_poly(v, Q) for v in P), min(_pt_poly(v, P) for v in Q)))


def segment_distance(shape, a, b):
    """Distance from the segment a-b to the shape; 0 when the segment touches or enters it."""
    if shape[0] == "disc":
        return max(0.0, _pt_seg((shape[1], shape[2]), a, b) - shape[3])
    poly = shape[1]
    if _inside_poly(a, poly) or _inside_poly(b, poly):
        return 0.0
    n = len(poly)
    if any(_segs_cross(a, b, poly[i], poly[(i + 1) % n]) for i in range(n)):
        return 0.0
    return min(min(_pt_poly(a, poly), _pt_poly(b, poly)), min(_pt_seg(v, a, b) for v in poly))


def _contains(shape, x, y):
    if shape[0] == "disc":
        return (x - shape[1]) ** 2 + (y - shape[2]) ** 2 <= shape[3] ** 2
    return _inside_poly((x, y), shape[1])


def _bbox(shape):
    if shape[0] == "disc":
        return shape[1] - shape[3], shape[1] + shape[3], shape[2] - shape[3], shape[2] + shape[3]
    xs, ys = [p[0] for p in shape[1]], [p[1] for p in shape[1]]
    return min(xs), max(xs), min(ys), max(ys)


def window_free_fraction(shapes, window=WINDOW, step=WINDOW_STEP_M):
    """Free share of the cell centres of `window` (cells at most `step` wide), a centre being
    occupied when a shape contains it (boundary included, as `world stats`)."""
    x0, x1, y0, y1 = window
    nx, ny = max(1, math.ceil((x1 - x0) / step - 1e-9)), max(1, math.ceil((y1 - y0) / step - 1e-9))
    dx, dy = (x1 - x0) / nx, (y1 - y0) / ny
    occupied = bytearray(nx * ny)
    for s in shapes:
        bx0, bx1, by0, by1 = _bbox(s)
        i0, i1 = max(0, math.floor((bx0 - x0) / dx - 0.5)), min(nx - 1, math.ceil((bx1 - x0) / dx))
        j0, j1 = max(0, math.floor((by0 - y0) / dy - 0.5)), min(ny - 1, math.ceil((by1 - y0) / dy))
        for j in range(j0, j1 + 1):
            y = y0 + (j + 0.5) * dy
            row = j * nx
            for i in range(i0, i1 + 1):
                if not occupied[row + i] and _contains(s, x0 + (i + 0.5) * dx, y):
                    occupied[row + i] = 1
    return 1.0 - sum(occupied) / (nx * ny)


def centre_measures(points):
    """Nearest-neighbour centre spacing (horizontal) of a list of (x, y)."""
    if len(points) < 2:
        return {"centre_nn_min_m": None, "centre_nn_mean_m": None}
    nn = [min(math.hypot(p[0] - q[0], p[1] - q[1]) for j, q in enumerate(points) if j != i)
          for i, p in enumerate(points)]
    return {"centre_nn_min_m": min(nn), "centre_nn_mean_m": sum(nn) / len(nn)}


def _nn_gaps(shapes):
    """(minimum gap, mean nearest-neighbour gap, pairs closer than NARROW_GAP_M)."""
    if len(shapes) < 2:
        return None, None, 0
    g = [[0.0] * len(shapes) for _ in shapes]
    for i in range(len(shapes)):
        for j in range(i + 1, len(shapes)):
            g[i][j] = g[j][i] = gap(shapes[i], shapes[j])
    nn = [min(g[i][j] for j in range(len(shapes)) if j != i) for i in range(len(shapes))]
    narrow = sum(1 for i in range(len(shapes)) for j in range(i + 1, len(shapes))
                 if g[i][j] < NARROW_GAP_M)
    return min(nn), sum(nn) / len(nn), narrow


def measure_world(world, stats):
    """The measures of one world (warmstart.world/1 dict) and its warmstart.world-stats/1."""
    fp = stats["flight_plane"]
    b = stats["bounds"]
    area = (b["max"][0] - b["min"][0]) * (b["max"][1] - b["min"][1])
    m = {"obstacle_count": stats["obstacle_count"],
         "obstacles_by_type": dict(stats.get("obstacles_by_type", {})),
         "free_fraction_bounds": fp["free_fraction"],
         "bounds_area_m2": area,
         "occupied_area_m2": area * (1.0 - fp["free_fraction"]),
         "altitude_m": fp["z_m"]}
    z = world.get("start", [0.0, 0.0, fp["z_m"]])[2]
    start = tuple(world.get("start", [0.0, 0.0, z])[:2])
    goal = tuple(world.get("goal", [30.0, 0.0, z])[:2])
    obstacles = world.get("obstacles", [])
    pts = [tuple(reference_point(o)) for o in obstacles]
    m.update(centre_measures(pts))
    x0, x1, y0, y1 = WINDOW
    m["window_obstacles"] = sum(1 for p in pts if x0 <= p[0] <= x1 and y0 <= p[1] <= y1)
    m["density_per_100m2"] = 100.0 * m["window_obstacles"] / ((x1 - x0) * (y1 - y0))
    sizes = [s for o in obstacles for s in horizontal_sizes(o)]
    m["horizontal_size_min_m"] = min(sizes) if sizes else None
    m["horizontal_size_max_m"] = max(sizes) if sizes else None
    try:
        at_z = [s for s in (section(o, z) for o in obstacles) if s is not None]
        feet = [section(o, None) for o in obstacles]
    except InputError as e:
        m["unmeasured"] = str(e)
        for k in ("obstacles_at_altitude", "window_free_fraction", "min_gap_m", "mean_nn_gap_m",
                  "narrow_pairs", "min_footprint_gap_m", "line_blockers", "line_near",
                  "line_clearance_m"):
            m[k] = None
        return m
    m["obstacles_at_altitude"] = len(at_z)
    m["window_free_fraction"] = window_free_fraction(at_z)
    m["min_gap_m"], m["mean_nn_gap_m"], m["narrow_pairs"] = _nn_gaps(at_z)
    m["min_footprint_gap_m"] = _nn_gaps(feet)[0]
    d = [segment_distance(s, start, goal) for s in at_z]
    m["line_blockers"] = sum(1 for x in d if x <= 0.0)
    m["line_near"] = sum(1 for x in d if x <= NEAR_LINE_M)
    m["line_clearance_m"] = min(d) if d else None
    return m


# ---------------------------------------------------------------------------------------------
# Running the binary.


def check_binary(path):
    if not (os.path.isfile(path) and os.access(path, os.X_OK)):
        raise InputError(f"warmstart binary not found or not executable: {path} "
                         "(build it, or pass --bin PATH)")


def run_bin(binary, *args):
    cmd = [binary] + list(args)
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        msg = (r.stderr.strip() or r.stdout.strip()).splitlines()
        raise CommandError(f"`{' '.join(shlex.quote(c) for c in cmd)}` exited {r.returncode}: "
                           f"{msg[-1] if msg else 'no output'}")
    return r.stdout


def world_stats(binary, path):
    out = run_bin(binary, "world", "stats", "--json", path)
    try:
        return json.loads(out)
    except json.JSONDecodeError as e:
        raise CommandError(f"`world stats --json {path}`: not JSON ({e})")


def scene_descriptions(binary):
    try:
        out = run_bin(binary, "world", "list")
    except CommandError:
        return {}
    d = {}
    for line in out.splitlines():
        parts = line.split(None, 1)
        if len(parts) == 2:
            d[parts[0]] = parts[1].strip()
    return d


def measure_scene_seed(binary, scene, seed, tmp):
    path = os.path.join(tmp, f"{scene}-{seed}.json")
    run_bin(binary, "world", "generate", "--scene", scene, "--seed", str(seed), "-o", path)
    with open(path) as f:
        world = json.load(f)
    m = measure_world(world, world_stats(binary, path))
    m["seed"] = seed
    return m


def measure_files(binary, files):
    """--measure: the measures of world files, for the reference file."""
    out = []
    with tempfile.TemporaryDirectory() as tmp:
        for path in files:
            if path.lower().endswith((".world", ".sdf")):
                js = os.path.join(tmp, os.path.basename(path) + ".json")
                run_bin(binary, "world", "import-sdf", path, "-o", js)
            else:
                js = path
            with open(js) as f:
                world = json.load(f)
            out.append({"file": os.path.basename(path),
                        "measures": measure_world(world, world_stats(binary, path))})
    return {"schema": MEASURES_SCHEMA, "worlds": out}


# ---------------------------------------------------------------------------------------------
# Aggregation and comparison.


def aggregate(per_seed):
    agg = {}
    for k in MEASURE_KEYS:
        v = [m[k] for m in per_seed if m.get(k) is not None]
        agg[k] = ({"mean": sum(v) / len(v), "min": min(v), "max": max(v), "n": len(v)}
                  if v else None)
    types = sorted({t for m in per_seed for t in m.get("obstacles_by_type", {})})
    agg["obstacles_by_type_mean"] = {
        t: sum(m.get("obstacles_by_type", {}).get(t, 0) for m in per_seed) / len(per_seed)
        for t in types} if per_seed else {}
    return agg


def compare(ours, paper, per_seed):
    """Per measure: where the paper's world lies against our seeds, and what that means;
    seeds_as_hard counts our seeds at least as hard as the paper's world on a measure with a
    difficulty direction."""
    out = {}
    for key, label, unit, harder, _ in MEASURES:
        a, p = ours.get(key), paper.get(key) if paper else None
        if a is None or p is None:
            continue
        eps = 1e-9 * max(1.0, abs(p))
        values = [m[key] for m in per_seed if m.get(key) is not None]
        as_hard = (None if harder == 0 else
                   sum(1 for v in values if (v >= p - eps if harder > 0 else v <= p + eps)))
        if p < a["min"] - eps:
            where = "below"
        elif p > a["max"] + eps:
            where = "above"
        else:
            where = "within"
        if where == "within" or harder == 0:
            verdict = "in range" if where == "within" else "differs"
        else:
            paper_harder = (where == "above") == (harder > 0)
            verdict = "paper harder" if paper_harder else "paper easier"
        out[key] = {"paper": p, "ours_mean": a["mean"], "ours_min": a["min"],
                    "ours_max": a["max"], "paper_vs_our_seeds": where, "verdict": verdict,
                    "seeds_as_hard": as_hard, "seeds": len(values)}
    return out


COUNT_KEYS = {"obstacle_count", "obstacles_at_altitude", "window_obstacles", "narrow_pairs",
              "line_blockers", "line_near"}


def fmt(x, key=""):
    if x is None:
        return "-"
    if "fraction" in key:
        return f"{x:.3f}"
    if isinstance(x, int) or (key in COUNT_KEYS and float(x).is_integer()):
        return str(int(x))
    return f"{x:.2f}"


def _phrase(key, c, n):
    label = dict((m[0], m[1]) for m in MEASURES)[key]
    return (f"{label} {fmt(c['paper'], key)} vs ours {fmt(c['ours_mean'], key)} "
            f"[{fmt(c['ours_min'], key)}, {fmt(c['ours_max'], key)}]")


def what_differs(scene, comparison, n_seeds, reference_world):
    """A short paragraph from the comparison: only what the numbers show."""
    if not comparison:
        return ("No measured reference world to compare with; only the paper's stated settings "
                "are listed.")
    harder = [k for k, c in comparison.items() if c["verdict"] == "paper harder"]
    easier = [k for k, c in comparison.items() if c["verdict"] == "paper easier"]
    inrange = [k for k, c in comparison.items() if c["verdict"] == "in range"
               and dict((m[0], m[3]) for m in MEASURES)[k] != 0]
    parts = [f"Against our {n_seeds} seeds (mean [min, max]), the paper's world "
             f"({reference_world})"]
    if harder:
        parts.append(" is harder than every one of our seeds on: " +
                     "; ".join(_phrase(k, comparison[k], n_seeds) for k in harder) + ".")
    else:
        parts.append(" is harder than all our seeds on none of the measures.")
    if easier:
        parts.append(" It is easier than every seed on: " +
                     "; ".join(_phrase(k, comparison[k], n_seeds) for k in easier) + ".")
    labels = dict((m[0], m[1]) for m in MEASURES)
    edge = [k for k in inrange if comparison[k]["seeds_as_hard"] is not None
            and comparison[k]["seeds_as_hard"] <= 0.1 * comparison[k]["seeds"]
            and comparison[k]["ours_min"] != comparison[k]["ours_max"]]
    if edge:
        parts.append(" Within our range but at its hard end (at most 10% of our seeds as hard): "
                     + "; ".join(f"{_phrase(k, comparison[k], n_seeds)}, "
                                 f"{comparison[k]['seeds_as_hard']} of "
                                 f"{comparison[k]['seeds']} seeds as hard" for k in edge) + ".")
    rest = [k for k in inrange if k not in edge]
    if rest:
        parts.append(" Within our range: " + ", ".join(labels[k] for k in rest) + ".")
    parts.append(" These are geometric measures at the flight plane only; they do not by "
                 "themselves say how much of the success-rate gap the geometry explains.")
    return "".join(parts)


def load_reference(path):
    try:
        with open(path) as f:
            ref = json.load(f)
    except OSError as e:
        raise InputError(f"cannot read the reference file {path}: {e.strerror}")
    except json.JSONDecodeError as e:
        raise InputError(f"reference file {path}: not JSON ({e})")
    if not isinstance(ref.get("worlds"), dict):
        raise InputError(f"reference file {path}: no 'worlds' object")
    return ref


def parse_seeds(text):
    seeds = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part:
                lo, hi = (int(x) for x in part.split("-", 1))
                if hi < lo:
                    raise ValueError
                seeds.extend(range(lo, hi + 1))
            else:
                seeds.append(int(part))
        except ValueError:
            raise InputError(f"--seeds: expected N, N-M or a comma list of those, got {text!r}")
    if not seeds or any(s < 0 for s in seeds):
        raise InputError(f"--seeds: expected seeds >= 0, got {text!r}")
    return seeds


# ---------------------------------------------------------------------------------------------
# Output.


def as_hard(c):
    if not c or c.get("seeds_as_hard") is None:
        return "-"
    return f"{c['seeds_as_hard']}/{c['seeds']}"


def summary_lines(result):
    """The report's header and the per-scene summary table."""
    L = []
    L.append("# Scene difficulty: this project's scenes vs the paper's\n")
    L.append(f"Command: `{result['command']}`  ")
    L.append(f"Seeds: {result['seeds_text']} ({len(result['seeds'])} per scene); flight plane "
             f"z = the start's z; corridor x {WINDOW[0]:g}..{WINDOW[1]:g}, y {WINDOW[2]:g}.."
             f"{WINDOW[3]:g} m ({WINDOW_STEP_M:g} m cells); straight segment = start to goal.  ")
    ref = result.get("reference") or {}
    L.append(f"Paper text: {PAPER_TEXT_SOURCE['file']} (sha256 "
             f"{PAPER_TEXT_SOURCE['sha256'][:12]}...). {PAPER_COMMON['flight']}; "
             f"{PAPER_COMMON['simulator']}.  ")
    L.append(f"Reference worlds: {ref.get('file', '-')} (measured from "
             f"{REFERENCE_REPO['repo']} at {REFERENCE_REPO['snapshot_commit'][:12]}).\n")
    L.append("Measures from `world stats` as it reports them; the rest computed here from the "
             "world JSON (sections at the flight plane: boxes as yawed rectangles, cylinders "
             "as discs, trees as trunk/crown-cone discs). Gaps are between boundaries (0: "
             "touching or overlapping). The paper's value comes from one fixed world file; "
             "ours from one world per seed.\n")

    L.append("## Summary\n")
    L.append("| scene | obstacles ours / paper | corridor free fraction ours / paper | "
             "min gap at 2 m ours (min over seeds) / paper | on straight segment ours / "
             "paper | paper harder on | paper easier on |")
    L.append("|---|---|---|---|---|---|---|")
    for name, s in result["scenes"].items():
        a, p, c = s["ours"]["aggregate"], s.get("paper_world_measures") or {}, s["comparison"]

        def pair(key, stat="mean"):
            v = a.get(key)
            return f"{fmt(v[stat] if v else None, key)} / {fmt(p.get(key), key)}"
        L.append(f"| {name} | {pair('obstacle_count')} | {pair('window_free_fraction')} | "
                 f"{pair('min_gap_m', 'min')} | {pair('line_blockers')} | "
                 f"{sum(1 for x in c.values() if x['verdict'] == 'paper harder')} | "
                 f"{sum(1 for x in c.values() if x['verdict'] == 'paper easier')} |")
    L.append("")
    return L


def scene_source_lines(name, s):
    """One scene's heading and where its descriptions come from: this project, the paper's
    text, the reference generator and the reference world."""
    L = []
    pt = s["paper_text"]
    L.append(f"## {name} (paper {pt['name']}, scene {pt['scene_id']})\n")
    L.append(f"- This project (`world list`): {s.get('project_description') or '-'}")
    extra = ""
    if "obstacle_count" in pt:
        extra = (f": {pt['obstacle_count']} obstacles, widths {pt['width_range_m'][0]:g}-"
                 f"{pt['width_range_m'][1]:g} m, centres x 3..27, y -5..5, min spacing "
                 f"{pt['min_spacing_m']:g} m")
    L.append(f"- Paper text: {pt['text']}{extra}"
             + (f" (Table obs_setting, line {pt['table_line']})." if "table_line" in pt
                else "."))
    g = s.get("reference_generator")
    if g:
        L.append(f"- Reference generator (Worlds_description.md @"
                 f"{REFERENCE_GENERATOR['worlds_description']['commit'][:7]}): sizes "
                 f"{g['size_range_m'][0]:g}-{g['size_range_m'][1]:g} m, x "
                 f"{g['pose_x_m'][0]:g}..{g['pose_x_m'][1]:g}, y {g['pose_y_m'][0]:g}.."
                 f"{g['pose_y_m'][1]:g}, clearance {g['clearance_m']:g} m along x or y; "
                 f"{REFERENCE_GENERATOR['rule']['behaviour'].split(';')[0]} "
                 f"(generate_worlds.py @{REFERENCE_GENERATOR['rule']['commit'][:7]}).")
    rw = s.get("reference_world")
    if rw:
        L.append(f"- Paper world measured: `{rw.get('file')}` @{str(rw.get('commit'))[:7]}"
                 + (f" ({rw['note']})" if rw.get("note") else "") + ".")
    L.append("")
    return L


def scene_measure_lines(s):
    """One scene's table of measures, ours (over the seeds) beside the paper world's, and what
    differs."""
    L = []
    L.append("| measure | ours mean | ours min | ours max | paper world | paper vs our "
             "seeds | our seeds as hard |")
    L.append("|---|---|---|---|---|---|---|")
    a, p, c = s["ours"]["aggregate"], s.get("paper_world_measures") or {}, s["comparison"]
    for key, label, unit, _, source in MEASURES:
        v = a.get(key)
        if v is None and p.get(key) is None:
            continue
        lab = f"{label} ({unit})" if unit else label
        L.append(f"| {lab} [{source}] | {fmt(v['mean'] if v else None, key)} | "
                 f"{fmt(v['min'] if v else None, key)} | {fmt(v['max'] if v else None, key)}"
                 f" | {fmt(p.get(key), key)} | "
                 f"{c[key]['paper_vs_our_seeds'] + ': ' + c[key]['verdict'] if key in c else '-'}"
                 f" | {as_hard(c.get(key))} |")
    types = a.get("obstacles_by_type_mean") or {}
    ptypes = p.get("obstacles_by_type") or {}
    L.append(f"| obstacle types [world stats] | "
             f"{', '.join(f'{t} {n:g}' for t, n in types.items()) or '-'} | | | "
             f"{', '.join(f'{t} {n}' for t, n in ptypes.items()) or '-'} | | |")
    L.append("")
    L.append(f"**What differs.** {s['what_differs']}\n")
    return L


def markdown(result):
    L = summary_lines(result)
    for name, s in result["scenes"].items():
        L += scene_source_lines(name, s) + scene_measure_lines(s)
    return "\n".join(L) + "\n"


def parse_arguments(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default="./build/apps/warmstart", help="the warmstart binary")
    ap.add_argument("--seeds", default="1-20", help="world seeds: N, N-M or a comma list")
    ap.add_argument("--scenes", default=",".join(PAPER_SCENES), help="comma list of scenes")
    ap.add_argument("--reference", default=DEFAULT_REFERENCE,
                    help="measures of the paper's world files (reference-world-stats.json)")
    ap.add_argument("--out-md", help="write the Markdown report here")
    ap.add_argument("--out-json", help="write the JSON result here")
    ap.add_argument("--measure", nargs="+", metavar="WORLD",
                    help="print the measures of these world files as JSON and exit")
    return ap.parse_args(argv)


def result_header(args, argv, seeds, ref):
    """The result's settings and sources, before any scene is measured."""
    return {"schema": SCHEMA,
            "command": " ".join(shlex.quote(a) for a in
                                ["scripts/scene_difficulty.py"] + list(
                                    sys.argv[1:] if argv is None else argv)),
            "bin": args.bin, "seeds": seeds, "seeds_text": args.seeds,
            "window_m": dict(zip(("x_min", "x_max", "y_min", "y_max"), WINDOW)),
            "near_line_m": NEAR_LINE_M, "narrow_gap_m": NARROW_GAP_M,
            "paper_text_source": PAPER_TEXT_SOURCE, "paper_common": PAPER_COMMON,
            "reference_repo": REFERENCE_REPO, "reference_generator": REFERENCE_GENERATOR,
            "reference": {"file": os.path.relpath(args.reference, REPO_ROOT)
                          if args.reference.startswith(REPO_ROOT) else args.reference,
                          "source": ref.get("source")},
            "measures": [{"key": k, "label": l, "unit": u, "harder_when": h, "from": src}
                         for k, l, u, h, src in MEASURES],
            "scenes": {}}


def reference_generator_of(ref_name):
    """The reference generator's settings for a random reference world, else None."""
    if not (ref_name and ref_name.startswith("rand_world_")):
        return None
    n = ref_name.rsplit("_", 1)[-1]
    wd = REFERENCE_GENERATOR["worlds_description"]
    return {"size_range_m": wd["size_range_m"][n], "pose_x_m": wd["pose_x_m"],
            "pose_y_m": wd["pose_y_m"], "clearance_m": wd["clearance_m"]}


def scene_result(binary, scene, seeds, ref, descriptions, tmp):
    """One scene measured over the seeds, beside the paper's text and reference world."""
    per_seed = [measure_scene_seed(binary, scene, s, tmp) for s in seeds]
    agg = aggregate(per_seed)
    ref_name = REFERENCE_WORLD_OF.get(scene)
    rw = ref["worlds"].get(ref_name) if ref_name else None
    paper = rw.get("measures") if rw else None
    comparison = compare(agg, paper, per_seed)
    return {
        "project_description": descriptions.get(scene),
        "paper_text": PAPER_SCENE_TEXT.get(scene, {"scene_id": "-", "name": scene,
                                                   "text": "not a paper scene"}),
        "reference_generator": reference_generator_of(ref_name),
        "reference_world": ({k: v for k, v in rw.items() if k != "measures"}
                            if rw else None),
        "paper_world_measures": paper,
        "ours": {"aggregate": agg, "per_seed": per_seed},
        "comparison": comparison,
        "what_differs": what_differs(scene, comparison, len(seeds),
                                     rw.get("file") if rw else "-"),
    }


def write_outputs(args, result):
    if args.out_json:
        with open(args.out_json, "w") as f:
            json.dump(result, f, indent=2)
            f.write("\n")
    if args.out_md:
        with open(args.out_md, "w") as f:
            f.write(markdown(result))
    if not args.out_json and not args.out_md:
        sys.stdout.write(markdown(result))


def main(argv=None):
    args = parse_arguments(argv)
    try:
        check_binary(args.bin)
        if args.measure:
            json.dump(measure_files(args.bin, args.measure), sys.stdout, indent=2)
            sys.stdout.write("\n")
            return 0
        seeds = parse_seeds(args.seeds)
        scenes = [s.strip() for s in args.scenes.split(",") if s.strip()]
        ref = load_reference(args.reference)
        t0 = time.monotonic()
        descriptions = scene_descriptions(args.bin)
        result = result_header(args, argv, seeds, ref)
        with tempfile.TemporaryDirectory() as tmp:
            for scene in scenes:
                result["scenes"][scene] = scene_result(args.bin, scene, seeds, ref,
                                                       descriptions, tmp)
        result["elapsed_s"] = round(time.monotonic() - t0, 2)
    except InputError as e:
        print(f"scene_difficulty.py: {e}", file=sys.stderr)
        return 2
    except CommandError as e:
        print(f"scene_difficulty.py: {e}", file=sys.stderr)
        return 1
    write_outputs(args, result)
    print(f"scene_difficulty.py: {len(scenes)} scenes x {len(seeds)} seeds in "
          f"{result['elapsed_s']:.1f} s", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
