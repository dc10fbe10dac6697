#!/usr/bin/env python3
"""Tests the three-valued verdicts of scripts/paper_summary.py on hand-made intervals: a claimed
reduction of -20% against intervals that contain it, lie beyond it, lie above it, or hold both it
and no change; the project's bars; success equivalence by the Newcombe interval against +-5
points; and scripts/variance_components.py's one-way analysis of variance on a balanced design
computed by hand.

  paper_summary_test.py [--source REPO] [--work DIR]
"""
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from script_test import check, run_checks  # noqa: E402


def check_verdicts(script, work):
    sys.path.insert(0, os.path.dirname(script))
    import paper_summary as ps

    def change(lo, hi, rc=None):
        rc = (lo + hi) / 2 if rc is None else rc
        return ps.Paired(rc, lo, hi, 0.01, float("nan"), 30, 0.01, float("nan"), 10, 1.0,
                         float("nan"))

    # A claimed -20% reduction.
    v = ps.value_verdict(change(-0.25, -0.15), -0.20)
    check(v.startswith(ps.CONSISTENT) and "contains" in v, f"contains: {v}")
    v = ps.value_verdict(change(-0.40, -0.30), -0.20)
    check(v.startswith(ps.CONSISTENT) and "beyond" in v, f"beyond: {v}")
    v = ps.value_verdict(change(-0.117, -0.084), -0.20)
    check(v.startswith(ps.CONTRADICTS), f"wrong side: {v}")
    v = ps.value_verdict(change(-0.30, 0.05), -0.20)
    check(v.startswith(ps.INCONCLUSIVE), f"holds both -20% and 0: {v}")
    v = ps.value_verdict(change(0.17, 0.35), -0.26)
    check(v.startswith(ps.CONTRADICTS), f"a slowdown against -26%: {v}")
    # Cost +1% 'only slightly higher' is not an effect: [-2.4%, +4.9%] is consistent.
    v = ps.value_verdict(change(-0.024, 0.049), 0.01, effect=False)
    check(v.startswith(ps.CONSISTENT), f"cost: {v}")
    v = ps.value_verdict(ps.NO_PAIRS, -0.20)
    check(v.startswith(ps.INCONCLUSIVE), f"no pairs: {v}")

    # Bars: -35% is met only by a whole interval below it.
    check(ps.bar_verdict(change(-0.45, -0.36), -0.35, "-35%").startswith("meets"), "bar met")
    check("misses" in ps.bar_verdict(change(-0.12, -0.08), -0.35, "-35%"), "bar missed")
    check(ps.bar_verdict(change(-0.40, -0.30), -0.35, "-35%").startswith(ps.INCONCLUSIVE),
          "bar straddled")

    # Success equivalence within +-5 points from the report's Newcombe 90% interval.
    def cell(lo, hi, equivalent):
        return {"success_vs_reference": {"difference": (lo + hi) / 2, "newcombe90": [lo, hi],
                                         "equivalent": equivalent, "margin_points": 0.05,
                                         "clusters": 90, "design_effect": 1.1}}
    check(ps.success_verdict_of(cell(-0.03, 0.04, True)).startswith(ps.CONSISTENT), "equivalent")
    check(ps.success_verdict_of(cell(-0.119, 0.119, False)).startswith(ps.INCONCLUSIVE),
          "a tie at the ceiling is not equivalence")
    check(ps.success_verdict_of(cell(-0.30, -0.06, False)).startswith(ps.CONTRADICTS),
          "wholly below the margin")
    check(ps.success_verdict_of({}).startswith(ps.INCONCLUSIVE), "no comparison")



def check_variance_components(script, work):
    sys.path.insert(0, os.path.dirname(script))
    import variance_components as vc
    vc_script = os.path.join(os.path.dirname(script), "variance_components.py")
    # Variance components, balanced: worlds A {1, 3}, B {5, 7}: world means 2 and 6, grand mean
    # 4, MSB = 2 x (4 + 4) / 1 = 16, MSW = (1 + 1 + 1 + 1) / 2 = 2, n0 = 2: between
    # (16 - 2) / 2 = 7, within 2, share within 2 / 9.
    comp = vc.components({"A": [1.0, 3.0], "B": [5.0, 7.0]})
    check(abs(comp["between"] - 7) < 1e-12 and abs(comp["within"] - 2) < 1e-12,
          f"components {comp}")
    check(abs(comp["share_within"] - 2 / 9) < 1e-12, f"share {comp}")
    # All the variation within worlds: the between estimate is clipped at 0, share 1.
    comp = vc.components({"A": [1.0, 3.0], "B": [1.0, 3.0]})
    check(comp["between"] == 0 and comp["share_within"] == 1, f"within only {comp}")
    check(vc.components({"A": [1.0, 2.0]})["share_within"] is None, "one world: undefined")
    # The script end to end: a sweep directory of hand-made records, the material rule.
    with open(os.path.join(work, "runs.jsonl"), "w") as f:
        for world in (1, 2):
            for run, noise in ((1, 0.0), (2, 4.0)):
                for planner, base in (("Baseline", 20.0), ("NEO", 18.0)):
                    f.write(json.dumps({"schema": "warmstart.flight/1", "scene": "poles",
                                        "planner": planner, "world_seed": world,
                                        "run_seed": run, "success": True,
                                        "mean_iterations": base + world + (noise if planner ==
                                                                           "NEO" else 0),
                                        "mean_replan_time_ms": 0.5, "trajectory_cost": 40.0})
                            + "\n")
    out = os.path.join(work, "vc.json")
    result = subprocess.run([sys.executable, vc_script, work, "--json", out], capture_output=True,
                            text=True)
    check(result.returncode == 0, f"variance_components.py failed: {result.stderr}")
    if result.returncode == 0:
        data = json.load(open(out))
        # NEO - Baseline iterations: -2 or +2 in each world, the same in both: all within.
        check(abs(data["mean_within_share_of_paired"]["iterations"] - 1) < 1e-12, str(data))
        check(data["material"] == ["iterations"], f"material {data['material']}")
    bad = subprocess.run([sys.executable, vc_script, os.path.join(work, "missing")],
                         capture_output=True, text=True)
    check(bad.returncode == 2 and "runs.jsonl" in bad.stderr, f"missing dir: {bad.stderr}")



def main():
    run_checks(__doc__, "paper_summary.py", [check_verdicts, check_variance_components],
               "paper_summary: verdicts, bars, success equivalence and variance components as "
               "computed by hand")


if __name__ == "__main__":
    main()
