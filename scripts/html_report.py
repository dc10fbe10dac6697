#!/usr/bin/env python3
"""One self-contained, browsable HTML report of warmstart sweep directories.

  scripts/html_report.py DIR [DIR ...] -o report.html [--warmstart BIN] [--traces T.json ...]

(`warmstart report DIR... --format html -o report.html` runs this script.) Uses Debian's
python3-plotly; its JavaScript bundle is inlined, so the page needs no network. Contents:
  * per scene, a table per planner: flights, success with its Wilson 95% interval, L-BFGS
    iterations, replanning time and trajectory cost (means over successful flights, medians);
  * box plots of iterations and replanning time per flight, every flight a point;
  * success bars with Wilson 95% intervals;
  * a top view of every flight, one world at a time (a menu per scene): the obstacles (the world
    regenerated with `warmstart world generate`), each flight's path through its replanning
    starts and the local targets it planned to; with --traces (`warmstart fly --trace`), those
    flights' initial guesses and optimized trajectories too. Records keep replan starts and
    targets, not guesses. Each planner has a colour and a dash pattern; clicking its legend
    entry hides or shows all its paths. Paths are decimated for display (points at least
    MIN_STEP_M = 5 cm apart, at most MAX_POINTS = 300 per path, rounded to 1 cm).
The page holds one copy of plotly.js (Debian's unminified bundle, about 8.7 MB) in its head;
the figures add about 4 KB per flight.
Hovering a flight (a point or a path) shows its scene, planner, seeds and record fields.
Solves sweeps get the table and box plots per problem instead.
"""
import argparse
import html
import json
import math
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from debian_python import require  # noqa: E402

if __name__ == "__main__":
    require(("plotly", "python3-plotly"), ("pandas", "python3-pandas"))

import plotly  # noqa: E402
import plotly.graph_objects as go  # noqa: E402
import plotly.io as pio  # noqa: E402

from load_runs import frame_of, read_records  # noqa: E402
from report_helpers import box_corners, ordered, wilson  # noqa: E402

COLOURS = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2",
           "#7f7f7f", "#bcbd22", "#17becf"]
DASHES = ["solid", "dash", "dot", "dashdot", "longdash", "longdashdot"]
SYMBOLS = ["circle", "square", "diamond", "triangle-up", "triangle-down", "pentagon"]


def number(x, digits=3):
    try:
        x = float(x)
    except (TypeError, ValueError):
        return "-"
    return "-" if math.isnan(x) else f"{x:.{digits}g}" if abs(x) >= 1e4 else f"{x:.{digits}f}"


def hover_of(record, fields):
    lines = [f"<b>{html.escape(str(record.get('planner')))}</b> on {record.get('scene')}",
             f"world seed {record.get('world_seed')}, run seed {record.get('run_seed')}"]
    for key in fields:
        value = record.get(key)
        if key in record and not isinstance(value, (dict, list)):
            shown = number(value) if isinstance(value, float) else str(value)
            lines.append(f"{key}: {html.escape(shown)}")
    return "<br>".join(lines)


# Top views are drawn from points at least MIN_STEP_M apart and at most MAX_POINTS per path,
# rounded to the centimetre: what a screen shows, at a fraction of the page size.
MIN_STEP_M = 0.05
MAX_POINTS = 300


def decimated(points):
    """x and y lists of `points` (each [x, y, ...]) for display: a point is kept when it lies at
    least MIN_STEP_M from the last kept one (the last point replaces the last kept), then at most MAX_POINTS
    evenly spaced ones (both ends kept); coordinates rounded to 0.01 m."""
    kept = []
    for p in points:
        if not kept or math.hypot(p[0] - kept[-1][0], p[1] - kept[-1][1]) >= MIN_STEP_M:
            kept.append(p)
    if len(kept) > 1 and kept[-1] is not points[-1]:  # the end, in place of a point too near it
        kept[-1] = points[-1]
    if len(kept) > MAX_POINTS:
        step = (len(kept) - 1) / (MAX_POINTS - 1)
        kept = [kept[round(i * step)] for i in range(MAX_POINTS)]
    return [round(p[0], 2) for p in kept], [round(p[1], 2) for p in kept]


FLIGHT_FIELDS = ["success", "failure_reason", "mean_iterations", "mean_replan_time_ms",
                 "trajectory_cost", "replans", "flight_time_s", "min_clearance_m", "key"]
SOLVE_FIELDS = ["problem.index", "problem.accepted", "problem.iterations", "problem.total_ms",
                "problem.cost.total", "problem.status"]


def scene_table(df, scene, solves):
    cell = df[df["scene"] == scene]
    rows = []
    for planner in ordered(cell["planner"]):
        p = cell[cell["planner"] == planner]
        if solves:
            ok = p[p["problem.accepted"] == True]  # noqa: E712
            rows.append([planner, str(len(p)), f"{len(ok)}/{len(p)}",
                         f"{number(p['problem.iterations'].mean(), 2)} "
                         f"(med {number(p['problem.iterations'].median(), 1)})",
                         f"{number(p['problem.total_ms'].mean())} "
                         f"(med {number(p['problem.total_ms'].median())})",
                         number(p["problem.cost.total"].mean(), 2)])
            continue
        ok = p[p["success"] == True]  # noqa: E712
        low, high = wilson(len(ok), len(p))
        rows.append([planner, str(len(p)),
                     f"{len(ok) / len(p):.2f} ({len(ok)}/{len(p)}) [{low:.2f}, {high:.2f}]",
                     f"{number(ok['mean_iterations'].mean(), 2)} "
                     f"(med {number(ok['mean_iterations'].median(), 2)})",
                     f"{number(ok['mean_replan_time_ms'].mean())} "
                     f"(med {number(ok['mean_replan_time_ms'].median())})",
                     number(ok["trajectory_cost"].mean(), 2)])
    head = (["planner", "problems", "accepted", "iterations", "total time (ms)", "final cost"]
            if solves else ["planner", "flights", "success [Wilson 95%]",
                            "iterations per replan", "replanning time (ms)", "trajectory cost"])
    out = ["<table><thead><tr>" + "".join(f"<th>{h}</th>" for h in head) + "</tr></thead>"]
    for row in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>")
    return "\n".join(out + ["</table>"])


def box_figure(df, hover, key, title, solves):
    fig = go.Figure()
    planners = ordered(df["planner"])
    for j, planner in enumerate(planners):
        p = df[df["planner"] == planner]
        if not solves:
            p = p[p["success"] == True]  # noqa: E712
        p = p[p[key].notna()]
        fig.add_trace(go.Box(
            x=p["scene"].tolist(), y=p[key].tolist(), name=planner, boxpoints="all",
            jitter=0.4, pointpos=0, marker=dict(size=4, color=COLOURS[j % len(COLOURS)]),
            hovertext=[hover[i] for i in p.index], hoverinfo="text+y"))
    fig.update_layout(boxmode="group", title=title, height=420, margin=dict(t=50, b=40),
                      legend=dict(orientation="h"))
    return fig


def success_figure(df):
    fig = go.Figure()
    scenes = ordered(df["scene"])
    for j, planner in enumerate(ordered(df["planner"])):
        rates, plus, minus, text = [], [], [], []
        for scene in scenes:
            cell = df[(df["scene"] == scene) & (df["planner"] == planner)]
            n, k = len(cell), int((cell["success"] == True).sum())  # noqa: E712
            rate = k / n if n else 0.0
            low, high = wilson(k, n)
            rates.append(rate)
            plus.append(high - rate)
            minus.append(rate - low)
            text.append(f"{planner} on {scene}: {k}/{n} [{low:.2f}, {high:.2f}]")
        fig.add_trace(go.Bar(x=scenes, y=rates, name=planner, hovertext=text, hoverinfo="text",
                             marker_color=COLOURS[j % len(COLOURS)],
                             error_y=dict(type="data", symmetric=False, array=plus,
                                          arrayminus=minus)))
    fig.update_layout(barmode="group", title="Success rate (Wilson 95% intervals)",
                      yaxis=dict(range=[0, 1.05]), height=380, legend=dict(orientation="h"))
    return fig


def obstacle_shapes(world):
    shapes = []
    for o in world.get("obstacles", []):
        kind = o.get("type")
        if kind in ("cylinder", "sphere", "tree"):
            cx, cy = (o["base"] if kind == "tree" else o["center"])[:2]
            r = o["crown_radius"] if kind == "tree" else o["radius"]
            shapes.append(dict(type="circle", x0=cx - r, y0=cy - r, x1=cx + r, y1=cy + r,
                               fillcolor="#999", line=dict(width=0), layer="below"))
        elif kind == "box":
            path = "M " + " L ".join(f"{x:.3f},{y:.3f}" for x, y in box_corners(o)) + " Z"
            shapes.append(dict(type="path", path=path, fillcolor="#999", line=dict(width=0),
                               layer="below"))
    return shapes


def generate_world(binary, scene, seed, directory):
    """The world a flight flew in, regenerated; None when it cannot be (e.g. no binary)."""
    if not binary:
        return None
    path = os.path.join(directory, f"{scene}-{seed}.json")
    result = subprocess.run([binary, "world", "generate", "--scene", str(scene), "--seed",
                             str(seed), "-o", path], capture_output=True, text=True)
    if result.returncode != 0:
        return None
    with open(path) as f:
        return json.load(f)


def flights_figure(records, scene, binary, traces, directory):
    """Every flight of a scene, one world seed at a time (a menu). Each planner has its own colour,
    dash pattern, marker and line width (near-identical paths stay apart) and one legend entry per
    world seed: a
    click on it hides or shows all that planner's paths (one plotly legend group)."""
    flights = [r for r in records if r.get("scene") == scene]
    seeds = ordered(r.get("world_seed") for r in flights)
    planners = ordered(r.get("planner") for r in flights)
    fig = go.Figure()
    owner = []  # the world seed of each trace
    in_legend = set()  # (planner, world seed) with a legend entry
    for r in flights:
        log = r.get("replan_log") or []
        planner, seed = str(r.get("planner")), r.get("world_seed")
        xs, ys = decimated([e["start"]["position"] for e in log if "start" in e])
        j = planners.index(r.get("planner"))
        colour = COLOURS[j % len(COLOURS)]
        dash = DASHES[j % len(DASHES)]
        text = hover_of(r, FLIGHT_FIELDS)
        fig.add_trace(go.Scatter(x=xs, y=ys, mode="lines+markers", name=planner,
                                 legendgroup=planner, showlegend=(planner, seed) not in in_legend,
                                 # Later planners narrower: one drawn over another leaves
                                 # the earlier one's edges showing.
                                 line=dict(color=colour, dash=dash, width=max(1.0, 3.0 - 0.7 * j)),
                                 marker=dict(size=5, symbol=SYMBOLS[j % len(SYMBOLS)]),
                                 hovertext=text, hoverinfo="text",
                                 visible=seed == seeds[0]))
        in_legend.add((planner, seed))
        owner.append(seed)
        tx, ty = decimated([e["target"]["position"] for e in log if "target" in e])
        fig.add_trace(go.Scatter(x=tx, y=ty, mode="markers", name="local targets",
                                 legendgroup=planner, showlegend=False,
                                 marker=dict(symbol="x", size=6, color=colour),
                                 hovertext=f"<b>{html.escape(planner)}</b>: local targets of the "
                                           f"flight with run seed {r.get('run_seed')}",
                                 hoverinfo="text", visible=seed == seeds[0]))
        owner.append(seed)
    for trace in traces:
        world = trace.get("world", {})
        if world.get("name", "").split("-")[0] != str(scene).split("-")[0]:
            continue
        for plan in trace.get("plans", []):
            for guess in plan.get("guesses", []):
                gx, gy = decimated(guess)
                fig.add_trace(go.Scatter(x=gx, y=gy, mode="lines", line=dict(dash="dash", width=1),
                                         name="initial guess (trace)", showlegend=False))
                owner.append(None)
    shapes = {}
    for seed in seeds:
        world = generate_world(binary, scene, seed, directory)
        shapes[seed] = obstacle_shapes(world) if world else []
    buttons = [dict(label=f"world seed {seed}", method="update",
                    args=[{"visible": [o == seed or o is None for o in owner]},
                          {"shapes": shapes[seed]}]) for seed in seeds]
    fig.update_layout(title=f"{scene}: every flight, top view (replanning starts, local "
                            "targets; obstacles regenerated from the scene and world seed)",
                      shapes=shapes[seeds[0]] if seeds else [], height=480,
                      yaxis=dict(scaleanchor="x", scaleratio=1, title="y (m)"),
                      xaxis=dict(title="x (m)"),
                      legend=dict(title=dict(text="planner (click: hide/show)")),
                      updatemenus=[dict(buttons=buttons, x=1.0, y=1.15, xanchor="right")]
                      if len(seeds) > 1 else [])
    return fig


def figure_html(fig, element_id):
    """A figure as a <div> (plotly's script inlined once in the page head), wrapped in an
    element with a stable id."""
    body = pio.to_html(fig, include_plotlyjs=False, full_html=False)
    return f'<div id="{html.escape(element_id)}">{body}</div>'


STYLE = """body{font-family:sans-serif;margin:2em;max-width:1300px}
table{border-collapse:collapse;margin:0.5em 0 1em}td,th{border:1px solid #ccc;padding:3px 8px}
th{background:#eee}td:not(:first-child){text-align:right}h2{border-bottom:1px solid #ccc}"""


def build(directories, binary, trace_paths, allow_mixed=False):
    records = read_records(directories, allow_mixed)
    if not records:
        sys.exit(f"html_report: no records in {', '.join(directories)}")
    df = frame_of(records)
    solves = records[0].get("schema") == "warmstart.solves/1"
    traces = []
    for path in trace_paths:
        with open(path) as f:
            traces.append(json.load(f))
    if solves:
        hover = [hover_of(dict(row), ["planner", "scene"] + SOLVE_FIELDS)
                 for _, row in df.iterrows()]
    else:
        by_key = {r.get("key"): r for r in records}
        hover = [hover_of(by_key.get(k, {}), FLIGHT_FIELDS) for k in df["key"]]
    figures = []
    if solves:
        figures.append(box_figure(df, hover, "problem.iterations",
                                  "L-BFGS iterations per problem", True))
        figures.append(box_figure(df, hover, "problem.total_ms",
                                  "Total time per problem (ms, initializer + optimizer)", True))
    else:
        figures.append(box_figure(df, hover, "mean_iterations",
                                  "Mean L-BFGS iterations per replan, per successful flight",
                                  False))
        figures.append(box_figure(df, hover, "mean_replan_time_ms",
                                  "Mean replanning time (ms) per successful flight", False))
        figures.append(success_figure(df))
    sweeps = ", ".join(ordered(df["sweep"])) if "sweep" in df else "?"
    parts = [f"<h1>warmstart report: {html.escape(sweeps)}</h1>",
             f"<p>{len(records)} records from {html.escape(', '.join(directories))}; "
             f"{len(ordered(df['scene']))} scenes, planners "
             f"{html.escape(', '.join(map(str, ordered(df['planner']))))}. Means over "
             f"{'all problems' if solves else 'successful flights'}; hover a point for its "
             "record.</p>"]
    for i, fig in enumerate(figures):
        parts.append(figure_html(fig, f"summary-{i}"))
    with tempfile.TemporaryDirectory() as directory:
        for scene in ordered(df["scene"]):
            parts.append(f'<section id="scene-{html.escape(str(scene))}">'
                         f"<h2>Scene {html.escape(str(scene))}</h2>")
            parts.append(scene_table(df, scene, solves))
            if not solves:
                fig = flights_figure(records, scene, binary, traces, directory)
                parts.append(figure_html(fig, f"flights-{scene}"))
            parts.append("</section>")
    return ("<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\">"
            f"<title>warmstart report: {html.escape(sweeps)}</title><style>{STYLE}</style>"
            f"<script>{plotly.offline.get_plotlyjs()}</script></head><body>\n"
            + "\n".join(parts) + "\n</body></html>\n")


def main():
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("directories", nargs="+")
    parser.add_argument("-o", "--output", required=True)
    parser.add_argument("--warmstart", help="the warmstart binary (regenerates the worlds for "
                        "the top views; without it they show no obstacles)")
    parser.add_argument("--traces", nargs="*", default=[])
    parser.add_argument("--allow-mixed", action="store_true",
                        help="merge directories run under different rules anyway")
    args = parser.parse_args()
    text = build(args.directories, args.warmstart, args.traces, args.allow_mixed)
    with open(args.output, "w") as f:
        f.write(text)
    print(f"wrote {args.output} ({len(text) / 1e6:.1f} MB)", file=sys.stderr)


if __name__ == "__main__":
    main()
