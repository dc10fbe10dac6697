#!/usr/bin/env python3
"""`warmstart solve --history` feeds `scripts/plot_report.py --solves`: the convergence figure is
written for a comparison of several initializers and for one solve, history_series returns one
history per optimized initializer, and a record without a history is refused with a hint.

  solve_history_plot_test.py --bin build/apps/warmstart --source . --work DIR
"""
import importlib.util
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "support"))
sys.path.insert(0, os.path.join(HERE, "..", "exports"))
from export_test_support import test_arguments  # noqa: E402
from script_test import FAILURES, check  # noqa: E402


def main():
    args = test_arguments(__doc__)
    problem = os.path.join(args.source, "examples", "problems", "poles.json")
    script = os.path.join(args.source, "scripts", "plot_report.py")
    figures = os.path.join(args.work, "figures")

    several = os.path.join(args.work, "several.json")
    one = os.path.join(args.work, "one.json")
    plain = os.path.join(args.work, "plain.json")
    subprocess.run([args.bin, "solve", "--problem", problem, "--initializer", "uniform,astar",
                    "--history", "-o", several], check=True, stdout=subprocess.DEVNULL)
    subprocess.run([args.bin, "solve", "--problem", problem, "--history", "-o", one], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([args.bin, "solve", "--problem", problem, "-o", plain], check=True,
                   stdout=subprocess.DEVNULL)

    spec = importlib.util.spec_from_file_location("plot_report", script)
    plot_report = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(plot_report)
    with open(several) as f:
        series = plot_report.history_series(json.load(f))
    check([name for name, _ in series] == ["uniform", "astar"], f"series: {series!r:.200}")
    for name, history in series:
        check(len(history["cost"]) == len(history["iteration"]) == len(history["gradient_norm"]),
              f"{name}: history lengths differ")
    with open(one) as f:
        check(len(plot_report.history_series(json.load(f))) == 1, "one solve: one series")

    done = subprocess.run([sys.executable, script, "-o", figures, "--formats", "png",
                           "--solves", several, one], capture_output=True, text=True)
    check(done.returncode == 0, f"plot_report --solves failed: {done.stderr}")
    for name in ("several", "one"):
        path = os.path.join(figures, f"convergence-{name}.png")
        check(os.path.exists(path) and os.path.getsize(path) > 1000, f"{path} missing or empty")

    refused = subprocess.run([sys.executable, script, "-o", figures, "--formats", "png",
                              "--solves", plain], capture_output=True, text=True)
    check(refused.returncode != 0 and "--history" in refused.stderr,
          f"a record without history: rc {refused.returncode}, {refused.stderr!r}")

    if FAILURES:
        print("\n".join(f"FAILED: {m}" for m in FAILURES))
        sys.exit(1)
    print("solve --history and plot_report.py --solves: ok")


if __name__ == "__main__":
    main()
