"""The command line of scripts/paper_summary.py: its arguments, the sections in order and
the output."""
import argparse
import os
import sys

from .ablations import ablation_section
from .break_even import break_even_section
from .calibration import calibration_section
from .claims import planning_section
from .difficulty import scene_difficulty_section
from .loading import load_table, optional_section
from .paired import paired
from .planning import per_scene_section, planners_section, protocol_section
from .planning_report import Planning
from .seeds import seeds_section
from .solvers import solver_sensitivity_section
from .solves import solves_cell, solves_section
from .timing import timing_section
from .timing_regimes import timing_regimes_section
from .tracking import tracking_section
from .variance import variance_section


DEFAULT_PROTOCOL = ("retry protocol of the paper's reference planner (flight.retry = paper): "
                    "after a solve whose weighted collision cost exceeds 10, re-solve from the "
                    "uniform guess with waypoints perturbed by N(0, 0.5 m), up to 5 attempts; "
                    "iterations summed over attempts")


def add_input_arguments(parser):
    """The report and script outputs the sections are made from."""
    parser.add_argument("--planning", required=True, help="report --table planning --format json")
    parser.add_argument("--noretry",
                        help="report --table planning --format json of the same scenes flown "
                             "with flight.retry = off (optional): adds 'Protocol: retry on vs "
                             "off'")
    parser.add_argument("--tracking", help="report --table tracking --format json (optional)")
    parser.add_argument("--solves", help="report --table solves --format json (optional)")
    parser.add_argument("--seeds",
                        help="report --table solves --format json of neural-seeds-test.json "
                             "(optional): the held-out spread over training seeds")
    parser.add_argument("--sizes", help="report --table solves --format json of the network-size "
                        "study on validation worlds (models/sizes/validation.json)")
    parser.add_argument("--sizes-config", default="benchmarks/configs/neural-sizes-val.json",
                        help="the size study's sweep config (which model each label is)")
    parser.add_argument("--tradeoff-figure",
                        help="write the network-size / iterations / time figure here (PNG)")
    parser.add_argument("--shipped-card", default="models/neo-poles.json",
                        help="the shipped model's card (its training seed is marked)")
    parser.add_argument("--solver-sensitivity",
                        help="scripts/solver_sensitivity.py --json output (optional): adds "
                             "'Solver sensitivity of the iteration claim'")
    parser.add_argument("--calibration",
                        help="report --table calibration --format json (optional): adds "
                             "'Calibration against the paper's absolute numbers'")
    parser.add_argument("--scene-difficulty",
                        help="scripts/scene_difficulty.py --out-json output (optional): adds "
                             "'Scene difficulty: this project's scenes vs the paper's worlds'")
    parser.add_argument("--timing", help="timing.md written by scripts/reproduce-paper.sh")
    parser.add_argument("--versus-previous",
                        help="report --table planning --reference Previous --format json of the "
                             "same flights (optional): adds the candidate-vs-Previous claim row")
    parser.add_argument("--versus-neo",
                        help="report --table planning --reference NEO --format json of the same "
                             "flights (optional): adds the ablations section")


def add_option_arguments(parser):
    """Labels, significance level, bars and the protocol text."""
    parser.add_argument("--ablations", default="NEO space-only,NEO time-only",
                        help="comma-separated labels of the ablation planners")
    parser.add_argument("--solves-hot", help="report --table solves --format json of the hot "
                        "timing runs pooled (needs --solves-cold): the time claim is then judged "
                        "on the cold regime")
    parser.add_argument("--solves-cold", help="the same of the cold timing runs pooled")
    parser.add_argument("--variance", help="scripts/variance_components.py --json output")
    parser.add_argument("--cache-benchmark", default="benchmarks/paper/neural-cold-cache.json",
                        help="neural_benchmark --benchmark_out JSON with BM_NeuralInitialize/0 "
                             "and /16384 and BM_SteadyClockNow (the cache's share of the gap)")
    parser.add_argument("--reference", default="Baseline", help="reference planner label")
    parser.add_argument("--candidate", default="NEO", help="candidate planner label")
    parser.add_argument("--tracking-without", default="NEO dTf=0",
                        help="tracking label without the foreseeing horizon")
    parser.add_argument("--tracking-with", default="NEO dTf=1",
                        help="tracking label with the foreseeing horizon")
    parser.add_argument("--alpha", type=float, default=0.05,
                        help="significance level of the paired Wilcoxon and McNemar tests "
                             "(per scene: Holm-adjusted p; default 0.05)")
    parser.add_argument("--success-tolerance", type=float, default=0.05,
                        help="largest success-rate drop counted as 'not lower' (default 0.05: "
                             "one flight in twenty)")
    parser.add_argument("--cost-bar", type=float, default=0.01,
                        help="largest relative cost increase counted as the paper's claim "
                             "(default 0.01)")
    parser.add_argument("--protocol", default=DEFAULT_PROTOCOL,
                        help="the flight protocol of the planning (and tracking, solves) runs, "
                             "in words, for the tables' definitions (default: the paper's "
                             "reference retry protocol, flight.retry = paper)")


def parse_args(description):
    parser = argparse.ArgumentParser(description=description,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    add_input_arguments(parser)
    add_option_arguments(parser)
    parser.add_argument("-o", "--output", help="write here instead of stdout")
    return parser.parse_args()


def load_planning(args):
    """The planning report, with the reference and candidate checked to be in it."""
    pl = Planning(load_table(args.planning, "planning"), args.planning)
    for label in (args.reference, args.candidate):
        if label not in pl.planners:
            sys.exit(f"{args.planning}: no planner {label!r} (planners: "
                     f"{', '.join(map(str, pl.planners))}); set --reference / --candidate")
    return pl


def load_timing_regimes(args):
    """(hot, cold, timing): the pooled hot and cold solves reports and the candidate's (cold,
    hot) total-time changes, or Nones without --solves-hot and --solves-cold."""
    timing = None
    hot = cold = None
    if args.solves_hot and args.solves_cold:
        hot = load_table(args.solves_hot, "solves", strict=False)
        cold = load_table(args.solves_cold, "solves", strict=False)
        timing = (paired(solves_cell(cold, args.candidate), "time_vs_reference"),
                  paired(solves_cell(hot, args.candidate), "time_vs_reference"))
    return hot, cold, timing


def planning_parts(args, pl, protocol, timing):
    """The claims, per-scene and all-planners sections; retry on vs off; tracking."""
    parts = []
    rival = None
    if args.versus_previous:
        rival_pl = Planning(load_table(args.versus_previous, "planning"), args.versus_previous)
        rival = (rival_pl.reference, rival_pl)
    parts.append(planning_section(pl, args.reference, args.candidate, args.alpha,
                                  args.success_tolerance, args.cost_bar, protocol, timing, rival))
    parts.append(per_scene_section(pl, args.reference, args.candidate, protocol))
    parts.append(planners_section(pl, protocol))
    if args.noretry:
        parts.append(optional_section(args.noretry, "Protocol: retry on vs off", lambda: (
            protocol_section(pl, Planning(load_table(args.noretry, "planning"), args.noretry),
                             args.reference, args.candidate, protocol))))
    if args.tracking:
        parts.append(optional_section(args.tracking, "Tracking", lambda: tracking_section(
            load_table(args.tracking, "tracking"), args.tracking, args.tracking_without,
            args.tracking_with, protocol)))
    return parts


def sizes_input(args):
    """(path, table, config path, figure path, figure link) of the size study, or None."""
    if not (args.sizes and os.path.exists(args.sizes)):
        return None
    link = args.tradeoff_figure
    if link and args.output:
        link = os.path.relpath(os.path.abspath(link),
                               os.path.dirname(os.path.abspath(args.output)))
    return (args.sizes, load_table(args.sizes, "solves", strict=False),
            args.sizes_config, args.tradeoff_figure, link)


def solves_parts(args, pl, protocol, hot, cold):
    """Solves, the break-even (with the size study) and the two timing regimes."""
    parts = []
    solves = None
    if args.solves:
        if os.path.exists(args.solves):
            solves = load_table(args.solves, "solves", strict=False)
            parts.append(solves_section(args.solves, solves, protocol))
        else:
            parts.append(f"## Solves\n\n`{args.solves}` not found: not measured.\n")
    if solves is not None:
        sizes = sizes_input(args)
        parts.append(break_even_section(args.solves, solves, args.reference, args.candidate,
                                        sizes))
    if hot is not None:
        parts.append(timing_regimes_section(
            args.solves_hot, hot, args.solves_cold, cold, pl, args.reference,
            [p for p in (args.candidate, "Previous") if solves_cell(hot, p) is not None],
            args.cache_benchmark if os.path.exists(args.cache_benchmark) else None))
    return parts


def other_parts(args, pl):
    """Ablations, variance, training seeds, solver sensitivity, calibration, scene difficulty
    and timing."""
    parts = []
    ablations = [a for a in args.ablations.split(",") if a and a in pl.planners]
    if args.versus_neo and ablations:
        parts.append(ablation_section(
            pl, args.versus_neo, Planning(load_table(args.versus_neo, "planning"), args.versus_neo),
            args.reference, args.candidate, ablations))
    if args.variance:
        parts.append(optional_section(args.variance, "Variance between and within worlds",
                                      lambda: variance_section(args.variance)))
    if args.seeds:
        parts.append(optional_section(args.seeds, "Held-out spread over training seeds",
                                      lambda: seeds_section(args.seeds, load_table(
                                          args.seeds, "solves", strict=False), args.shipped_card)))
    if args.solver_sensitivity:
        parts.append(optional_section(args.solver_sensitivity,
                                      "Solver sensitivity of the iteration claim",
                                      lambda: solver_sensitivity_section(args.solver_sensitivity)))
    if args.calibration:
        parts.append(optional_section(args.calibration,
                                      "Calibration against the paper's absolute numbers",
                                      lambda: calibration_section(args.calibration, load_table(
                                          args.calibration, "calibration"))))
    if args.scene_difficulty:
        parts.append(optional_section(args.scene_difficulty,
                                      "Scene difficulty: this project's scenes vs the paper's "
                                      "worlds",
                                      lambda: scene_difficulty_section(args.scene_difficulty)))
    if args.timing:
        parts.append(timing_section(args.timing))
    return parts


def main(description=__doc__):
    """`description`: the --help text (scripts/paper_summary.py's docstring)."""
    args = parse_args(description)
    pl = load_planning(args)
    protocol = args.protocol.strip().rstrip(".")

    parts = ["# Paper claims, measured\n",
             "Generated by `scripts/paper_summary.py` from the `warmstart report` JSON files of "
             "`scripts/reproduce-paper.sh`; do not edit by hand.\n"]
    hot, cold, timing = load_timing_regimes(args)
    parts += planning_parts(args, pl, protocol, timing)
    parts += solves_parts(args, pl, protocol, hot, cold)
    parts += other_parts(args, pl)
    text = "\n".join(parts).rstrip() + "\n"
    if args.output:
        os.makedirs(os.path.dirname(os.path.abspath(args.output)), exist_ok=True)
        with open(args.output, "w") as f:
            f.write(text)
    else:
        sys.stdout.write(text)
