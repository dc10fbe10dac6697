"""Solver sensitivity of the iteration claim (scripts/solver_sensitivity.py --json)."""
import os

from .formatting import fmt, md_cell, pct
from .loading import load_script_json


def solver_sensitivity_section(path):
    """The verdicts of scripts/solver_sensitivity.py (warmstart.solver-sensitivity/1): whether
    NEO's iteration change against Baseline keeps its sign and the paper's size under every
    solver, and which solver brings Baseline's iterations closest to the paper's."""
    data = load_script_json(path, "solver-sensitivity", "warmstart.solver-sensitivity/1",
                            "scripts/solver_sensitivity.py --json")
    verdicts = data.get("verdicts") or {}
    out = ["## Solver sensitivity of the iteration claim\n"]
    # Per solver (the table below) first; the sentences count them (no multiplicity
    # adjustment), then name default and reference and the changes over all pairs (an older
    # JSON has neither of the last two).
    out += [f"- {verdicts[k]['sentence']}" for k in ("sign", "size", "key_solvers", "all_pairs")
            if isinstance(verdicts.get(k), dict) and verdicts[k].get("sentence")]
    closest = verdicts.get("closest") if isinstance(verdicts.get("closest"), dict) else {}
    if closest.get("sentence"):
        # Quotes the closest solver's Baseline iterations per solve (the reference's
        # average_iter_num, the paper's "Avg. Opt. Iterations") and per problem; an older JSON
        # ranked per problem only.
        sentence = closest["sentence"]
        if closest.get("metric") != "iterations_per_solve":
            sentence += (" (This JSON ranks iterations per problem, not per solve as the paper "
                         "counts them: re-run scripts/solver_sensitivity.py.)")
        out.append(f"- {sentence}")
    out.append("")
    out.append("| solver | NEO iterations vs Baseline [95% CI] | sign | paper's size | Baseline "
               "iterations per solve | Baseline iterations per problem |")
    out.append("|---|---:|---|---|---:|---:|")
    sign = (verdicts.get("sign") or {}).get("per_solver") or {}
    size = (verdicts.get("size") or {}).get("per_solver") or {}
    for entry in data.get("solvers") or []:
        name = entry.get("solver")
        it = ((entry.get("vs_baseline") or {}).get("NEO") or {}).get("iterations") or {}
        if not it.get("pairs"):
            continue
        lo, hi = (it.get("ci95") or [None, None])[:2]
        change = f"{pct(it.get('relative_change'))} [{pct(lo)}, {pct(hi)}] (n={it['pairs']})"
        base = entry.get("baseline_iterations") or {}
        solve = fmt((base.get("per_solve") or {}).get("overall"), 2)
        out.append(f"| {md_cell(name)} | {change} | {sign.get(name, '-')} | "
                   f"{size.get(name, '-')} | {solve} | {fmt(base.get('overall'), 2)} |")
    out.append("")
    out.append(f"Source: `{path}` ([`{os.path.splitext(os.path.basename(path))[0]}.md`]"
               f"({os.path.splitext(os.path.basename(path))[0]}.md) has every metric and "
               "planner): the replanning problems of Baseline source flights re-solved by each "
               "planner under each solver of `scripts/solver_variants.py`; changes are paired "
               "over the problems both planners' results were accepted in, with 95% cluster "
               "bootstrap intervals over the source flights. Iterations per solve: per source "
               "flight, the L-BFGS iterations over the solves made (every retry attempt one), "
               "averaged over flights, as the reference implementation's `average_iter_num` "
               "behind the paper's \"Avg. Opt. Iterations\"; per problem: per replan, summed "
               "over its attempts.\n")
    return "\n".join(out)
