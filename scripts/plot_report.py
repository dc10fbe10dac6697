#!/usr/bin/env python3
"""Figures from warmstart sweep directories (Debian's python3-matplotlib).

  scripts/plot_report.py DIR [DIR ...] -o FIG_DIR [--traces TRACE.json ...] [--formats png,pdf]
  scripts/plot_report.py -o FIG_DIR --solves SOLVE.json ...   (from `warmstart solve --history`)

Records are loaded by scripts/load_runs.py (a pandas DataFrame). Writes, as PNG and PDF (or the
--formats given):
  iterations.*      box plots of mean L-BFGS iterations per flight, per scene and planner
  replan_time.*     box plots of mean replanning time (ms) per flight, per scene and planner
  success.*         success rate per scene and planner, with Wilson 95% intervals
  flight-<name>.*   for each --traces file (from `warmstart fly --trace`): top view with the
                    initial guesses dashed and the optimized trajectories solid, titled with the
                    trace's scene, seed, planner and run seed, the legend right of the axes
  convergence-<name>.*  for each --solves file (`warmstart solve ... --history -o FILE`, one
                    initializer or several): cost (log scale) and gradient norm against
                    iteration, one line per initializer
"""
import argparse
import json
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from debian_python import require  # noqa: E402

if __name__ == "__main__":
    require(("matplotlib", "python3-matplotlib"), ("pandas", "python3-pandas"))

import matplotlib  # noqa: E402

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from load_runs import load_runs  # noqa: E402
from report_helpers import box_corners, ordered, wilson  # noqa: E402


FORMATS = ("png", "pdf")


def save(fig, out_dir, name):
    for ext in FORMATS:
        path = os.path.join(out_dir, f"{name}.{ext}")
        fig.savefig(path, dpi=150, bbox_inches="tight")
        print(f"wrote {path}", file=sys.stderr)
    plt.close(fig)


def box_plot(runs, key, ylabel, out_dir, name):
    """runs: the DataFrame of load_runs (one row per flight)."""
    scenes = ordered(runs["scene"])
    planners = ordered(runs["planner"])
    fig, ax = plt.subplots(figsize=(max(6, 1.2 * len(scenes) * len(planners) / 2), 4))
    width = 0.8 / max(1, len(planners))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    successful = runs[runs["success"] == True]  # noqa: E712 (NaN for a run that threw)
    for j, planner in enumerate(planners):
        data, positions = [], []
        for i, scene in enumerate(scenes):
            cell = successful[(successful["scene"] == scene) & (successful["planner"] == planner)]
            values = cell[key].dropna().tolist() if key in cell else []
            data.append(values if values else [float("nan")])
            positions.append(i + (j - (len(planners) - 1) / 2) * width)
        parts = ax.boxplot(data, positions=positions, widths=width * 0.9, patch_artist=True,
                           showfliers=False)
        for box in parts["boxes"]:
            box.set_facecolor(colours[j % len(colours)])
            box.set_alpha(0.7)
        ax.plot([], [], color=colours[j % len(colours)], linewidth=8, alpha=0.7, label=planner)
    ax.set_xticks(range(len(scenes)))
    ax.set_xticklabels(scenes, rotation=30, ha="right")
    ax.set_ylabel(ylabel)
    ax.set_title(f"{ylabel} per successful flight")
    ax.legend(fontsize="small")
    ax.grid(axis="y", alpha=0.3)
    save(fig, out_dir, name)


def success_bars(runs, out_dir):
    scenes = ordered(runs["scene"])
    planners = ordered(runs["planner"])
    fig, ax = plt.subplots(figsize=(max(6, 0.6 * len(scenes) * len(planners)), 4))
    width = 0.8 / max(1, len(planners))
    for j, planner in enumerate(planners):
        rates, lows, highs, xs = [], [], [], []
        for i, scene in enumerate(scenes):
            cell = runs[(runs["scene"] == scene) & (runs["planner"] == planner)]
            n = len(cell)
            k = int((cell["success"] == True).sum())  # noqa: E712
            rate = k / n if n else 0.0
            low, high = wilson(k, n)
            rates.append(rate)
            lows.append(rate - low)
            highs.append(high - rate)
            xs.append(i + (j - (len(planners) - 1) / 2) * width)
        ax.bar(xs, rates, width * 0.9, yerr=[lows, highs], capsize=2, label=planner, alpha=0.8)
    ax.set_xticks(range(len(scenes)))
    ax.set_xticklabels(scenes, rotation=30, ha="right")
    ax.set_ylim(0, 1.05)
    ax.set_ylabel("success rate")
    ax.set_title("Success rate (Wilson 95% intervals)")
    ax.legend(fontsize="small")
    ax.grid(axis="y", alpha=0.3)
    save(fig, out_dir, "success")


def draw_obstacle(ax, o):
    kind = o.get("type")
    if kind == "box":
        ax.add_patch(plt.Polygon(box_corners(o), color="0.45"))
    elif kind in ("cylinder", "sphere"):
        ax.add_patch(plt.Circle((o["center"][0], o["center"][1]), o["radius"], color="0.45"))
    elif kind == "tree":
        ax.add_patch(plt.Circle((o["base"][0], o["base"][1]), o["crown_radius"], color="0.7"))
        ax.add_patch(plt.Circle((o["base"][0], o["base"][1]), o["trunk_radius"], color="0.35"))


def flight_figure(trace_path, out_dir):
    with open(trace_path) as f:
        trace = json.load(f)
    fig, ax = plt.subplots(figsize=(10, 4))
    for o in trace.get("world", {}).get("obstacles", []):
        draw_obstacle(ax, o)
    for plan in trace.get("plans", []):
        for guess in plan.get("guesses", []):
            xs = [p[0] for p in guess]
            ys = [p[1] for p in guess]
            ax.plot(xs, ys, "--", color="tab:blue", linewidth=0.8, alpha=0.7)
        samples = plan.get("trajectory", [])
        if samples:
            ax.plot([p[0] for p in samples], [p[1] for p in samples], "-", color="tab:green",
                    linewidth=1.0, alpha=0.8)
    flown = trace.get("samples", [])
    if flown:
        ax.plot([s["position"][0] for s in flown], [s["position"][1] for s in flown], "-",
                color="black", linewidth=1.5, label="flown")
    ax.plot([], [], "--", color="tab:blue", label="initial guesses")
    ax.plot([], [], "-", color="tab:green", label="optimized")
    world = trace.get("world", {})
    for key, colour in (("start", "green"), ("goal", "red")):
        if key in world:
            ax.plot(world[key][0], world[key][1], "o", color=colour, label=key)
    ax.add_patch(plt.Rectangle((0, 0), 0, 0, color="0.45", label="obstacle"))
    ax.set_aspect("equal")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    # Outside the axes, so that it covers no obstacle or path (save() crops to include it).
    ax.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0)
    name = os.path.splitext(os.path.basename(trace_path))[0]
    flight = trace.get("flight")  # traces before it was recorded: the world's name
    if flight:
        ax.set_title(f"scene {flight.get('scene')}, seed {flight.get('world_seed')} | "
                     f"planner {flight.get('planner')} | run seed {flight.get('run_seed')}")
    else:
        ax.set_title(world.get("name", name))
    save(fig, out_dir, "flight-" + name)


def history_series(record):
    """[(initializer, history)] of a warmstart.solve/1 or warmstart.solve-comparison/1 record:
    each optimized solve's "history" ({"iteration", "cost", "gradient_norm"}), in order."""
    schema = record.get("schema")
    if schema == "warmstart.solve-comparison/1":
        solves = record.get("solves", [])
    elif schema == "warmstart.solve/1":
        solves = [record]
    else:
        raise ValueError(f"expected a warmstart.solve/1 or warmstart.solve-comparison/1 record, "
                         f"got schema {schema!r}")
    return [(s["initializer"], s["history"]) for s in solves if "history" in s]


def convergence_figure(solve_path, out_dir):
    with open(solve_path) as f:
        record = json.load(f)
    try:
        series = history_series(record)
    except ValueError as e:
        sys.exit(f"{solve_path}: {e}")
    if not series:
        sys.exit(f"{solve_path}: no solve carries a history; run `warmstart solve ... --history`")
    fig, (cost_ax, grad_ax) = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name, history in series:
        line, = cost_ax.plot(history["iteration"], history["cost"], "-", linewidth=1.2, label=name)
        grad_ax.plot(history["iteration"], history["gradient_norm"], "-", linewidth=1.0,
                     color=line.get_color())
    cost_ax.set_yscale("log")
    grad_ax.set_yscale("log")
    cost_ax.set_ylabel("cost")
    grad_ax.set_ylabel("gradient 2-norm")
    grad_ax.set_xlabel("iteration (0: the initial guess)")
    cost_ax.legend(fontsize="small", loc="upper right")
    name = os.path.splitext(os.path.basename(solve_path))[0]
    cost_ax.set_title(f"{record.get('problem_file', name)}: cost per iteration")
    save(fig, out_dir, "convergence-" + name)


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directories", nargs="*")
    parser.add_argument("-o", "--out", required=True)
    parser.add_argument("--traces", nargs="*", default=[])
    parser.add_argument("--solves", nargs="*", default=[],
                        help="solve JSON files written with `warmstart solve --history -o FILE`")
    parser.add_argument("--formats", default="png,pdf",
                        help="comma-separated file types to write (default png,pdf)")
    args = parser.parse_args()
    global FORMATS
    FORMATS = tuple(f.strip().lstrip(".") for f in args.formats.split(",") if f.strip())
    if not FORMATS:
        parser.error("--formats: give at least one file type, e.g. png")
    os.makedirs(args.out, exist_ok=True)
    if args.directories:
        runs = load_runs(args.directories)
        runs = runs[runs["schema"] == "warmstart.flight/1"] if "schema" in runs else runs[:0]
        if runs.empty:
            sys.exit("no flight records in " + ", ".join(args.directories))
        box_plot(runs, "mean_iterations", "mean L-BFGS iterations", args.out, "iterations")
        box_plot(runs, "mean_replan_time_ms", "mean replanning time (ms)", args.out, "replan_time")
        success_bars(runs, args.out)
    for trace in args.traces:
        flight_figure(trace, args.out)
    for solve in args.solves:
        convergence_figure(solve, args.out)


if __name__ == "__main__":
    main()
