"""Ablations: space-only and time-only NEO against the reference and against NEO."""
from .formatting import md_cell
from .paired import change_text, paired
from .planning_report import COMPARISONS_REQUIRED, success_of, success_text


def ablation_section(pl, vs_neo_path, vs_neo, ref, cand, ablations):
    """Space-only and time-only NEO against the reference and against NEO."""
    out = [f"## Ablations: which half of {cand}'s guess does the work\n"]
    out.append(f"| planner | flights | success [Wilson 95%] | iterations vs {ref}, primary | "
               f"replanning time vs {ref}, primary | iterations vs {cand}, primary | replanning "
               f"time vs {cand}, primary | cost vs {cand}, primary |")
    out.append("|---|---:|---:|---:|---:|---:|---:|---:|")
    for label in [cand] + ablations:
        c, n = pl.cell("all", label), vs_neo.cell("all", label) if vs_neo else None
        if c is None:
            continue
        vs_cand = (["reference"] * 3 if label == cand else
                   [change_text(paired(n, key)) for key in COMPARISONS_REQUIRED])
        row = [label, str(success_of(c)[1]), success_text(c),
               change_text(paired(c, "iterations_vs_reference")),
               change_text(paired(c, "replan_time_vs_reference"))] + vs_cand
        out.append("| " + " | ".join(md_cell(x) for x in row) + " |")
    out.append("")
    out.append(
        f"Sources: `{pl.path}` (against {ref}) and `{vs_neo_path}` (the same flights against "
        f"{cand}). Space-only: {cand}'s waypoints with the uniform guess's durations; time-only: "
        f"the uniform waypoints with {cand}'s durations (`neural` with params `use`: "
        "\"waypoints\" / \"durations\"); both run the same network, so their initializer time is "
        f"{cand}'s. They fly 1 run seed per world (the planning-extra sweep), so they pair with "
        f"{ref}'s and {cand}'s flights of that run seed only. Changes: primary, cluster bootstrap "
        "95% interval, permutation p, Wilcoxon p, pairs, clusters.\n")
    return "\n".join(out)
