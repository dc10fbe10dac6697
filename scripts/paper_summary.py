#!/usr/bin/env python3
"""Checks the paper's claims, and this project's own bars, against `warmstart report` JSON.

  scripts/paper_summary.py --planning reports/paper/planning.json
      [--noretry reports/paper/planning-noretry.json] [--tracking reports/paper/tracking.json]
      [--solves reports/paper/neural-solves.json] [--timing reports/paper/timing.md]
      [--solver-sensitivity reports/paper/solver-sensitivity.json]
      [--calibration reports/paper/calibration.json]
      [--scene-difficulty reports/paper/scene-difficulty.json]
      [--reference Baseline] [--candidate NEO] [--alpha 0.05] [--protocol TEXT]
      [-o reports/paper/summary.md]

Inputs are the files `warmstart report DIR --format json --table T` writes (`warmstart.report/1`,
either bare or wrapped as {"T": {...}}). Writes Markdown (stdout without -o):

  * one line per claim: claim | paper | measured here | holds?
    Paper (NEO vs Baseline, 540 flights): -20% L-BFGS iterations, -26% replanning time, the same
    success rate, trajectory cost +1%. Project bars: >= 35% fewer iterations; lower total
    replanning time (inference included: a flight's replanning time is the planner's whole wall
    time, initializer plus optimizer); success not lower than Baseline on any scene by more than
    one flight in twenty (and whether any drop is significant, McNemar exact with Holm).
  * iteration, replanning-time and cost claims use the report's PRIMARY paired comparisons of
    the "all" row (`<quantity>_vs_reference.completed`: flights both planners completed; ratio
    of the paired means minus one, cluster bootstrap 95% interval, sign-flip permutation p of the
    clusters, with the Wilcoxon signed-rank p as a robustness check); the
    SECONDARY comparison (`.all`: all paired flights, failures included) is shown beside it. A
    change that meets its bar with p >= --alpha is reported as "not shown", not as holding;
  * success claims use McNemar's exact test on the paired outcomes (`success_vs_reference`),
    per scene with the report's Holm adjustment across the scenes;
  * per scene: success of both (Wilson 95%), McNemar p and Holm p, the primary changes of
    iterations, replanning time and cost with their intervals and Holm p; the paper's success;
  * all planners: success, cost, replanning time, iterations (chosen start / all starts),
    evaluations and solves per replan, optimizer us per iteration and per evaluation, means with
    medians beside them;
  * with --noretry (a planning report of the same scenes flown with flight.retry = off): success,
    iterations and the candidate's primary iteration change under each protocol;
  * with --tracking: position and velocity RMSE with and without the foreseeing horizon;
  * with --solves: per planner, the solves report's iterations, evaluations, times per iteration
    and per evaluation, cost gap, and the primary / secondary paired changes;
  * with --solves: the break-even of the time claim (the initializer budget below which the
    candidate's total time would equal the reference's, and the iteration reduction it would
    need at its measured initializer time); with --sizes, the network-size study on validation
    worlds as a table and (--tradeoff-figure) a figure;
  * with --solver-sensitivity (scripts/solver_sensitivity.py --json): whether NEO's iteration
    change keeps its sign and the paper's size under each solver, and which solver brings
    Baseline's iterations closest to the paper's;
  * with --calibration (`warmstart report DIR... --table calibration --format json`): per flight
    profile, how many cells fall inside their band, and per tracking scene (poles: the scene the
    px4-iris knobs were fitted on; forest, bricks: the validation) the position RMSE with the
    foreseeing horizon beside the paper's;
  * with --scene-difficulty (scripts/scene_difficulty.py --out-json): a few sentences on how the
    scenes' geometry compares with the paper's worlds;
  * with --timing: the machine and the step times recorded by scripts/reproduce-paper.sh.

Every table is followed by a paragraph that says which flights are paired, which are means and
which medians, the flight protocol (--protocol) and the trajectory-cost metric (the report's
`metric_description`). A planning report that lacks a key the claims need is an error naming the
file and the key (regenerate it with this version of `warmstart report`); values that are null
(NaN) in the report print as "n/a" or "-".
"""
# The code lives in the package scripts/paper_claims/; these names stay importable from here
# (tests/reports/paper_summary_test.py uses them).
from paper_claims.cli import DEFAULT_PROTOCOL, main
from paper_claims.loading import load_table
from paper_claims.paired import NO_PAIRS, Paired, change_text, paired
from paper_claims.planning_report import Planning
from paper_claims.verdicts import (CONSISTENT, CONTRADICTS, INCONCLUSIVE, bar_verdict,
                                   rival_verdict, success_verdict_of, value_verdict)

__all__ = ["DEFAULT_PROTOCOL", "main", "load_table", "NO_PAIRS", "Paired", "change_text", "paired",
           "Planning", "CONSISTENT", "CONTRADICTS", "INCONCLUSIVE", "bar_verdict", "rival_verdict",
           "success_verdict_of", "value_verdict"]

if __name__ == "__main__":
    main(__doc__)
