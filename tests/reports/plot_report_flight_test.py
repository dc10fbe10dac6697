#!/usr/bin/env python3
"""scripts/plot_report.py's flight figure on a hand-written trace (warmstart.flight_trace/1):
the title names the trace's scene, seed, planner and run seed (the world's name for a trace
without them), the axes are labelled in metres, the legend lies right of the axes (covering no
obstacle) and lists start, goal and obstacle; the PNG is written.

  plot_report_flight_test.py [--source REPO] [--work DIR]
"""
import importlib.util
import json
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_test import check, run_checks  # noqa: E402

TRACE = {
    "schema": "warmstart.flight_trace/1",
    "flight": {"scene": "poles", "world_seed": 3, "planner": "neural", "run_seed": 7},
    "world": {"name": "poles-3", "start": [0, 0, 2], "goal": [10, 0, 2],
              "obstacles": [{"type": "cylinder", "center": [0.5, 1.5, 2], "radius": 0.5,
                             "height": 4},  # at the upper left, where the legend used to be
                            {"type": "box", "center": [5, -0.5, 2], "size": [1, 1, 4],
                             "yaw": 0.3}]},
    "samples": [{"t_s": 0.1 * i, "position": [0.5 * i, 0.1 * i, 2]} for i in range(21)],
    "plans": [{"accepted": True, "trajectory": [[0, 0, 2], [3, 0.5, 2], [6, 1, 2]],
               "guesses": [[[0, 0, 2], [6, 0, 2]]]}],
}


def load(script):
    spec = importlib.util.spec_from_file_location("plot_report", script)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def figure_of(module, trace_path, work):
    """The figure flight_figure draws (kept, not closed), and the names it saves."""
    shown, saved = [], []
    real_save = module.save

    def keep(fig, out_dir, name):
        shown.append(fig)
        saved.append(name)
        real_save(fig, out_dir, name)
    module.save = keep
    try:
        module.flight_figure(trace_path, work)
    finally:
        module.save = real_save
    return shown[0], saved[0]


def check_title_axes_and_legend(script, work):
    module = load(script)
    module.FORMATS = ("png",)
    path = os.path.join(work, "neo-poles.json")
    with open(path, "w") as f:
        json.dump(TRACE, f)
    fig, name = figure_of(module, path, work)
    ax = fig.axes[0]
    check(ax.get_title() == "scene poles, seed 3 | planner neural | run seed 7",
          f"title {ax.get_title()!r}")
    check(ax.get_xlabel() == "x (m)" and ax.get_ylabel() == "y (m)",
          f"axis labels {ax.get_xlabel()!r}, {ax.get_ylabel()!r}")
    legend = ax.get_legend()
    labels = [t.get_text() for t in legend.get_texts()]
    for label in ("flown", "initial guesses", "optimized", "start", "goal", "obstacle"):
        check(label in labels, f"legend lacks {label}: {labels}")
    renderer = fig.canvas.get_renderer()
    box, axes = legend.get_window_extent(renderer), ax.get_window_extent(renderer)
    check(box.x0 >= axes.x1, f"legend {box} overlaps the axes {axes}")
    check(os.path.exists(os.path.join(work, f"{name}.png")) and name == "flight-neo-poles",
          f"no {name}.png written")

    old = {k: v for k, v in TRACE.items() if k != "flight"}  # a trace written before the field
    with open(path, "w") as f:
        json.dump(old, f)
    fig, _ = figure_of(module, path, work)
    check(fig.axes[0].get_title() == "poles-3", f"old trace's title {fig.axes[0].get_title()!r}")


if __name__ == "__main__":
    run_checks(__doc__, "plot_report.py", [check_title_axes_and_legend],
               "plot_report flight figure: titled from the trace, legend outside the axes")
